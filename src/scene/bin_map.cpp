#include "binpick/scene/bin_map.h"

#include <algorithm>
#include <array>
#include <cstdio>
#include <cmath>
#include <fstream>
#include <iterator>
#include <limits>
#include <memory>
#include <sstream>
#include <utility>

#include "binpick/core/error.h"
#include "core/atomic_file.h"
#include "core/input_file.h"
#include "scene/bin_map_data.h"

namespace binpick {
namespace {

using scene_internal::BinMapData;
using scene_internal::VoxelGrid;

constexpr int kKeyCentre = 32768;  // octomap's tree_max_val: key of the cell [0, resolution)
constexpr int kTreeDepth = 16;
// A grid beyond this many voxels is not a bin (it would need gigabytes).
constexpr size_t kMaxGridVoxels = size_t{1} << 28;

int key_of(double coordinate, double inv_resolution) {
  return static_cast<int>(std::floor(coordinate * inv_resolution)) + kKeyCentre;
}
double centre_of(int key, double resolution) { return (key - kKeyCentre + 0.5) * resolution; }

int align_down(int k) { return k & ~(VoxelGrid::kBlock - 1); }
int align_up(int k) { return (k + VoxelGrid::kBlock - 1) & ~(VoxelGrid::kBlock - 1); }

// Grid buffers are recycled per thread: a map's grid is megabytes, and a fresh
// allocation that size is mapped anew by glibc and costs a page fault per page on first
// touch, which on a virtual machine costs more than filling it. Up to kPoolBytes are
// kept, the larger buffers first (a pick holds the scene's map, the copies of its
// candidates and their windows' small copies at once; a pool of a few buffers filled
// with small ones sent every other pick's large ones back to the kernel).
constexpr size_t kPoolBytes = size_t{48} << 20;
struct BufferPool {
  std::vector<std::vector<uint8_t>> buffers;
  size_t bytes = 0;  // their capacities
  ~BufferPool();
};
thread_local bool buffer_pool_gone = false;  // trivially destructible: valid to the thread's end
BufferPool::~BufferPool() { buffer_pool_gone = true; }
BufferPool& buffer_pool() {
  thread_local BufferPool pool;
  return pool;
}

// An empty buffer with room for n bytes from the pool, when it has one: the smallest
// that fits, so that small copies (a window's) leave the large buffers to full ones.
std::vector<uint8_t> pooled_buffer(size_t n) {
  std::vector<uint8_t> out;
  if (n > 0 && !buffer_pool_gone) {
    std::vector<std::vector<uint8_t>>& free = buffer_pool().buffers;
    size_t best = free.size();
    for (size_t i = 0; i < free.size(); ++i) {
      if (free[i].capacity() >= n && (best == free.size() || free[i].capacity() < free[best].capacity())) best = i;
    }
    if (best < free.size()) {
      out = std::move(free[best]);
      free.erase(free.begin() + static_cast<std::ptrdiff_t>(best));
      buffer_pool().bytes -= out.capacity();
    }
  }
  out.clear();
  return out;
}

// A buffer of n zeros.
std::vector<uint8_t> take_buffer(size_t n) {
  std::vector<uint8_t> out = pooled_buffer(n);
  out.assign(n, 0);
  return out;
}

// A copy of `from`, written once (no zeroing first).
std::vector<uint8_t> copy_buffer(const std::vector<uint8_t>& from) {
  std::vector<uint8_t> out = pooled_buffer(from.size());
  out.assign(from.begin(), from.end());
  return out;
}

void give_back(std::vector<uint8_t>* buffer) {
  const size_t size = buffer->capacity();
  if (buffer_pool_gone || size < (size_t{1} << 16) || size > kPoolBytes) return;
  BufferPool& pool = buffer_pool();
  // Room is made by dropping smaller buffers, smallest first.
  while (pool.bytes + size > kPoolBytes) {
    auto smallest = std::min_element(pool.buffers.begin(), pool.buffers.end(),
                                     [](const auto& a, const auto& b) { return a.capacity() < b.capacity(); });
    if (smallest == pool.buffers.end() || smallest->capacity() >= size) return;
    pool.bytes -= smallest->capacity();
    pool.buffers.erase(smallest);
  }
  pool.bytes += size;
  pool.buffers.push_back(std::move(*buffer));
}

// Grid over the keys [key_lo, key_hi] (inclusive), aligned to whole blocks.
VoxelGrid make_grid(const std::array<int, 3>& key_lo, const std::array<int, 3>& key_hi) {
  VoxelGrid g;
  size_t total = 1;
  for (int a = 0; a < 3; ++a) {
    g.key_origin[a] = align_down(std::max(key_lo[a], 0));
    g.dims[a] = align_up(std::min(key_hi[a], 2 * kKeyCentre - 1) + 1) - g.key_origin[a];
    total *= static_cast<size_t>(g.dims[a]);
  }
  if (total > kMaxGridVoxels) throw InputError("bin map", "", "volume of " + std::to_string(total) + " voxels is too large for a bin map");
  g.occupied = take_buffer(total);
  return g;
}

// octomap's OcTree with access to its root, so that the tree can be written top down.
class GridOcTree : public octomap::OcTree {
 public:
  using octomap::OcTree::OcTree;
  octomap::OcTreeNode* make_root() {
    if (root == nullptr) {
      root = new octomap::OcTreeNode();
      ++tree_size;
      size_changed = true;
    }
    return root;
  }
};

// Buffers of one build, kept per thread and reused: fresh large allocations cost page
// faults on every build (about two thirds of the build time on a virtual machine).
struct BuildScratch {
  std::vector<uint64_t> keys;
  std::vector<int> top;
  std::vector<std::pair<size_t, double>> crossings;  // of target clearing
};
BuildScratch& build_scratch() {
  thread_local BuildScratch scratch;
  return scratch;
}

// Block state of cell (x, y, z) of `level` (1..kBlockLevels) from its 8 children.
uint8_t merge_children(const VoxelGrid& g, int level, int x, int y, int z) {
  int full = 0, empty = 0;
  for (int c = 0; c < 8; ++c) {
    const uint8_t st = g.block(level - 1, 2 * x + (c & 1), 2 * y + ((c >> 1) & 1), 2 * z + ((c >> 2) & 1));
    full += st == VoxelGrid::kFull;
    empty += st == VoxelGrid::kEmpty;
  }
  return full == 8 ? VoxelGrid::kFull : (empty == 8 ? VoxelGrid::kEmpty : VoxelGrid::kMixed);
}

size_t level_index(const VoxelGrid& g, int level, int x, int y, int z) {
  const size_t nx = static_cast<size_t>(g.dims[0] >> level), ny = static_cast<size_t>(g.dims[1] >> level);
  return static_cast<size_t>(x) + nx * (static_cast<size_t>(y) + ny * static_cast<size_t>(z));
}

// The pyramid of block states (empty, mixed, full) over the grid, written into
// grid->levels; the first level also counts the occupied voxels and finds their bounds,
// so the grid is read once.
class Pyramid {
 public:
  explicit Pyramid(VoxelGrid* grid) : grid_(*grid) {
    grid->levels.resize(VoxelGrid::kBlockLevels + 1);
    build_level_one();
    for (int l = 2; l <= VoxelGrid::kBlockLevels; ++l) {
      const std::array<int, 3> d{grid->dims[0] >> l, grid->dims[1] >> l, grid->dims[2] >> l};
      std::vector<uint8_t>& state = grid->levels[l];
      state = take_buffer(static_cast<size_t>(d[0]) * d[1] * d[2]);  // all kEmpty
      for (int z = 0; z < d[2]; ++z)
        for (int y = 0; y < d[1]; ++y)
          for (int x = 0; x < d[0]; ++x) state[level_index(*grid, l, x, y, z)] = merge_children(*grid, l, x, y, z);
    }
  }

  size_t count() const { return count_; }
  const std::array<int, 3>& lo() const { return lo_; }
  const std::array<int, 3>& hi() const { return hi_; }

 private:
  void build_level_one() {
    const std::array<int, 3>& d = grid_.dims;
    const std::array<int, 3> one{d[0] / 2, d[1] / 2, d[2] / 2};
    std::vector<uint8_t>& state = grid_.levels[1];
    state = take_buffer(static_cast<size_t>(one[0]) * one[1] * one[2]);  // all kEmpty
    lo_ = {d[0], d[1], d[2]};
    hi_ = {-1, -1, -1};
    const size_t dy = static_cast<size_t>(d[0]), dz = dy * static_cast<size_t>(d[1]);
    const uint8_t* occ = grid_.occupied.data();
    for (int z = 0; z < one[2]; ++z) {
      for (int y = 0; y < one[1]; ++y) {
        const uint8_t* r00 = occ + grid_.index(0, 2 * y, 2 * z);
        const uint8_t *r01 = r00 + dy, *r10 = r00 + dz, *r11 = r00 + dz + dy;
        uint8_t* out = state.data() + level_index(grid_, 1, 0, y, z);
        for (int x = 0; x < one[0]; ++x) {
          const int a = 2 * x, b = 2 * x + 1;
          const int low_x = r00[a] + r01[a] + r10[a] + r11[a], high_x = r00[b] + r01[b] + r10[b] + r11[b];
          const int sum = low_x + high_x;
          if (sum == 0) continue;
          out[x] = sum == 8 ? VoxelGrid::kFull : VoxelGrid::kMixed;
          count_ += static_cast<size_t>(sum);
          const int low_y = r00[a] + r00[b] + r10[a] + r10[b], high_y = r01[a] + r01[b] + r11[a] + r11[b];
          const int low_z = r00[a] + r00[b] + r01[a] + r01[b], high_z = r10[a] + r10[b] + r11[a] + r11[b];
          lo_ = {std::min(lo_[0], low_x ? a : b), std::min(lo_[1], low_y ? 2 * y : 2 * y + 1),
                 std::min(lo_[2], low_z ? 2 * z : 2 * z + 1)};
          hi_ = {std::max(hi_[0], high_x ? b : a), std::max(hi_[1], high_y ? 2 * y + 1 : 2 * y),
                 std::max(hi_[2], high_z ? 2 * z + 1 : 2 * z)};
        }
      }
    }
  }

  VoxelGrid& grid_;
  size_t count_ = 0;
  std::array<int, 3> lo_{0, 0, 0}, hi_{-1, -1, -1};
};

// Recomputes the pyramid over the grid cells [lo, hi] (inclusive) after they changed.
void update_pyramid(VoxelGrid* grid, const std::array<int, 3>& lo, const std::array<int, 3>& hi) {
  for (int l = 1; l <= VoxelGrid::kBlockLevels; ++l) {
    for (int z = lo[2] >> l; z <= hi[2] >> l; ++z)
      for (int y = lo[1] >> l; y <= hi[1] >> l; ++y)
        for (int x = lo[0] >> l; x <= hi[0] >> l; ++x)
          grid->levels[l][level_index(*grid, l, x, y, z)] = merge_children(*grid, l, x, y, z);
  }
}

// Writes the grid into an octree from its pyramid: one pass from the root that creates
// only non-empty nodes and stops at full blocks, which become pruned leaves.
class TreeWriter {
 public:
  TreeWriter(const VoxelGrid& grid, GridOcTree* tree) : grid_(grid), tree_(tree) {
    occupied_log_odds_ = tree->getClampingThresMaxLog();
  }

  void write() {
    recurse(tree_->make_root(), kTreeDepth, {0, 0, 0});
    tree_->updateInnerOccupancy();
  }

 private:
  // State of the node of 2^level keys per side whose lowest key is `key`.
  uint8_t classify(const std::array<int, 3>& key, int level) const {
    const int size = 1 << level;
    std::array<int, 3> lo, hi;  // grid cells covered, [lo, hi)
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::max(key[a] - grid_.key_origin[a], 0);
      hi[a] = std::min(key[a] + size - grid_.key_origin[a], grid_.dims[a]);
      if (lo[a] >= hi[a]) return VoxelGrid::kEmpty;
    }
    // Aligned: exactly one cell of that level.
    if (level <= VoxelGrid::kBlockLevels) return grid_.block(level, lo[0] >> level, lo[1] >> level, lo[2] >> level);
    const int s = VoxelGrid::kBlockLevels;
    for (int z = lo[2] >> s; z < hi[2] >> s; ++z)
      for (int y = lo[1] >> s; y < hi[1] >> s; ++y)
        for (int x = lo[0] >> s; x < hi[0] >> s; ++x)
          if (grid_.block(s, x, y, z) != VoxelGrid::kEmpty) return VoxelGrid::kMixed;
    return VoxelGrid::kEmpty;
  }

  void recurse(octomap::OcTreeNode* node, int level, const std::array<int, 3>& key) {
    const int half = 1 << (level - 1);
    for (unsigned c = 0; c < 8; ++c) {
      const std::array<int, 3> child_key{key[0] + (c & 1 ? half : 0), key[1] + (c & 2 ? half : 0),
                                         key[2] + (c & 4 ? half : 0)};
      const uint8_t state = classify(child_key, level - 1);
      if (state == VoxelGrid::kEmpty) continue;
      octomap::OcTreeNode* child = tree_->createNodeChild(node, c);
      if (state == VoxelGrid::kFull) {
        child->setLogOdds(occupied_log_odds_);
      } else {
        recurse(child, level - 1, child_key);
      }
    }
  }

  const VoxelGrid& grid_;
  GridOcTree* tree_;
  float occupied_log_odds_ = 0;
};

// The box (bin frame) of the grid cells [lo, hi] (inclusive).
Eigen::AlignedBox3d cell_box(const VoxelGrid& g, double r, const std::array<int, 3>& lo, const std::array<int, 3>& hi) {
  Eigen::Vector3d min_corner, max_corner;
  for (int a = 0; a < 3; ++a) {
    min_corner[a] = (g.key_origin[a] + lo[a] - kKeyCentre) * r;
    max_corner[a] = (g.key_origin[a] + hi[a] + 1 - kKeyCentre) * r;
  }
  return Eigen::AlignedBox3d(min_corner, max_corner);
}

// Fills the pyramid, the bounds and the voxel count of `data` from its grid.
void finish(BinMapData* data) {
  const Pyramid pyramid(&data->grid);
  data->stats.occupied_voxels = pyramid.count();
  data->occupied_bounds_in_bin.setEmpty();
  if (pyramid.count() > 0) data->occupied_bounds_in_bin = cell_box(data->grid, data->resolution, pyramid.lo(), pyramid.hi());
}

void check_bin(const BinGeometry& bin, const char* source) {
  if (!(bin.inner_size.allFinite() && bin.inner_size.minCoeff() > 0)) {
    throw InputError(source, "bin.inner_size", "must be positive");
  }
}

}  // namespace

namespace scene_internal {

BinMapData::~BinMapData() {
  give_back(&grid.occupied);
  for (std::vector<uint8_t>& level : grid.levels) give_back(&level);
}

const std::shared_ptr<const octomap::OcTree>& BinMapData::tree() const {
  std::call_once(tree_once, [this] {
    auto t = std::make_shared<GridOcTree>(resolution);
    if (stats.occupied_voxels > 0) TreeWriter(grid, t.get()).write();
    stats.octree_nodes = t->size();
    stats.octree_leaves = t->size() == 0 ? 0 : t->getNumLeafNodes();
    tree_ = std::move(t);
  });
  return tree_;
}

}  // namespace scene_internal

void BinMapOptions::validate() const {
  const char* src = "bin map options";
  auto check = [&](bool ok, const char* field, const std::string& constraint) {
    if (!ok) throw InputError(src, field, "violated constraint: " + constraint);
  };
  check(std::isfinite(resolution) && resolution >= 0.0005 && resolution <= 0.1, "resolution",
        "resolution in [0.0005, 0.1] m, got " + std::to_string(resolution));
  check(std::isfinite(margin) && margin >= 0 && margin <= 1, "margin", "margin in [0, 1] m");
  check(std::isfinite(height_above_rim) && height_above_rim >= 0 && height_above_rim <= 2, "height_above_rim",
        "height_above_rim in [0, 2] m");
  check(hole_fill_radius >= 0 && hole_fill_radius <= 50, "hole_fill_radius", "hole_fill_radius in [0, 50] voxels");
  check(std::isfinite(wall_clearance) && wall_clearance >= 0 && wall_clearance <= 0.1, "wall_clearance",
        "wall_clearance in [0, 0.1] m");
}

BinMap::BinMap(const BinGeometry& bin, double resolution) {
  check_bin(bin, "bin map");
  auto data = std::make_shared<BinMapData>();
  data->bin = bin;
  data->bin_from_base = bin.base_from_bin.inverse();
  data->resolution = resolution;
  data->status = BinMapStatus::kNoPointsInBin;
  finish(data.get());
  data_ = std::move(data);
}

BinMap BinMap::build(const PointCloud& cloud_in_sensor, const Pose& base_from_sensor, const BinGeometry& bin,
                     const BinMapOptions& options) {
  options.validate();
  check_bin(bin, "bin map");
  if (!base_from_sensor.matrix().allFinite()) throw InputError("bin map", "base_from_sensor", "pose is not finite");
  auto data = std::make_shared<BinMapData>();
  data->bin = bin;
  data->bin_from_base = bin.base_from_bin.inverse();
  data->resolution = options.resolution;
  const double res = options.resolution, inv_res = 1.0 / res;

  // The cropped volume in the bin frame: the outer box of walls and floor plus margin.
  const Eigen::Vector3d inner = bin.inner_size;
  const Eigen::Vector3d crop_max(inner.x() / 2 + bin.wall_thickness + options.margin,
                                 inner.y() / 2 + bin.wall_thickness + options.margin,
                                 inner.z() + options.height_above_rim);
  const Eigen::Vector3d crop_min(-crop_max.x(), -crop_max.y(), -(bin.floor_thickness + options.margin));
  std::array<int, 3> key_lo, key_hi;
  for (int a = 0; a < 3; ++a) {
    key_lo[a] = key_of(crop_min[a], inv_res);
    key_hi[a] = key_of(crop_max[a], inv_res);
  }
  const Pose bin_from_sensor = data->bin_from_base * base_from_sensor;
  const Eigen::Matrix3d R = bin_from_sensor.linear();
  const Eigen::Vector3d t = bin_from_sensor.translation();
  const double fill_x = inner.x() / 2 - options.wall_clearance, fill_y = inner.y() / 2 - options.wall_clearance;
  BinMapStats& st = data->stats;
  st.input_points = cloud_in_sensor.points.size();

  // Pass 1: the keys of the points in the volume, packed with a flag for points that
  // may fill their column; the grid then spans only the heights that occur (the room
  // above the rim is mostly empty).
  constexpr uint64_t kFillsColumn = uint64_t{1} << 48;
  std::vector<uint64_t>& keys = build_scratch().keys;
  keys.clear();
  keys.reserve(cloud_in_sensor.points.size());
  int z_lo = key_hi[2], z_hi = key_lo[2];
  for (const Eigen::Vector3f& p_sensor : cloud_in_sensor.points) {
    if (!p_sensor.allFinite()) continue;
    ++st.finite_points;
    const Eigen::Vector3d p = R * p_sensor.cast<double>() + t;
    // Written so that a NaN coordinate fails the test (every comparison with NaN is false).
    if (!((p.array() >= crop_min.array()).all() && (p.array() <= crop_max.array()).all())) continue;
    const int kx = std::clamp(key_of(p.x(), inv_res), key_lo[0], key_hi[0]);
    const int ky = std::clamp(key_of(p.y(), inv_res), key_lo[1], key_hi[1]);
    const int kz = std::clamp(key_of(p.z(), inv_res), key_lo[2], key_hi[2]);
    z_lo = std::min(z_lo, kz);
    z_hi = std::max(z_hi, kz);
    const bool fills = std::abs(p.x()) < fill_x && std::abs(p.y()) < fill_y;
    keys.push_back(uint64_t(kx) | uint64_t(ky) << 16 | uint64_t(kz) << 32 | (fills ? kFillsColumn : 0));
  }
  st.points_in_volume = keys.size();
  if (keys.empty()) {
    z_lo = z_hi = kKeyCentre;
  } else if (options.fill_occluded) {
    z_lo = std::min(z_lo, kKeyCentre);  // columns fill down to the floor
  }
  data->grid = make_grid({key_lo[0], key_lo[1], z_lo}, {key_hi[0], key_hi[1], z_hi});
  VoxelGrid& g = data->grid;

  // Pass 2: mark the voxels; note the highest observed cell per column (-1: none).
  const int nx = g.dims[0], ny = g.dims[1];
  std::vector<int>& top = build_scratch().top;
  top.assign(static_cast<size_t>(nx) * ny, -1);
  for (const uint64_t k : keys) {
    const int ix = static_cast<int>(k & 0xffff) - g.key_origin[0];
    const int iy = static_cast<int>((k >> 16) & 0xffff) - g.key_origin[1];
    const int iz = static_cast<int>((k >> 32) & 0xffff) - g.key_origin[2];
    uint8_t& cell = g.occupied[g.index(ix, iy, iz)];
    st.surface_voxels += cell == 0;
    cell = 1;
    if (k & kFillsColumn) {
      int& column_top = top[static_cast<size_t>(ix) + static_cast<size_t>(nx) * iy];
      column_top = std::max(column_top, iz);
    }
  }
  data->status = st.points_in_volume == 0 ? BinMapStatus::kNoPointsInBin : BinMapStatus::kOk;

  if (options.fill_occluded && data->status == BinMapStatus::kOk) {
    const int floor_iz = kKeyCentre - g.key_origin[2];  // the first cell above z = 0
    const int r = options.hole_fill_radius;
    for (int iy = 0; iy < ny; ++iy) {
      for (int ix = 0; ix < nx; ++ix) {
        const double xc = centre_of(g.key_origin[0] + ix, res), yc = centre_of(g.key_origin[1] + iy, res);
        if (std::abs(xc) >= inner.x() / 2 || std::abs(yc) >= inner.y() / 2) continue;
        int column_top = top[static_cast<size_t>(ix) + static_cast<size_t>(nx) * iy];
        if (column_top < 0) {
          // A hole: assume the highest neighbouring surface (a shadow or a lost return).
          for (int dy = -r; dy <= r; ++dy)
            for (int dx = -r; dx <= r; ++dx) {
              const int jx = ix + dx, jy = iy + dy;
              if (jx < 0 || jy < 0 || jx >= nx || jy >= ny) continue;
              column_top = std::max(column_top, top[static_cast<size_t>(jx) + static_cast<size_t>(nx) * jy]);
            }
          if (column_top < 0) {
            ++st.unobserved_columns;
            continue;
          }
        }
        for (int iz = floor_iz; iz <= column_top; ++iz) g.occupied[g.index(ix, iy, iz)] = 1;
      }
    }
  }
  finish(data.get());
  return BinMap(std::move(data));
}

namespace {

// The header and body of an octomap binary (.bt) file, checked before octomap reads it:
// octomap takes the resolution and tree type on trust and reads the body without
// checking for its end. The body is the tree in preorder, two bytes per inner node, two
// bits per child (00 none, 01 occupied leaf, 10 free leaf, 11 inner node).
struct BtLayout {
  double resolution = 0;
  size_t body = 0;     // offset of the tree's bytes
  long long nodes = 0; // as the header says (and the tree has)
};

BtLayout check_bt(const std::string& path, const std::string& bytes) {
  HeaderLines header(bytes);
  std::string line, id;
  long long size = -1;
  double res = 0;
  bool data = false;
  while (!data) {
    if (!header.next(&line)) throw InputError(path, "header", "no 'data' line");
    const std::string where = header.where();
    if (header.number() == 1) {
      if (line.rfind("# Octomap OcTree binary file", 0) != 0) throw InputError(path, where, "not an octomap binary (.bt) file");
      continue;
    }
    std::istringstream ss(line);
    std::string key, extra;
    ss >> key;
    if (key.empty() || key[0] == '#') continue;
    if (key == "id") {
      ss >> id;
      if (id != "OcTree") throw InputError(path, where, "tree type '" + id.substr(0, 40) + "': binpick reads OcTree maps only");
    } else if (key == "size") {
      if (!(ss >> size) || size < 0) throw InputError(path, where, "size must be a node count >= 0");
    } else if (key == "res") {
      if (!(ss >> res) || !(res >= 1e-4 && res <= 1.0)) {
        throw InputError(path, where, "resolution must be in [0.0001, 1] m (a bin map's voxels are millimetres to centimetres)");
      }
    } else if (key == "data") {
      data = true;
    } else {
      throw InputError(path, where, "unknown header keyword '" + key.substr(0, 40) + "'");
    }
    if (ss >> extra) throw InputError(path, where, "unexpected '" + extra.substr(0, 40) + "' after the value");
  }
  if (id.empty()) throw InputError(path, "header", "no 'id' line");
  if (size < 0) throw InputError(path, "header", "no 'size' line");
  if (res == 0) throw InputError(path, "header", "no 'res' line");
  const size_t body = header.body();
  long long nodes = 0;
  size_t at = body;
  if (size > 0) {
    nodes = 1;
    std::vector<int> stack{0};  // depths of the inner nodes still to read, next on top
    while (!stack.empty()) {
      const int depth = stack.back();
      stack.pop_back();
      if (bytes.size() - at < 2) {
        throw InputError(path, "byte " + std::to_string(at), "the tree ends early (truncated file?)");
      }
      const unsigned char b[2] = {static_cast<unsigned char>(bytes[at]), static_cast<unsigned char>(bytes[at + 1])};
      at += 2;
      std::vector<int> inner;
      for (int child = 0; child < 8; ++child) {
        const unsigned bits = (b[child / 4] >> (2 * (child % 4))) & 3u;
        if (bits != 0) ++nodes;
        if (bits == 3) inner.push_back(depth + 1);
      }
      if (!inner.empty() && depth + 1 >= kTreeDepth) {
        throw InputError(path, "byte " + std::to_string(at - 2), "the tree is deeper than octomap's 16 levels");
      }
      for (auto it = inner.rbegin(); it != inner.rend(); ++it) stack.push_back(*it);
    }
  }
  if (at != bytes.size()) {
    throw InputError(path, "byte " + std::to_string(at), std::to_string(bytes.size() - at) + " bytes after the tree");
  }
  if (nodes != size) {
    throw InputError(path, "size", "the header says " + std::to_string(size) + " nodes, the tree has " + std::to_string(nodes));
  }
  return {res, body, nodes};
}

// The tree of a .bt file, checked first; its data read without octomap's header parser,
// which prints "Reading binary octree type ..." and "done." to standard error.
std::unique_ptr<octomap::OcTree> read_bt(const std::string& path, const std::string& bytes) {
  const BtLayout bt = check_bt(path, bytes);
  auto tree = std::make_unique<octomap::OcTree>(bt.resolution);
  if (bt.nodes > 0) {
    std::istringstream in(bytes.substr(bt.body));
    tree->readBinaryData(in);
    if (!in) throw InputError(path, "", "malformed octomap binary (.bt) data");
  }
  return tree;
}

}  // namespace

BinMap BinMap::load(const std::string& path, const BinGeometry& bin) {
  check_bin(bin, path.c_str());
  const std::unique_ptr<octomap::OcTree> read = read_bt(path, read_input_file(path));
  const octomap::OcTree& tree = *read;

  auto data = std::make_shared<BinMapData>();
  data->bin = bin;
  data->bin_from_base = bin.base_from_bin.inverse();
  data->resolution = tree.getResolution();
  // The grid spans the occupied leaves (pruned leaves cover 2^k cells per side).
  std::array<int, 3> lo{2 * kKeyCentre, 2 * kKeyCentre, 2 * kKeyCentre}, hi{-1, -1, -1};
  size_t leaves = 0;
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    if (!tree.isNodeOccupied(*it)) continue;
    ++leaves;
    const int size = 1 << (kTreeDepth - static_cast<int>(it.getDepth()));
    const octomap::OcTreeKey k = it.getIndexKey();
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], static_cast<int>(k[a]));
      hi[a] = std::max(hi[a], static_cast<int>(k[a]) + size - 1);
    }
  }
  if (leaves == 0) {
    data->grid = VoxelGrid{};
    data->status = BinMapStatus::kNoPointsInBin;
  } else {
    try {
      data->grid = make_grid(lo, hi);
    } catch (const InputError& e) {
      throw InputError(path, "", e.problem());
    }
    VoxelGrid& g = data->grid;
    for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
      if (!tree.isNodeOccupied(*it)) continue;
      const int size = 1 << (kTreeDepth - static_cast<int>(it.getDepth()));
      const octomap::OcTreeKey k = it.getIndexKey();
      for (int z = 0; z < size; ++z)
        for (int y = 0; y < size; ++y)
          for (int x = 0; x < size; ++x)
            g.occupied[g.index(k[0] + x - g.key_origin[0], k[1] + y - g.key_origin[1], k[2] + z - g.key_origin[2])] = 1;
    }
  }
  finish(data.get());
  return BinMap(std::move(data));
}

BinMap BinMap::from_octomap(const std::string& path, const BinGeometry& bin, Frame frame, BinMapOptions options) {
  check_bin(bin, path.c_str());
  const std::unique_ptr<octomap::OcTree> read = read_bt(path, read_input_file(path));
  const octomap::OcTree& tree = *read;
  const double res = tree.getResolution();
  if (!(res >= 0.0005 && res <= 0.1)) {
    char buf[120];
    std::snprintf(buf, sizeof buf, "resolution %.6g m is outside [0.0005, 0.1] m for a bin map", res);
    throw InputError(path, "res", buf);
  }
  options.resolution = res;
  options.validate();

  // The crop volume in the bin frame, as BinMap::build uses it.
  const Eigen::Vector3d inner = bin.inner_size;
  const Eigen::Vector3d crop_max(inner.x() / 2 + bin.wall_thickness + options.margin,
                                 inner.y() / 2 + bin.wall_thickness + options.margin, inner.z() + options.height_above_rim);
  const Eigen::Vector3d crop_min(-crop_max.x(), -crop_max.y(), -(bin.floor_thickness + options.margin));
  const Eigen::AlignedBox3d crop(crop_min, crop_max);
  const Pose bin_from_map = frame == Frame::kBase ? bin.base_from_bin.inverse() : Pose::Identity();
  const Pose map_from_bin = bin_from_map.inverse();

  // Points at most half a voxel apart over each occupied leaf (inside it by a hair, so
  // that a leaf aligned with the new grid marks exactly its own voxels): every voxel of
  // the new grid a leaf overlaps gets a point. Only the part inside the crop volume.
  std::vector<Eigen::Vector3f> points;
  size_t occupied = 0;
  const double step = res / 2, inset = res * 1e-3;
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    if (!tree.isNodeOccupied(*it)) continue;
    ++occupied;
    const double size = it.getSize();
    const Eigen::Vector3d c(it.getX(), it.getY(), it.getZ());
    const Eigen::Vector3d lo_map = c - Eigen::Vector3d::Constant(size / 2 - inset);
    const Eigen::Vector3d hi_map = c + Eigen::Vector3d::Constant(size / 2 - inset);
    Eigen::AlignedBox3d in_bin;
    for (int k = 0; k < 8; ++k) {
      in_bin.extend(bin_from_map * Eigen::Vector3d(k & 1 ? hi_map.x() : lo_map.x(), k & 2 ? hi_map.y() : lo_map.y(),
                                                   k & 4 ? hi_map.z() : lo_map.z()));
    }
    if (!in_bin.intersects(crop)) continue;
    const Eigen::AlignedBox3d part = in_bin.intersection(crop);
    std::array<int, 3> n;
    for (int a = 0; a < 3; ++a) n[a] = std::max(1, static_cast<int>(std::ceil(part.sizes()[a] / step))) + 1;
    for (int z = 0; z < n[2]; ++z)
      for (int y = 0; y < n[1]; ++y)
        for (int x = 0; x < n[0]; ++x) {
          const Eigen::Vector3d f(static_cast<double>(x) / (n[0] - 1), static_cast<double>(y) / (n[1] - 1),
                                  static_cast<double>(z) / (n[2] - 1));
          const Eigen::Vector3d p = part.min() + part.sizes().cwiseProduct(f);
          const Eigen::Vector3d q = map_from_bin * p;  // keep the points of the leaf itself
          if ((q.array() >= lo_map.array() - 1e-12).all() && (q.array() <= hi_map.array() + 1e-12).all()) {
            points.push_back(p.cast<float>());
          }
        }
  }
  if (occupied > 0 && points.empty()) {
    throw InputError(path, "", "none of its " + std::to_string(occupied) + " occupied voxels lies in the bin's volume (" +
                                   (frame == Frame::kBase ? "read in the robot's base frame" : "read in the bin frame") +
                                   "): is the map in the other frame, or of another cell?");
  }
  return build(PointCloud::unorganised(std::move(points)), bin.base_from_bin, bin, options);
}

void BinMap::save(const std::string& path) const {
  std::ostringstream out;
  // octomap's own header (as writeBinaryConst writes it, which also prints "done." to
  // standard error), then the tree's data.
  const octomap::OcTree* tree = data_->tree().get();
  out.precision(17);
  out << "# Octomap OcTree binary file\nid " << tree->getTreeType() << "\nsize " << tree->size() << "\nres "
      << tree->getResolution() << "\ndata\n";
  tree->writeBinaryData(out);
  if (!out) throw InputError(path, "", "cannot encode the octree");
  write_file_atomically(path, out.str());
}

namespace {

// Clears the cells of `mesh` at bin_from_object, grown by `padding`, from the grid (the
// pyramid is not updated); returns how many occupied cells were cleared and widens
// [*lo_out, *hi_out] (grid indices) over them.
size_t clear_mesh_cells(VoxelGrid& g, double res, const TriangleMesh& mesh, const Pose& bin_from_object, double padding,
                        std::array<int, 3>* lo_out, std::array<int, 3>* hi_out) {
  const double inv_res = 1.0 / res;
  std::vector<Eigen::Vector3d> v;
  v.reserve(mesh.vertices.size());
  Eigen::AlignedBox3d box;
  for (const auto& p : mesh.vertices) {
    v.push_back(bin_from_object * p);
    box.extend(v.back());
  }

  // Cells of the object, in grid indices over the mesh box: its surface (sampled at
  // half a voxel, so thin sheets are caught) and its inside (vertical rays through the
  // cell centres, inside between pairs of crossings).
  std::array<int, 3> lo, hi;
  for (int a = 0; a < 3; ++a) {
    lo[a] = key_of(box.min()[a], inv_res) - g.key_origin[a];
    hi[a] = key_of(box.max()[a], inv_res) - g.key_origin[a];
  }
  const std::array<int, 3> n{hi[0] - lo[0] + 1, hi[1] - lo[1] + 1, hi[2] - lo[2] + 1};
  std::vector<uint8_t> object_cells(static_cast<size_t>(n[0]) * n[1] * n[2], 0);
  auto local = [&](int x, int y, int z) { return static_cast<size_t>(x) + static_cast<size_t>(n[0]) * (y + static_cast<size_t>(n[1]) * z); };
  auto mark_point = [&](const Eigen::Vector3d& p) {
    const int x = std::clamp(key_of(p.x(), inv_res) - g.key_origin[0] - lo[0], 0, n[0] - 1);
    const int y = std::clamp(key_of(p.y(), inv_res) - g.key_origin[1] - lo[1], 0, n[1] - 1);
    const int z = std::clamp(key_of(p.z(), inv_res) - g.key_origin[2] - lo[2], 0, n[2] - 1);
    object_cells[local(x, y, z)] = 1;
  };
  for (const Eigen::Vector3i& tri : mesh.triangles) {
    const Eigen::Vector3d &a = v[tri[0]], &b = v[tri[1]], &c = v[tri[2]];
    const double longest = std::max({(b - a).norm(), (c - a).norm(), (c - b).norm()});
    const int steps = std::max(1, static_cast<int>(std::ceil(longest / (0.5 * res))));
    for (int i = 0; i <= steps; ++i)
      for (int j = 0; i + j <= steps; ++j) {
        const double u = double(i) / steps, w = double(j) / steps;
        mark_point(a + u * (b - a) + w * (c - a));
      }
  }
  // The crossings of each column's ray, found per triangle over the columns its
  // projection covers: (column, z) pairs, sorted by column and then height.
  std::vector<std::pair<size_t, double>>& crossings = build_scratch().crossings;
  crossings.clear();
  const double x0 = centre_of(g.key_origin[0] + lo[0], res), y0 = centre_of(g.key_origin[1] + lo[1], res);
  for (const Eigen::Vector3i& tri : mesh.triangles) {
    const Eigen::Vector3d &a = v[tri[0]], &b = v[tri[1]], &c = v[tri[2]];
    // Barycentric coordinates of (px, py) in the triangle's projection onto xy.
    const double det = (b.x() - a.x()) * (c.y() - a.y()) - (c.x() - a.x()) * (b.y() - a.y());
    if (std::abs(det) < 1e-18) continue;
    // Columns whose centre may lie in the projection (one column of slack each side).
    const int cx0 = std::max(0, static_cast<int>(std::floor((std::min({a.x(), b.x(), c.x()}) - x0) * inv_res)));
    const int cx1 = std::min(n[0] - 1, static_cast<int>(std::ceil((std::max({a.x(), b.x(), c.x()}) - x0) * inv_res)));
    const int cy0 = std::max(0, static_cast<int>(std::floor((std::min({a.y(), b.y(), c.y()}) - y0) * inv_res)));
    const int cy1 = std::min(n[1] - 1, static_cast<int>(std::ceil((std::max({a.y(), b.y(), c.y()}) - y0) * inv_res)));
    for (int y = cy0; y <= cy1; ++y) {
      for (int x = cx0; x <= cx1; ++x) {
        const double px = centre_of(g.key_origin[0] + lo[0] + x, res), py = centre_of(g.key_origin[1] + lo[1] + y, res);
        const double l1 = ((px - a.x()) * (c.y() - a.y()) - (c.x() - a.x()) * (py - a.y())) / det;
        const double l2 = ((b.x() - a.x()) * (py - a.y()) - (px - a.x()) * (b.y() - a.y())) / det;
        if (l1 < 0 || l2 < 0 || l1 + l2 > 1) continue;
        crossings.emplace_back(static_cast<size_t>(x) + static_cast<size_t>(n[0]) * y,
                               a.z() + l1 * (b.z() - a.z()) + l2 * (c.z() - a.z()));
      }
    }
  }
  std::sort(crossings.begin(), crossings.end());
  for (size_t begin = 0; begin < crossings.size();) {
    size_t end = begin;
    while (end < crossings.size() && crossings[end].first == crossings[begin].first) ++end;
    const int x = static_cast<int>(crossings[begin].first % static_cast<size_t>(n[0]));
    const int y = static_cast<int>(crossings[begin].first / static_cast<size_t>(n[0]));
    // An odd count (an open mesh, or a ray through an edge counted twice) keeps the span.
    auto fill = [&](double from, double to) {
      const int z0 = std::max(key_of(from, inv_res) - g.key_origin[2] - lo[2], 0);
      const int z1 = std::min(key_of(to, inv_res) - g.key_origin[2] - lo[2], n[2] - 1);
      for (int z = z0; z <= z1; ++z) object_cells[local(x, y, z)] = 1;
    };
    if ((end - begin) % 2 == 1) {
      fill(crossings[begin].second, crossings[end - 1].second);
    } else {
      for (size_t k = begin; k + 1 < end; k += 2) fill(crossings[k].second, crossings[k + 1].second);
    }
    begin = end;
  }

  // Grow by the padding (whole voxels, a ball) and clear, noting the cleared cells' range.
  const int r = static_cast<int>(std::ceil(padding * inv_res - 1e-9));
  size_t cleared = 0;
  std::array<int, 3>& changed_lo = *lo_out;
  std::array<int, 3>& changed_hi = *hi_out;
  for (int z = 0; z < n[2]; ++z)
    for (int y = 0; y < n[1]; ++y)
      for (int x = 0; x < n[0]; ++x) {
        if (!object_cells[local(x, y, z)]) continue;
        for (int dz = -r; dz <= r; ++dz)
          for (int dy = -r; dy <= r; ++dy)
            for (int dx = -r; dx <= r; ++dx) {
              if (dx * dx + dy * dy + dz * dz > r * r) continue;
              const int gx = lo[0] + x + dx, gy = lo[1] + y + dy, gz = lo[2] + z + dz;
              if (!g.contains(gx, gy, gz)) continue;
              uint8_t& cell = g.occupied[g.index(gx, gy, gz)];
              if (cell == 0) continue;
              cell = 0;
              ++cleared;
              const std::array<int, 3> c{gx, gy, gz};
              for (int a = 0; a < 3; ++a) {
                changed_lo[a] = std::min(changed_lo[a], c[a]);
                changed_hi[a] = std::max(changed_hi[a], c[a]);
              }
            }
      }
  return cleared;
}

// The cells and pyramid of g in the top-level blocks that `window` (bin frame) touches;
// *count gets the occupied cells kept and [*lo, *hi] (the crop's indices) their bounds.
// A window off the grid keeps nothing.
VoxelGrid crop_grid(const VoxelGrid& g, double res, const Eigen::AlignedBox3d& window, size_t* count,
                    std::array<int, 3>* lo, std::array<int, 3>* hi) {
  constexpr int top = VoxelGrid::kBlockLevels;
  const double inv_res = 1.0 / res;
  std::array<int, 3> blo, bhi;  // top-level blocks kept, inclusive
  VoxelGrid out;
  out.key_origin = g.key_origin;
  out.levels.resize(VoxelGrid::kBlockLevels + 1);
  *count = 0;
  *lo = {std::numeric_limits<int>::max(), std::numeric_limits<int>::max(), std::numeric_limits<int>::max()};
  *hi = {-1, -1, -1};
  if (g.occupied.empty()) return out;  // dims 0: nothing kept
  // The window within the grid first, so that far-off coordinates make no keys.
  const Eigen::AlignedBox3d in_grid =
      window.intersection(cell_box(g, res, {0, 0, 0}, {g.dims[0] - 1, g.dims[1] - 1, g.dims[2] - 1}));
  if (in_grid.isEmpty()) return out;
  for (int a = 0; a < 3; ++a) {
    blo[a] = std::max(0, (key_of(in_grid.min()[a], inv_res) - g.key_origin[a]) >> top);
    bhi[a] = std::min((g.dims[a] >> top) - 1, (key_of(in_grid.max()[a], inv_res) - g.key_origin[a]) >> top);
    if (blo[a] > bhi[a]) return out;
  }
  for (int a = 0; a < 3; ++a) {
    out.key_origin[a] = g.key_origin[a] + (blo[a] << top);
    out.dims[a] = (bhi[a] - blo[a] + 1) << top;
  }
  // Blocks are aligned to the grid, so every level's cells are copied row by row; the
  // cells' rows are also counted and bounded on the way.
  auto copy_level = [&](const std::vector<uint8_t>& from, int level) {
    const std::array<int, 3> src{g.dims[0] >> level, g.dims[1] >> level, g.dims[2] >> level};
    const std::array<int, 3> dst{out.dims[0] >> level, out.dims[1] >> level, out.dims[2] >> level};
    const std::array<int, 3> at{(blo[0] << top) >> level, (blo[1] << top) >> level, (blo[2] << top) >> level};
    std::vector<uint8_t> to = pooled_buffer(static_cast<size_t>(dst[0]) * dst[1] * dst[2]);
    for (int z = 0; z < dst[2]; ++z)
      for (int y = 0; y < dst[1]; ++y) {
        const auto row = from.begin() + static_cast<std::ptrdiff_t>(
                                            static_cast<size_t>(at[0]) +
                                            static_cast<size_t>(src[0]) * (static_cast<size_t>(at[1] + y) +
                                                                           static_cast<size_t>(src[1]) * static_cast<size_t>(at[2] + z)));
        const auto row_end = row + dst[0];
        to.insert(to.end(), row, row_end);
        if (level > 0) continue;
        const auto first = std::find(row, row_end, uint8_t{1});
        if (first == row_end) continue;
        *count += static_cast<size_t>(std::count(first, row_end, uint8_t{1}));
        const int last = static_cast<int>(std::find(std::make_reverse_iterator(row_end), std::make_reverse_iterator(first),
                                                    uint8_t{1}).base() - row) - 1;
        const std::array<int, 3> from_cell{static_cast<int>(first - row), y, z}, to_cell{last, y, z};
        for (int a = 0; a < 3; ++a) {
          (*lo)[a] = std::min((*lo)[a], from_cell[a]);
          (*hi)[a] = std::max((*hi)[a], to_cell[a]);
        }
      }
    return to;
  };
  out.occupied = copy_level(g.occupied, 0);
  for (int l = 1; l <= VoxelGrid::kBlockLevels; ++l) out.levels[static_cast<size_t>(l)] = copy_level(g.levels[static_cast<size_t>(l)], l);
  return out;
}

// Moves the faces of data's occupied bounds that the changed cells [changed_lo,
// changed_hi] reach inwards past the slices that became empty. The map must hold an
// occupied cell.
void shrink_bounds(BinMapData* data, const std::array<int, 3>& changed_lo, const std::array<int, 3>& changed_hi) {
  const VoxelGrid& g = data->grid;
  const double res = data->resolution, inv_res = 1.0 / res;
  std::array<int, 3> blo, bhi;
  for (int a = 0; a < 3; ++a) {
    blo[a] = key_of(data->occupied_bounds_in_bin.min()[a] + 0.5 * res, inv_res) - g.key_origin[a];
    bhi[a] = key_of(data->occupied_bounds_in_bin.max()[a] - 0.5 * res, inv_res) - g.key_origin[a];
  }
  auto slice_occupied = [&](int axis, int at) {
    std::array<int, 3> from = blo, to = bhi;
    from[axis] = to[axis] = at;
    for (int z = from[2]; z <= to[2]; ++z)
      for (int y = from[1]; y <= to[1]; ++y)
        for (int x = from[0]; x <= to[0]; ++x)
          if (g.occupied[g.index(x, y, z)]) return true;
    return false;
  };
  for (int a = 0; a < 3; ++a) {
    if (changed_lo[a] <= blo[a]) {
      while (blo[a] < bhi[a] && !slice_occupied(a, blo[a])) ++blo[a];
    }
    if (changed_hi[a] >= bhi[a]) {
      while (bhi[a] > blo[a] && !slice_occupied(a, bhi[a])) --bhi[a];
    }
  }
  data->occupied_bounds_in_bin = cell_box(g, res, blo, bhi);
}

std::shared_ptr<BinMapData> clear_object(const BinMapData& from, const TriangleMesh& mesh, const Pose& base_from_object,
                                         double padding, const Eigen::AlignedBox3d* window) {
  if (!(std::isfinite(padding) && padding >= 0 && padding <= 0.1)) {
    throw InputError("target clearing", "padding", "must be in [0, 0.1] m");
  }
  if (!base_from_object.matrix().allFinite()) throw InputError("target clearing", "base_from_object", "pose is not finite");
  // A copy of the grid and its pyramid (a memcpy; the octree is not copied but written
  // anew if ever needed), or of the blocks in the window, in which only the blocks around
  // the object are recomputed.
  auto data = std::make_shared<BinMapData>();
  data->bin = from.bin;
  data->bin_from_base = from.bin_from_base;
  data->resolution = from.resolution;
  data->status = from.status;
  data->stats = from.stats;
  data->stats.octree_nodes = data->stats.octree_leaves = 0;
  data->occupied_bounds_in_bin = from.occupied_bounds_in_bin;
  if (window == nullptr) {
    data->grid.key_origin = from.grid.key_origin;
    data->grid.dims = from.grid.dims;
    data->grid.occupied = copy_buffer(from.grid.occupied);
    for (const std::vector<uint8_t>& level : from.grid.levels) data->grid.levels.push_back(copy_buffer(level));
  } else {
    std::array<int, 3> lo, hi;
    data->grid = crop_grid(from.grid, from.resolution, *window, &data->stats.occupied_voxels, &lo, &hi);
    data->occupied_bounds_in_bin.setEmpty();
    if (data->stats.occupied_voxels > 0) data->occupied_bounds_in_bin = cell_box(data->grid, from.resolution, lo, hi);
  }
  VoxelGrid& g = data->grid;
  std::array<int, 3> changed_lo{g.dims[0], g.dims[1], g.dims[2]}, changed_hi{-1, -1, -1};
  if (!mesh.vertices.empty() && !g.occupied.empty() && data->stats.occupied_voxels > 0) {
    const size_t cleared = clear_mesh_cells(g, data->resolution, mesh, data->bin_from_base * base_from_object, padding,
                                            &changed_lo, &changed_hi);
    if (cleared > 0) {
      update_pyramid(&g, changed_lo, changed_hi);
      data->stats.occupied_voxels -= cleared;
    }
  }
  if (data->stats.occupied_voxels == 0) {
    data->occupied_bounds_in_bin.setEmpty();
  } else {
    shrink_bounds(data.get(), changed_lo, changed_hi);
  }
  return data;
}

}  // namespace

BinMap BinMap::without_object(const TriangleMesh& mesh, const Pose& base_from_object, double padding) const {
  return BinMap(clear_object(*data_, mesh, base_from_object, padding, nullptr));
}

BinMap BinMap::without_object(const TriangleMesh& mesh, const Pose& base_from_object, double padding,
                              const Eigen::AlignedBox3d& window_in_bin) const {
  if (window_in_bin.isEmpty() || !window_in_bin.min().allFinite() || !window_in_bin.max().allFinite()) {
    throw InputError("target clearing", "window", "must be a finite, non-empty box");
  }
  return BinMap(clear_object(*data_, mesh, base_from_object, padding, &window_in_bin));
}

BinMapStatus BinMap::status() const { return data_->status; }
const BinMapStats& BinMap::stats() const {
  data_->tree();  // the octree statistics
  return data_->stats;
}
double BinMap::resolution() const { return data_->resolution; }
const BinGeometry& BinMap::bin() const { return data_->bin; }
Eigen::AlignedBox3d BinMap::occupied_bounds_in_bin() const { return data_->occupied_bounds_in_bin; }
size_t BinMap::occupied_voxel_count() const { return data_->stats.occupied_voxels; }

bool BinMap::is_occupied(const Eigen::Vector3d& point_in_base) const {
  const Eigen::Vector3d p = data_->bin_from_base * point_in_base;
  const VoxelGrid& g = data_->grid;
  const double inv_res = 1.0 / data_->resolution;
  const int ix = key_of(p.x(), inv_res) - g.key_origin[0];
  const int iy = key_of(p.y(), inv_res) - g.key_origin[1];
  const int iz = key_of(p.z(), inv_res) - g.key_origin[2];
  return g.contains(ix, iy, iz) && g.occupied[g.index(ix, iy, iz)] != 0;
}

std::vector<MapVoxel> BinMap::occupied_leaves() const {
  std::vector<MapVoxel> out;
  const octomap::OcTree& tree = *data_->tree();
  if (tree.size() == 0) return out;
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    if (!tree.isNodeOccupied(*it)) continue;
    // From the key in double precision (the iterator's coordinate is single precision).
    const int size = 1 << (kTreeDepth - static_cast<int>(it.getDepth()));
    const octomap::OcTreeKey k = it.getIndexKey();
    const double r = data_->resolution;
    const Eigen::Vector3d lower((k[0] - kKeyCentre) * r, (k[1] - kKeyCentre) * r, (k[2] - kKeyCentre) * r);
    out.push_back({lower + Eigen::Vector3d::Constant(0.5 * size * r), size * r});
  }
  return out;
}

}  // namespace binpick
