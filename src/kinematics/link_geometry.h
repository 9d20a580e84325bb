// The collision geometry a URDF names by file: resolving its URIs (package://, file://,
// relative and absolute paths) and reading its meshes (STL, COLLADA, OBJ) into what the
// collision layer tests, a convex hull or the triangle mesh itself.
//
// ROS convention, which vendor support packages are written for: package://PKG/rest is
// `rest` inside the folder whose package.xml names PKG, found below the folders of the
// package path (ROS_PACKAGE_PATH); a COLLADA file's <unit> is honoured and its
// <up_axis> is not (URDF meshes are z-up whatever the file says).
#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "binpick/core/shapes.h"
#include "binpick/kinematics/kinematic_chain.h"

namespace binpick::kinematics_internal {

// Where a URDF's resources are looked up.
struct ResourceResolver {
  std::string urdf_dir;                   // relative paths start here
  std::vector<std::string> package_path;  // package:// roots, searched in order

  // The file `uri` names. On failure returns "" and says why in *why: the URI, the
  // package that was not found and every folder searched.
  std::string resolve(const std::string& uri, std::string* why) const;
};

// A link's collision mesh from a file, scaled, as `mode` asks: the convex hull of its
// vertices (Mesh::convex) or every triangle. Throws InputError naming the file for an
// unreadable, empty, non-finite or oversized mesh. A mesh whose vertices are flat (a
// plate) has no solid hull: it is kept as triangles and *note says so. Results are
// cached per file (path, size, modification time), scale and mode, for the process.
struct LinkMesh {
  Mesh mesh;
  std::string note;
};
LinkMesh load_link_mesh(const std::string& path, const Eigen::Vector3d& scale, LinkCollision mode);

}  // namespace binpick::kinematics_internal
