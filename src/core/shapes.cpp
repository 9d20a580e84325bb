#include "binpick/core/shapes.h"

namespace binpick {

std::vector<PlacedShape> BinGeometry::wall_shapes() const {
  const double lx = inner_size.x(), ly = inner_size.y(), h = inner_size.z();
  const double t = wall_thickness, f = floor_thickness;
  auto box = [](const std::string& name, const Eigen::Vector3d& size, const Eigen::Vector3d& centre) {
    PlacedShape s{name, Box{size}, Pose::Identity()};
    s.parent_from_shape.translation() = centre;
    return s;
  };
  // Floor under z = 0; side walls outside the inner volume, from the floor's underside up.
  return {
      box(kBinFloor, {lx + 2 * t, ly + 2 * t, f}, {0, 0, -f / 2}),
      box("bin_wall_x_neg", {t, ly + 2 * t, h + f}, {-(lx + t) / 2, 0, (h - f) / 2}),
      box("bin_wall_x_pos", {t, ly + 2 * t, h + f}, {(lx + t) / 2, 0, (h - f) / 2}),
      box("bin_wall_y_neg", {lx, t, h + f}, {0, -(ly + t) / 2, (h - f) / 2}),
      box("bin_wall_y_pos", {lx, t, h + f}, {0, (ly + t) / 2, (h - f) / 2}),
  };
}

}  // namespace binpick
