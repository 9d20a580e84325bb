// A vendor-style robot support package for tests and benchmarks, written on demand: the
// bundled KUKA KR5 sixx R650 as a ROS-Industrial package would ship it. Its links are
// collision meshes (tessellations of the bundled URDF's primitive shapes, 500 to 3,000
// triangles per link) named by package:// URIs, in every format and unit a vendor uses:
//   base_link  OBJ, metres
//   link_1     binary STL, metres
//   link_2     COLLADA in millimetres (<unit meter="0.001">) with a node transform
//   link_3     binary STL in millimetres, scaled by the URDF (scale="0.001 0.001 0.001")
//   link_4     COLLADA, metres
//   link_5     ASCII STL, metres
//   link_6     COLLADA in millimetres
// plus the ROS-Industrial `base` and `tool0` frames, visual elements, and a MoveIt SRDF
// that disables the adjacent pairs. The layout:
//   ROOT/kr5_support/package.xml
//   ROOT/kr5_support/urdf/kr5_sixx_r650.urdf
//   ROOT/kr5_support/meshes/collision/<link>.{obj,stl,dae}
//   ROOT/kr5_support/config/kr5_sixx_r650.srdf
//   ROOT/cells/platform1_vendor.cell.yaml   (robots/platform1.cell.yaml on this robot)
#pragma once

#include <string>

namespace binpick::test {

struct VendorPackage {
  std::string root;         // the package path (holds kr5_support/)
  std::string package_dir;  // ROOT/kr5_support
  std::string urdf;
  std::string srdf;
  std::string cell;         // a cell file using the package, with robot.package_path and robot.srdf
  std::string cell_no_path; // the same cell without robot.package_path (the package must come from elsewhere)
};

// Writes the package below `root` (created if needed) from the bundled files in
// `source_dir` (the binpick source tree). Every cylinder gets `segments` sides.
VendorPackage write_vendor_package(const std::string& root, const std::string& source_dir, int segments = 64);

// The package written once per process, below the temp folder (one folder per process,
// since ctest runs tests in parallel processes).
const VendorPackage& process_vendor_package(const std::string& source_dir);

}  // namespace binpick::test
