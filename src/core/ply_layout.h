// The layout of a PLY file (clouds and meshes), read and checked before a library reads
// the body: a header that lies (more vertices than the body holds, a binary body declared
// ascii), a face whose vertex index is out of range, or a list length that runs past the
// end of the file is refused here with the element, the item and the line or byte.
//
//   const std::string bytes = read_input_file(path);
//   const PlyLayout ply = check_ply(path, bytes);   // throws InputError
//   // ply.vertices, ply.faces: what the reader must then deliver
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace binpick {

struct PlyLayout {
  enum class Format { kAscii, kBinaryLittleEndian, kBinaryBigEndian };
  Format format = Format::kAscii;
  std::uint64_t vertices = 0;  // items of element "vertex" (with x, y and z)
  std::uint64_t faces = 0;     // items of element "face" (0 when absent)
  std::vector<std::string> vertex_properties;
};

// Parses the header and walks the whole body. Every face must list at least three
// indices of existing vertices; the body must hold exactly what the header declares.
PlyLayout check_ply(const std::string& path, const std::string& bytes);

}  // namespace binpick
