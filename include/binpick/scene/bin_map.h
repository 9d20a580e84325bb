// The bin as an occupancy map: an OctoMap octree (octomap 1.9) in the bin frame, built
// from one scan, with the occluded inside of the pile counted as occupied.
//
// Building (BinMap::build):
//  1. map the cloud to the bin frame, bin_from_sensor = bin_from_base * base_from_sensor;
//  2. crop to the bin's outer box plus `margin` (and up to `height_above_rim` over the rim);
//  3. downsample to the voxel grid of the map (one voxel per resolution^3 cell, which is a
//     voxel-grid filter at the map's own resolution);
//  4. occluded space: in every column (x, y cell) inside the bin's inner footprint the
//     voxels from the floor up to the highest observed point are occupied. A sensor above
//     the bin cannot see below the surface, and FCL treats unknown octree space as free,
//     so without this the inside of the pile would look free. Columns without any point
//     (NaN holes, shadows of tall parts) take the highest column within
//     `hole_fill_radius` voxels. The cost: the map holds the pile's volume instead of its
//     surface, which octree pruning keeps small (whole 2^k blocks become single leaves),
//     and a gripper may not enter gaps under overhangs the sensor never saw;
//  5. the occupied voxels are written into the octree top down in one pass, full blocks as
//     pruned leaves, instead of casting a ray per point: free space is never needed
//     (unknown is free), so ray casting would only cost time.
// Besides the octree the map keeps its dense voxel grid and a pyramid of block states
// (empty / mixed / full, blocks up to 32 voxels), which the collision world uses for its
// box, sphere, cylinder and capsule tests. The grid and the pyramid are the map; the
// octree is written from them on first use (save, occupied_leaves, stats, FCL queries
// of meshes), as most picks never need it. Every step is deterministic. The map is
// immutable and cheap to copy (shared state), so several threads may read one map.
//
// Target clearing (BinMap::without_object): a copy of the map without the voxels of one
// object at its estimated pose (its mesh, inflated by a padding), so the tool may touch
// the part it picks while the neighbours still block. Made once per pick: the grid is
// copied, and only the pyramid's blocks and the bounds' faces the object reached are
// recomputed.
//
//   BinMap map = BinMap::build(scan.cloud, base_from_sensor, cell.bin);
//   if (map.status() == BinMapStatus::kNoPointsInBin) { ... }
//   BinMap for_pick = map.without_object(part_mesh, base_from_object, 0.003);
//   for_pick.save("pick.bt");
#pragma once

#include <Eigen/Geometry>
#include <memory>
#include <string>
#include <vector>

#include "binpick/core/pose.h"
#include "binpick/core/shapes.h"
#include "binpick/scene/point_cloud.h"

namespace binpick {

namespace scene_internal {
struct BinMapData;
}

struct BinMapOptions {
  double resolution = 0.005;        // voxel edge, metres
  double margin = 0.02;             // kept around the bin's outer box and below its floor
  double height_above_rim = 0.20;   // points kept up to this far above the rim
  bool fill_occluded = true;        // step 4 above
  int hole_fill_radius = 2;         // voxels; 0 leaves unobserved columns empty
  double wall_clearance = 0.005;    // points this close to an inner wall do not fill columns

  // Throws InputError("bin map options", field, constraint) when out of range.
  void validate() const;
};

enum class BinMapStatus {
  kOk,
  kNoPointsInBin,  // no finite point of the cloud lies in the cropped volume
};

struct BinMapStats {
  size_t input_points = 0;
  size_t finite_points = 0;
  size_t points_in_volume = 0;   // after cropping
  size_t surface_voxels = 0;     // voxels hit by at least one point
  size_t occupied_voxels = 0;    // after filling occluded columns (finest voxels)
  size_t unobserved_columns = 0; // inner columns without points after hole filling
  size_t octree_nodes = 0;
  size_t octree_leaves = 0;
};

// An occupied voxel (or a pruned block of them) in the bin frame.
struct MapVoxel {
  Eigen::Vector3d centre_in_bin;
  double size;
};

class BinMap {
 public:
  // An empty map (no occupied voxels) of the given bin.
  explicit BinMap(const BinGeometry& bin, double resolution = 0.005);

  static BinMap build(const PointCloud& cloud_in_sensor, const Pose& base_from_sensor, const BinGeometry& bin,
                      const BinMapOptions& options = {});

  // Reads a .bt file written by save(); its voxels are in the bin frame of `bin`.
  // Throws InputError(path, ...) for a missing or malformed file.
  static BinMap load(const std::string& path, const BinGeometry& bin);
  // An octomap of the scene made elsewhere (octomap_server, a MoveIt or Tesseract
  // environment): a .bt file whose voxels are in the robot's base frame (`frame` kBase)
  // or in the bin frame (kBin). Its occupied voxels are resampled into a map of the
  // file's resolution as a cloud would be: cropped to the bin's volume (options.margin,
  // options.height_above_rim), every voxel the file's voxels reach marked, and the pile
  // filled below its surface (options.fill_occluded; an octomap leaves the inside of a
  // pile unknown, which collision checks would take as free). Throws InputError naming
  // the file: malformed, a resolution outside [0.5 mm, 10 cm], or occupied voxels of
  // which none lies in the bin's volume (the wrong frame?).
  enum class Frame { kBase, kBin };
  static BinMap from_octomap(const std::string& path, const BinGeometry& bin, Frame frame,
                             BinMapOptions options = {});
  // Writes the octree as a .bt file (octomap's binary format), atomically.
  void save(const std::string& path) const;

  // A copy without the voxels that overlap `mesh` at base_from_object, grown by
  // `padding` metres (the tool may touch its own target). The input map is unchanged.
  BinMap without_object(const TriangleMesh& mesh, const Pose& base_from_object, double padding) const;
  // The same copy of the map's part inside `window_in_bin` only: the blocks of 32 voxels
  // the window touches are kept (their voxels and states as in the full copy), the rest
  // is dropped, and the stats and bounds are those of what is kept. A query whose shapes
  // stay inside the window gets the full copy's answer, for a fraction of its cost (a
  // part's straight lift needs the voxels around it, not the bin's). Throws InputError
  // for a window that is empty or not finite.
  BinMap without_object(const TriangleMesh& mesh, const Pose& base_from_object, double padding,
                        const Eigen::AlignedBox3d& window_in_bin) const;

  BinMapStatus status() const;
  const BinMapStats& stats() const;
  double resolution() const;
  const BinGeometry& bin() const;
  // Smallest box (bin frame) around all occupied voxels; empty() when none.
  Eigen::AlignedBox3d occupied_bounds_in_bin() const;
  bool is_occupied(const Eigen::Vector3d& point_in_base) const;
  size_t occupied_voxel_count() const;
  // The octree's occupied leaves (pruned blocks stay whole), for checks and debugging.
  std::vector<MapVoxel> occupied_leaves() const;

  const scene_internal::BinMapData& data() const { return *data_; }

 private:
  explicit BinMap(std::shared_ptr<const scene_internal::BinMapData> data) : data_(std::move(data)) {}
  std::shared_ptr<const scene_internal::BinMapData> data_;
};

}  // namespace binpick
