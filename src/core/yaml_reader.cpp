#include "core/yaml_reader.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "binpick/core/error.h"
#include "core/input_file.h"

namespace binpick::yaml {

Node Node::load_file(const std::string& path) {
  return load_string(read_input_file(path, kMaxTextBytes), path);
}

namespace {

// A key given twice in one mapping: YAML forbids it, and yaml-cpp would silently read the
// first (deleting a "- id:" line merges two list entries into one). The walk also bounds
// the document: aliases can make a few lines expand to billions of nodes, and nesting
// deeper than any configuration needs is refused before anything recurses into it.
constexpr int kMaxDepth = 64;
constexpr size_t kMaxNodes = 2'000'000;

void refuse_duplicate_keys(const YAML::Node& node, const std::string& path, const std::string& source, int depth,
                           size_t* nodes) {
  if (++*nodes > kMaxNodes) {
    throw InputError(source, path.empty() ? "(top level)" : path,
                     "the document expands to more than " + std::to_string(kMaxNodes) + " nodes (aliases?)");
  }
  if (depth > kMaxDepth) {
    throw InputError(source, path + " (line " + std::to_string(node.Mark().line + 1) + ")",
                     "nested more than " + std::to_string(kMaxDepth) + " levels deep");
  }
  if (node.IsMap()) {
    std::set<std::string> seen;
    for (const auto& kv : node) {
      const std::string key = kv.first.IsScalar() ? kv.first.Scalar() : std::string("?");
      const std::string at = path.empty() ? key : path + "." + key;
      if (!seen.insert(key).second) {
        throw InputError(source, at + " (line " + std::to_string(kv.first.Mark().line + 1) + ")",
                         "key '" + key + "' given twice in the same mapping");
      }
      refuse_duplicate_keys(kv.second, at, source, depth + 1, nodes);
    }
  } else if (node.IsSequence()) {
    for (size_t i = 0; i < node.size(); ++i) {
      refuse_duplicate_keys(node[i], path + "[" + std::to_string(i) + "]", source, depth + 1, nodes);
    }
  }
}

// Levenshtein distance, for "did you mean".
size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diagonal = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

}  // namespace

Node Node::load_string(const std::string& text, const std::string& source) {
  try {
    YAML::Node root = YAML::Load(text);
    if (!root || root.IsNull()) throw InputError(source, "", "file is empty");
    size_t nodes = 0;
    refuse_duplicate_keys(root, "", source, 0, &nodes);
    return Node(root, source, "", std::make_shared<Used>());
  } catch (const YAML::ParserException& e) {
    throw InputError(source, "line " + std::to_string(e.mark.line + 1), "YAML syntax error: " + e.msg);
  } catch (const YAML::Exception& e) {
    throw InputError(source, e.mark.line >= 0 ? "line " + std::to_string(e.mark.line + 1) : "", "YAML error: " + e.msg);
  }
}

std::string Node::where() const {
  std::string w = path_.empty() ? std::string("(top level)") : path_;
  const YAML::Mark m = node_.Mark();
  if (m.line >= 0) w += " (line " + std::to_string(m.line + 1) + ")";
  return w;
}

void Node::fail(const std::string& problem) const { throw InputError(file_, where(), problem); }

bool Node::has(const std::string& key) const {
  if (!node_.IsMap()) return false;
  used_->insert(child_path(key));  // asked for: a key the loader knows, present or not
  return static_cast<bool>(node_[key]);
}

Node Node::operator[](const std::string& key) const {
  if (!node_.IsMap()) fail("expected a mapping with key '" + key + "'");
  const YAML::Node child = node_[key];
  if (!child) fail("missing key '" + key + "'");
  used_->insert(child_path(key));
  return Node(child, file_, child_path(key), used_);
}

void Node::check_keys() const { check_keys(node_, path_); }

void Node::check_keys(const YAML::Node& node, const std::string& path) const {
  if (node.IsSequence()) {
    for (size_t i = 0; i < node.size(); ++i) check_keys(node[i], path + "[" + std::to_string(i) + "]");
    return;
  }
  if (!node.IsMap()) return;
  // The keys the loader asked for in this mapping, present or not.
  std::vector<std::string> known;
  const std::string prefix = path.empty() ? std::string() : path + ".";
  for (auto it = used_->lower_bound(prefix); it != used_->end() && it->compare(0, prefix.size(), prefix) == 0; ++it) {
    const std::string rest = it->substr(prefix.size());
    if (!rest.empty() && rest.find_first_of(".[") == std::string::npos) known.push_back(rest);
  }
  if (known.empty()) return;  // a mapping the loader never looked into
  for (const auto& kv : node) {
    const std::string key = kv.first.Scalar();
    const std::string at = path.empty() ? key : path + "." + key;
    if (used_->count(at) != 0) {
      check_keys(kv.second, at);
      continue;
    }
    std::string hint;
    size_t best = 4;  // suggest only a close spelling
    for (const std::string& k : known) {
      const size_t d = edit_distance(key, k);
      if (d < best) {
        best = d;
        hint = k;
      }
    }
    throw InputError(file_, at + " (line " + std::to_string(kv.first.Mark().line + 1) + ")",
                     "unknown key '" + key + "'" + (hint.empty() ? std::string() : "; did you mean '" + hint + "'?"));
  }
}

std::optional<Node> Node::optional(const std::string& key) const {
  if (!has(key)) return std::nullopt;
  return (*this)[key];
}

size_t Node::size() const {
  if (!node_.IsSequence()) fail("expected a list");
  return node_.size();
}

Node Node::at(size_t i) const {
  if (!node_.IsSequence()) fail("expected a list");
  if (i >= node_.size()) fail("index " + std::to_string(i) + " out of range");
  return Node(node_[i], file_, path_ + "[" + std::to_string(i) + "]", used_);
}

std::vector<std::string> Node::keys() const {
  if (!node_.IsMap()) fail("expected a mapping");
  std::vector<std::string> k;
  for (const auto& kv : node_) k.push_back(kv.first.as<std::string>());
  for (const std::string& key : k) used_->insert(child_path(key));
  return k;
}

std::string Node::str() const {
  if (!node_.IsScalar()) fail("expected a text value");
  return node_.Scalar();
}

double Node::num() const {
  if (!node_.IsScalar()) fail("expected a number");
  const std::string& s = node_.Scalar();
  // YAML's own spellings of NaN and infinity.
  for (const char* special : {".nan", ".NaN", ".NAN", ".inf", ".Inf", ".INF", "-.inf", "-.Inf", "-.INF", "+.inf"}) {
    if (s == special) fail("'" + s + "' is not a finite number");
  }
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || end == s.c_str() || *end != '\0') fail("'" + s + "' is not a number");
  if (!std::isfinite(v)) fail("'" + s + "' is not a finite number");
  return v;
}

double Node::num_in(double lo, double hi, const char* unit) const {
  const double v = num();
  if (v < lo || v > hi) {
    char buf[200];
    std::snprintf(buf, sizeof buf, "must be in [%g, %g]%s%s, got %g", lo, hi, unit[0] ? " " : "", unit, v);
    fail(buf);
  }
  return v;
}

long long Node::integer() const {
  if (!node_.IsScalar()) fail("expected an integer");
  const std::string& s = node_.Scalar();
  char* end = nullptr;
  const long long v = std::strtoll(s.c_str(), &end, 10);
  if (s.empty() || *end != '\0') fail("'" + s + "' is not an integer");
  return v;
}

long long Node::integer_in(long long lo, long long hi) const {
  const long long v = integer();
  if (v < lo || v > hi) {
    fail("must be an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " + std::to_string(v));
  }
  return v;
}

bool Node::boolean() const {
  const std::string s = str();
  if (s == "true" || s == "yes" || s == "on") return true;
  if (s == "false" || s == "no" || s == "off") return false;
  fail("'" + s + "' is not a boolean (true/false)");
}

std::vector<double> Node::numbers(size_t expected_count) const {
  if (!node_.IsSequence()) fail("expected a list of numbers");
  if (expected_count != 0 && node_.size() != expected_count) {
    fail("expected " + std::to_string(expected_count) + " numbers, got " + std::to_string(node_.size()));
  }
  std::vector<double> v;
  for (size_t i = 0; i < node_.size(); ++i) v.push_back(at(i).num());
  return v;
}

Eigen::Vector3d Node::vec3() const {
  const auto v = numbers(3);
  return {v[0], v[1], v[2]};
}

Pose Node::pose(std::vector<std::string>* warnings, double max_translation_m) const {
  const Eigen::Vector3d xyz = (*this)["xyz"].vec3();
  if (xyz.norm() > max_translation_m) {
    char buf[200];
    std::snprintf(buf, sizeof buf, "translation of %g m is implausible (limit %g m): is it in millimetres? xyz is in metres",
                  xyz.norm(), max_translation_m);
    (*this)["xyz"].fail(buf);
  }
  const Node q = (*this)["quat_wxyz"];
  const auto v = q.numbers(4);
  const Eigen::Quaterniond quat = checked_unit_quaternion({v[0], v[1], v[2], v[3]}, file_, q.where(), warnings);
  return make_pose(xyz, quat);
}

std::string number(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

void emit_pose(YAML::Emitter& out, const Pose& pose) {
  const auto q = quat_wxyz(pose);
  const Eigen::Vector3d t = pose.translation();
  out << YAML::BeginMap;
  out << YAML::Key << "xyz" << YAML::Value << YAML::Flow << YAML::BeginSeq << number(t.x()) << number(t.y())
      << number(t.z()) << YAML::EndSeq;
  out << YAML::Key << "quat_wxyz" << YAML::Value << YAML::Flow << YAML::BeginSeq << number(q[0]) << number(q[1])
      << number(q[2]) << number(q[3]) << YAML::EndSeq;
  out << YAML::EndMap;
}

}  // namespace binpick::yaml
