// Reading a file that comes from outside (a scan, a mesh, a URDF, a log export): one
// gate that every reader passes through before it, or a library, looks at the bytes.
//
//   std::string text = read_input_file(path);   // or check_input_file(path) before
//                                               // handing the path to a library
//
// The gate refuses, as InputError naming the path:
//  - a missing file, a directory, a FIFO, a device node or socket (a FIFO would block
//    forever, /dev/zero would be read until memory runs out), a symlink loop;
//  - a file larger than `max_bytes`: no input binpick reads is anywhere near 1 GiB, and
//    a header that declares more data than the file holds is refused by the format's
//    own check against the length returned here.
#pragma once

#include <cstdint>
#include <string>

namespace binpick {

constexpr std::uint64_t kMaxInputBytes = std::uint64_t{1} << 30;  // 1 GiB
constexpr std::uint64_t kMaxTextBytes = std::uint64_t{64} << 20;   // 64 MiB: YAML, URDF, JSON, CSV headers

// The file's length in bytes, once it is known to be a readable regular file.
std::uint64_t check_input_file(const std::string& path, std::uint64_t max_bytes = kMaxInputBytes);

// The whole file; the same checks, and a read that returns fewer bytes than the file's
// length (a file truncated while read) is an error too.
std::string read_input_file(const std::string& path, std::uint64_t max_bytes = kMaxInputBytes);

// The path's extension in lower case, with its dot (".pcd"); "" without one. Readers
// choose the format by it.
std::string lower_extension(const std::string& path);

// The lines of a file's text header, one at a time (a trailing '\r' dropped), with
// their 1-based numbers, and the offset where the bytes after the current line begin
// (a binary body follows the header's last line).
class HeaderLines {
 public:
  explicit HeaderLines(const std::string& bytes) : bytes_(&bytes) {}
  // False when the bytes are used up.
  bool next(std::string* line);
  int number() const { return number_; }
  std::string where() const { return "line " + std::to_string(number_); }
  std::size_t body() const { return pos_ < bytes_->size() ? pos_ : bytes_->size(); }

 private:
  const std::string* bytes_;
  std::size_t pos_ = 0;
  int number_ = 0;
};

}  // namespace binpick
