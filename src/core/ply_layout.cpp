#include "core/ply_layout.h"

#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cmath>
#include <cstdlib>
#include <cstring>

#include "binpick/core/error.h"
#include "core/input_file.h"

namespace binpick {
namespace {

struct ScalarType {
  int size = 0;  // bytes
  bool is_float = false;
  bool is_signed = false;
};

bool scalar_type(const std::string& name, ScalarType* t) {
  static const struct {
    const char* a;
    const char* b;
    ScalarType t;
  } kTypes[] = {{"char", "int8", {1, false, true}},      {"uchar", "uint8", {1, false, false}},
                {"short", "int16", {2, false, true}},    {"ushort", "uint16", {2, false, false}},
                {"int", "int32", {4, false, true}},      {"uint", "uint32", {4, false, false}},
                {"float", "float32", {4, true, true}},   {"double", "float64", {8, true, true}}};
  for (const auto& k : kTypes) {
    if (name == k.a || name == k.b) {
      *t = k.t;
      return true;
    }
  }
  return false;
}

struct Property {
  std::string name;
  bool is_list = false;
  ScalarType count;  // lists only
  ScalarType value;
};

struct Element {
  std::string name;
  std::uint64_t count = 0;
  int line = 0;
  std::vector<Property> properties;
  bool is_face() const { return name == "face"; }
};

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.15g", v);
  return buf;
}

constexpr std::uint64_t kMaxListLength = 1024;  // indices per polygon, values per list

// A cursor over the body of either encoding; values come back as doubles (an index of
// a mesh binpick reads fits a double exactly).
class Body {
 public:
  Body(const std::string& path, const std::string& bytes, size_t start, PlyLayout::Format format, int first_line)
      : path_(path), bytes_(bytes), pos_(start), format_(format), line_(first_line) {}

  double next(const ScalarType& t, const std::string& what) {
    return format_ == PlyLayout::Format::kAscii ? next_token(t, what) : next_binary(t, what);
  }

  // After the last element: nothing may follow but whitespace (ascii) or nothing (binary).
  void expect_end() {
    if (format_ == PlyLayout::Format::kAscii) {
      skip_space();
      if (pos_ < bytes_.size()) fail("line " + std::to_string(line_), "data after the last element the header declares");
    } else if (pos_ < bytes_.size()) {
      fail("byte " + std::to_string(pos_), std::to_string(bytes_.size() - pos_) +
                                               " bytes after the last element the header declares");
    }
  }

  [[noreturn]] void fail(const std::string& where, const std::string& problem) const {
    throw InputError(path_, where, problem);
  }

  std::string at() const {
    return format_ == PlyLayout::Format::kAscii ? "line " + std::to_string(line_) : "byte " + std::to_string(pos_);
  }

 private:
  void skip_space() {
    while (pos_ < bytes_.size() && std::isspace(static_cast<unsigned char>(bytes_[pos_]))) {
      if (bytes_[pos_] == '\n') ++line_;
      ++pos_;
    }
  }

  double next_token(const ScalarType& t, const std::string& what) {
    skip_space();
    if (pos_ >= bytes_.size()) fail(at(), "the file ends before " + what + " (fewer items than the header declares)");
    const size_t begin = pos_;
    while (pos_ < bytes_.size() && !std::isspace(static_cast<unsigned char>(bytes_[pos_]))) ++pos_;
    const std::string token = bytes_.substr(begin, pos_ - begin);
    char* end = nullptr;
    const double v = std::strtod(token.c_str(), &end);
    if (end == token.c_str() || *end != '\0') fail(at(), what + ": '" + token.substr(0, 40) + "' is not a number");
    if (!t.is_float && (v != std::floor(v) || (!t.is_signed && v < 0))) {
      fail(at(), what + ": '" + token.substr(0, 40) + "' is not a valid integer of its type");
    }
    return v;
  }

  double next_binary(const ScalarType& t, const std::string& what) {
    if (bytes_.size() - pos_ < static_cast<size_t>(t.size)) {
      fail(at(), "the file ends before " + what + " (fewer items than the header declares)");
    }
    unsigned char b[8];
    std::memcpy(b, bytes_.data() + pos_, static_cast<size_t>(t.size));
    pos_ += static_cast<size_t>(t.size);
    if (format_ == PlyLayout::Format::kBinaryBigEndian) {
      for (int i = 0; i < t.size / 2; ++i) std::swap(b[i], b[t.size - 1 - i]);
    }
    // Little-endian host (x86-64, aarch64) assumed, as Open3D's reader does.
    switch (t.size) {
      case 1: return t.is_signed ? static_cast<double>(static_cast<std::int8_t>(b[0])) : b[0];
      case 2: {
        std::uint16_t u;
        std::memcpy(&u, b, 2);
        return t.is_signed ? static_cast<double>(static_cast<std::int16_t>(u)) : u;
      }
      case 4: {
        if (t.is_float) {
          float f;
          std::memcpy(&f, b, 4);
          return f;
        }
        std::uint32_t u;
        std::memcpy(&u, b, 4);
        return t.is_signed ? static_cast<double>(static_cast<std::int32_t>(u)) : u;
      }
      default: {
        double d;
        std::memcpy(&d, b, 8);
        return d;
      }
    }
  }

  const std::string& path_;
  const std::string& bytes_;
  size_t pos_;
  PlyLayout::Format format_;
  int line_;
};

}  // namespace

PlyLayout check_ply(const std::string& path, const std::string& bytes) {
  PlyLayout out;
  std::vector<Element> elements;
  HeaderLines header(bytes);
  std::string line;
  bool have_format = false, ended = false;
  while (!ended) {
    if (!header.next(&line)) throw InputError(path, "header", "no 'end_header' line");
    const int line_no = header.number();
    const std::string where = header.where();
    if (line_no == 1) {
      if (line != "ply") throw InputError(path, where, "not a PLY file (the first line must be 'ply')");
      continue;
    }
    std::vector<std::string> w;
    for (size_t i = 0; i < line.size();) {
      while (i < line.size() && std::isspace(static_cast<unsigned char>(line[i]))) ++i;
      const size_t b = i;
      while (i < line.size() && !std::isspace(static_cast<unsigned char>(line[i]))) ++i;
      if (i > b) w.push_back(line.substr(b, i - b));
    }
    if (w.empty() || w[0] == "comment" || w[0] == "obj_info") continue;
    if (w[0] == "format") {
      if (w.size() != 3 || w[2] != "1.0") throw InputError(path, where, "expected 'format <encoding> 1.0'");
      if (w[1] == "ascii") out.format = PlyLayout::Format::kAscii;
      else if (w[1] == "binary_little_endian") out.format = PlyLayout::Format::kBinaryLittleEndian;
      else if (w[1] == "binary_big_endian") out.format = PlyLayout::Format::kBinaryBigEndian;
      else throw InputError(path, where, "unknown PLY encoding '" + w[1] + "'");
      have_format = true;
    } else if (w[0] == "element") {
      if (w.size() != 3) throw InputError(path, where, "expected 'element <name> <count>'");
      Element e;
      e.name = w[1];
      e.line = line_no;
      char* end = nullptr;
      errno = 0;
      const unsigned long long n = std::strtoull(w[2].c_str(), &end, 10);
      if (w[2][0] == '-' || *end != '\0' || errno != 0 || n > bytes.size()) {
        // Every item takes at least one byte, so a count above the file's length lies.
        throw InputError(path, where, "element '" + e.name + "' count '" + w[2] + "' is not a count this " +
                                          std::to_string(bytes.size()) + "-byte file can hold");
      }
      e.count = n;
      for (const Element& other : elements) {
        if (other.name == e.name) throw InputError(path, where, "element '" + e.name + "' declared twice");
      }
      elements.push_back(e);
    } else if (w[0] == "property") {
      if (elements.empty()) throw InputError(path, where, "a property before any element");
      Property p;
      bool ok = false;
      if (w.size() == 5 && w[1] == "list") {
        p.is_list = true;
        p.name = w[4];
        ok = scalar_type(w[2], &p.count) && !p.count.is_float && scalar_type(w[3], &p.value);
      } else if (w.size() == 3) {
        p.name = w[2];
        ok = scalar_type(w[1], &p.value);
      }
      if (!ok) throw InputError(path, where, "expected 'property <type> <name>' or 'property list <int type> <type> <name>'");
      elements.back().properties.push_back(p);
    } else if (w[0] == "end_header") {
      ended = true;
    } else {
      throw InputError(path, where, "unknown header keyword '" + w[0].substr(0, 40) + "'");
    }
  }
  if (!have_format) throw InputError(path, "header", "no 'format' line");

  const Element* vertex = nullptr;
  for (const Element& e : elements) {
    if (e.name == "vertex") vertex = &e;
  }
  if (vertex == nullptr) throw InputError(path, "header", "no 'vertex' element");
  for (const char* axis : {"x", "y", "z"}) {
    bool found = false;
    for (const Property& p : vertex->properties) found = found || (p.name == axis && !p.is_list);
    if (!found) throw InputError(path, "line " + std::to_string(vertex->line), std::string("vertex has no '") + axis + "' property");
  }
  out.vertices = vertex->count;
  for (const Property& p : vertex->properties) out.vertex_properties.push_back(p.name);

  Body body(path, bytes, header.body(), out.format, header.number() + 1);
  for (const Element& e : elements) {
    if (e.is_face()) out.faces = e.count;
    for (std::uint64_t item = 0; item < e.count; ++item) {
      const std::string what_item = e.name + " " + std::to_string(item);
      for (const Property& p : e.properties) {
        const std::string what = what_item + " property '" + p.name + "'";
        if (!p.is_list) {
          body.next(p.value, what);
          continue;
        }
        const double n = body.next(p.count, what + " (list length)");
        const bool indices = e.is_face() && (p.name == "vertex_indices" || p.name == "vertex_index");
        if (n < 0 || n > static_cast<double>(kMaxListLength) || (indices && n < 3)) {
          body.fail(body.at(), what + ": list length " + num(n) +
                                   (indices ? " (a face needs 3 to " : " (expected 0 to ") +
                                   std::to_string(kMaxListLength) + ")");
        }
        for (int k = 0; k < static_cast<int>(n); ++k) {
          const double v = body.next(p.value, what);
          if (indices && !(v >= 0 && v < static_cast<double>(out.vertices) && v == std::floor(v))) {
            body.fail(body.at(), what_item + ": vertex index " + num(v) +
                                     " out of range (the file has " + std::to_string(out.vertices) + " vertices)");
          }
        }
      }
    }
  }
  body.expect_end();
  return out;
}

}  // namespace binpick
