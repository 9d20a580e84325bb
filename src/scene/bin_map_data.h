// Internal state of a BinMap, shared with the collision world (octomap stays out of the
// public headers).
#pragma once

#include <octomap/OcTree.h>

#include <array>
#include <cstdint>
#include <memory>
#include <mutex>
#include <vector>

#include "binpick/scene/bin_map.h"

namespace binpick::scene_internal {

// Dense occupancy of the finest voxels over the cropped volume, indexed by octomap keys
// relative to `key_origin`. The origin and the dimensions are multiples of kBlock, so
// that every block of kBlock^3 voxels is one octree node.
struct VoxelGrid {
  static constexpr int kBlockLevels = 5;
  static constexpr int kBlock = 1 << kBlockLevels;

  // States of the blocks of 2^l cells per side, levels 1..kBlockLevels (level 0 is
  // `occupied`); level l has dims >> l cells, same order as `occupied`.
  enum BlockState : uint8_t { kEmpty = 0, kMixed = 1, kFull = 2 };

  std::array<int, 3> key_origin{0, 0, 0};
  std::array<int, 3> dims{0, 0, 0};
  std::vector<uint8_t> occupied;  // 0 or 1; x fastest, then y, then z
  std::vector<std::vector<uint8_t>> levels;  // levels[0] unused

  uint8_t block(int level, int bx, int by, int bz) const {
    if (level == 0) return occupied[index(bx, by, bz)] ? kFull : kEmpty;
    const size_t nx = static_cast<size_t>(dims[0] >> level), ny = static_cast<size_t>(dims[1] >> level);
    return levels[level][static_cast<size_t>(bx) + nx * (static_cast<size_t>(by) + ny * static_cast<size_t>(bz))];
  }

  size_t index(int ix, int iy, int iz) const {
    return static_cast<size_t>(ix) + static_cast<size_t>(dims[0]) * (static_cast<size_t>(iy) + static_cast<size_t>(dims[1]) * static_cast<size_t>(iz));
  }
  bool contains(int ix, int iy, int iz) const {
    return ix >= 0 && iy >= 0 && iz >= 0 && ix < dims[0] && iy < dims[1] && iz < dims[2];
  }
};

// The grid and its pyramid are the map; the octree is written from them on first use
// (save, occupied leaves, the octree statistics, FCL queries of shapes the pyramid does
// not test), because most picks never need it and writing it costs more than the rest
// of the build. tree() may be called from several threads at once.
struct BinMapData {
  BinMapData() = default;
  BinMapData(const BinMapData&) = delete;
  BinMapData& operator=(const BinMapData&) = delete;
  ~BinMapData();  // hands the grid's buffers back for reuse (bin_map.cpp)

  BinGeometry bin;
  Pose bin_from_base = Pose::Identity();
  double resolution = 0.005;
  BinMapStatus status = BinMapStatus::kOk;
  mutable BinMapStats stats;  // octree_nodes and octree_leaves are set by tree()
  VoxelGrid grid;
  Eigen::AlignedBox3d occupied_bounds_in_bin;   // empty() when nothing is occupied

  // Never null; empty when nothing is occupied. Defined in bin_map.cpp.
  const std::shared_ptr<const octomap::OcTree>& tree() const;

  mutable std::once_flag tree_once;
  mutable std::shared_ptr<const octomap::OcTree> tree_;
};

}  // namespace binpick::scene_internal
