// Reading binpick's YAML files with errors that name the file, the key path and the
// line: "robots/platform1.cell.yaml: bin.inner_size[2] (line 14): must be in [0.01, 5] m".
// Internal header (yaml-cpp stays out of binpick's public headers).
#pragma once

#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "binpick/core/pose.h"

namespace binpick::yaml {

class Node {
 public:
  // Loads a file; a missing file or a YAML syntax error is an InputError with the line.
  static Node load_file(const std::string& path);
  // Parses text (for tests and embedded snippets); `source` names it in errors.
  static Node load_string(const std::string& text, const std::string& source);

  // Required child: missing -> InputError "missing key 'k'".
  Node operator[](const std::string& key) const;
  std::optional<Node> optional(const std::string& key) const;
  bool has(const std::string& key) const;

  bool is_map() const { return node_.IsMap(); }
  bool is_sequence() const { return node_.IsSequence(); }
  size_t size() const;
  Node at(size_t i) const;
  std::vector<std::string> keys() const;

  std::string str() const;
  double num() const;                                          // finite number
  double num_in(double lo, double hi, const char* unit) const;  // finite and in [lo, hi]
  long long integer() const;
  long long integer_in(long long lo, long long hi) const;
  bool boolean() const;
  std::vector<double> numbers(size_t expected_count = 0) const;  // 0: any count
  Eigen::Vector3d vec3() const;
  // {xyz: [x, y, z], quat_wxyz: [w, x, y, z]}; |xyz| must stay within max_translation_m
  // (catches millimetres written where metres are expected).
  Pose pose(std::vector<std::string>* warnings, double max_translation_m = 50.0) const;

  [[noreturn]] void fail(const std::string& problem) const;

  // After a loader has read what it knows: every key of a mapping the loader read from
  // must be one it asked for (operator[], optional, has, keys), else an InputError
  // naming the key, its line and the nearest known key ("did you mean"). A misspelt key
  // is never silently ignored. Mappings the loader never looked into are not judged.
  // (Duplicate keys are refused when the file is loaded.)
  void check_keys() const;

  const std::string& file() const { return file_; }
  const std::string& path() const { return path_; }
  const YAML::Node& raw() const { return node_; }

 private:
  using Used = std::set<std::string>;
  Node(YAML::Node node, std::string file, std::string path, std::shared_ptr<Used> used)
      : node_(std::move(node)), file_(std::move(file)), path_(std::move(path)), used_(std::move(used)) {}
  std::string where() const;
  std::string child_path(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }
  void check_keys(const YAML::Node& node, const std::string& path) const;

  YAML::Node node_;
  std::string file_;
  std::string path_;
  std::shared_ptr<Used> used_;  // the key paths the loader asked for, shared by the file's nodes
};

// Helpers for writing YAML in the same layout the readers expect. Numbers are written
// in their shortest form that reads back to the same double.
std::string number(double v);
void emit_pose(YAML::Emitter& out, const Pose& pose);

}  // namespace binpick::yaml
