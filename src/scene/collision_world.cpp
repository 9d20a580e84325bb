// The only translation unit that includes FCL.
#include "binpick/scene/collision_world.h"

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/octree/octree.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/convex.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/math/bv/OBB.h>
#include <fcl/narrowphase/collision.h>

#include <array>
#include <cassert>
#include <cmath>
#include <mutex>
#include <optional>
#include <stdexcept>

#include "binpick/core/error.h"
#include "scene/bin_map_data.h"

namespace binpick {
namespace scene_internal {

using Geometry = std::shared_ptr<fcl::CollisionGeometryd>;

// A shape converted for FCL, with its box in its own frame for culling.
struct FclShape {
  // kConvex (cylinders, capsules, convex hulls) and kMesh (triangle meshes) are tested
  // on the voxel pyramid through their box and exactly by FCL against the full blocks
  // that box reaches.
  enum class Kind { kBox, kSphere, kConvex, kMesh };
  std::string name;
  Kind kind = Kind::kMesh;
  Geometry geometry;
  Pose parent_from_shape = Pose::Identity();
  Eigen::Vector3d local_centre = Eigen::Vector3d::Zero();
  Eigen::Vector3d local_half = Eigen::Vector3d::Zero();
};

// A shape fixed in the bin frame, with its axis-aligned box there.
struct FixedShape {
  FclShape shape;
  fcl::Transform3d bin_from_shape = fcl::Transform3d::Identity();
  Eigen::AlignedBox3d box;
};

// FCL's view of a map's octree, made on first use: only fcl_only queries need it.
struct LazyFclTree {
  std::once_flag once;
  std::shared_ptr<fcl::OcTreed> tree;
};

struct MapEntry {
  std::optional<BinMap> map;  // always set (optional only because BinMap has no default)
  std::shared_ptr<LazyFclTree> lazy_tree;  // null when nothing is occupied
  // FCL boxes of the pyramid's blocks, 2^level voxels per side, for exact tests of
  // cylinders and capsules against full blocks.
  std::shared_ptr<const std::array<fcl::Boxd, VoxelGrid::kBlockLevels + 1>> block_boxes;
  Eigen::AlignedBox3d box;
  std::string name;

  bool occupied() const { return lazy_tree != nullptr; }
  const fcl::OcTreed* tree() const {
    std::call_once(lazy_tree->once, [this] { lazy_tree->tree = std::make_shared<fcl::OcTreed>(map->data().tree()); });
    return lazy_tree->tree.get();
  }
};

struct WorldData {
  BinGeometry bin;
  Pose bin_from_base = Pose::Identity();
  std::vector<PlacedShape> walls_in_bin;
  std::vector<PlacedShape> statics_in_base;
  std::vector<FixedShape> walls;
  std::vector<FixedShape> statics;
  double static_clearance = 0;  // statics: statics_in_base grown by this (with_static_clearance)
  MapEntry full;
  MapEntry target;
};

struct BodySetData {
  std::vector<Body> bodies;
  std::vector<std::vector<FclShape>> shapes;  // per body
  std::vector<size_t> first_shape;            // index of each body's first shape, then the count
};

struct ScratchData {
  // Shared ownership, so a scratch made from a temporary world stays valid.
  std::shared_ptr<const WorldData> world_owner;
  std::shared_ptr<const BodySetData> bodies_owner;
  const WorldData* world = nullptr;
  const BodySetData* bodies = nullptr;
  fcl::CollisionRequestd request;
  fcl::CollisionResultd result;
  // Per shape, in body order: pose in the bin frame and its box there.
  std::vector<fcl::Transform3d> bin_from_shape;
  std::vector<Eigen::AlignedBox3d> box;
  std::vector<Pose> placed_for;  // the body poses bin_from_shape and box were made for
  bool placed_valid = false;
  size_t fcl_calls = 0;
  bool fcl_only = false;

  bool fcl_collide(const fcl::CollisionGeometryd* a, const fcl::Transform3d& tf_a, const fcl::CollisionGeometryd* b,
                   const fcl::Transform3d& tf_b) {
    ++fcl_calls;
    result.clear();
    fcl::collide(a, tf_a, b, tf_b, request, result);
    return result.isCollision();
  }
};

}  // namespace scene_internal

namespace {

using namespace scene_internal;

// Touching boxes must not be culled: FCL reports touching shapes as colliding.
constexpr double kCullSlack = 1e-9;

Eigen::AlignedBox3d box_in(const fcl::Transform3d& frame_from_shape, const FclShape& s) {
  const Eigen::Vector3d c = frame_from_shape * s.local_centre;
  const Eigen::Vector3d h = frame_from_shape.linear().cwiseAbs() * s.local_half + Eigen::Vector3d::Constant(kCullSlack);
  return Eigen::AlignedBox3d(c - h, c + h);
}

FclShape convert(const PlacedShape& placed, const std::string& source, const std::string& owner) {
  FclShape out;
  out.name = placed.name;
  out.parent_from_shape = placed.parent_from_shape;
  const std::string where = owner.empty() ? placed.name : owner + "/" + placed.name;
  if (!placed.parent_from_shape.matrix().allFinite()) throw InputError(source, where, "pose is not finite");
  auto positive = [&](double v, const char* what) {
    if (!(std::isfinite(v) && v > 0)) throw InputError(source, where, std::string(what) + " must be positive, got " + std::to_string(v));
  };
  if (const auto* b = std::get_if<Box>(&placed.shape)) {
    for (int a = 0; a < 3; ++a) positive(b->size[a], "box size");
    out.geometry = std::make_shared<fcl::Boxd>(b->size);
    out.local_half = b->size / 2;
    out.kind = FclShape::Kind::kBox;
  } else if (const auto* c = std::get_if<Cylinder>(&placed.shape)) {
    positive(c->radius, "cylinder radius");
    positive(c->length, "cylinder length");
    out.geometry = std::make_shared<fcl::Cylinderd>(c->radius, c->length);
    out.local_half = Eigen::Vector3d(c->radius, c->radius, c->length / 2);
    out.kind = FclShape::Kind::kConvex;
  } else if (const auto* k = std::get_if<Capsule>(&placed.shape)) {
    positive(k->radius, "capsule radius");
    positive(k->length, "capsule length");
    out.geometry = std::make_shared<fcl::Capsuled>(k->radius, k->length);
    out.local_half = Eigen::Vector3d(k->radius, k->radius, k->length / 2 + k->radius);
    out.kind = FclShape::Kind::kConvex;
  } else if (const auto* s = std::get_if<Sphere>(&placed.shape)) {
    positive(s->radius, "sphere radius");
    out.geometry = std::make_shared<fcl::Sphered>(s->radius);
    out.local_half = Eigen::Vector3d::Constant(s->radius);
    out.kind = FclShape::Kind::kSphere;
  } else {
    const auto& m = std::get<Mesh>(placed.shape);
    if (!m.mesh || m.mesh->triangles.empty()) throw InputError(source, where, "mesh has no triangles");
    const auto& tm = *m.mesh;
    Eigen::AlignedBox3d bounds;
    for (const auto& v : tm.vertices) {
      if (!v.allFinite()) throw InputError(source, where, "mesh has a non-finite vertex");
      bounds.extend(v);
    }
    for (const auto& t : tm.triangles) {
      for (int a = 0; a < 3; ++a) {
        if (t[a] < 0 || static_cast<size_t>(t[a]) >= tm.vertices.size()) {
          throw InputError(source, where, "mesh triangle refers to vertex " + std::to_string(t[a]) + " of " +
                                              std::to_string(tm.vertices.size()));
        }
      }
    }
    if (m.convex) {
      // fcl::Convex keeps its vertices and faces by shared pointer; faces are flat lists
      // of (count, indices...).
      auto vertices = std::make_shared<std::vector<Eigen::Vector3d>>(tm.vertices);
      auto faces = std::make_shared<std::vector<int>>();
      faces->reserve(4 * tm.triangles.size());
      for (const auto& t : tm.triangles) faces->insert(faces->end(), {3, t[0], t[1], t[2]});
      out.geometry = std::make_shared<fcl::Convexd>(vertices, static_cast<int>(tm.triangles.size()), faces);
      out.kind = FclShape::Kind::kConvex;
    } else {
      std::vector<fcl::Triangle> tris;
      tris.reserve(tm.triangles.size());
      for (const auto& t : tm.triangles) tris.emplace_back(t[0], t[1], t[2]);
      // OBB nodes: collisions test only the OBB part of FCL's OBBRSS, and a mesh meets
      // boxes (the map's blocks) through FCL's exact OBB of a box, where with OBBRSS
      // FCL fits the box's bounding volume to its corners anew (an eigensolve) per test.
      auto model = std::make_shared<fcl::BVHModel<fcl::OBBd>>();
      model->beginModel(static_cast<int>(tris.size()), static_cast<int>(tm.vertices.size()));
      model->addSubModel(tm.vertices, tris);
      model->endModel();
      out.geometry = model;
      out.kind = FclShape::Kind::kMesh;
    }
    out.local_centre = bounds.center();
    out.local_half = bounds.sizes() / 2;
  }
  out.geometry->computeLocalAABB();
  return out;
}

FixedShape fixed(const PlacedShape& shape, const Pose& bin_from_parent, const std::string& source) {
  FixedShape f;
  f.shape = convert(shape, source, "");
  f.bin_from_shape = bin_from_parent * shape.parent_from_shape;
  f.box = box_in(f.bin_from_shape, f.shape);
  return f;
}

MapEntry map_entry(const BinMap& map, const std::string& name) {
  MapEntry e{map, nullptr, nullptr, map.occupied_bounds_in_bin(), name};
  if (!e.box.isEmpty()) {
    e.lazy_tree = std::make_shared<LazyFclTree>();
    const double r = map.resolution();
    auto boxes = std::make_shared<std::array<fcl::Boxd, VoxelGrid::kBlockLevels + 1>>();
    for (int l = 0; l <= VoxelGrid::kBlockLevels; ++l) {
      fcl::Boxd& b = (*boxes)[static_cast<size_t>(l)];
      b.side = Eigen::Vector3d::Constant(r * (1 << l));
      b.computeLocalAABB();
    }
    e.block_boxes = std::move(boxes);
    e.box = Eigen::AlignedBox3d(e.box.min() - Eigen::Vector3d::Constant(kCullSlack),
                                e.box.max() + Eigen::Vector3d::Constant(kCullSlack));
  }
  return e;
}

// --- The fast path: boxes and spheres against the bin map's block pyramid -------------
//
// The map keeps, besides the octree, its dense voxel grid and a pyramid of block states
// (empty, mixed, full) up to blocks of 32 voxels. A box or sphere is tested against the
// top blocks its axis-aligned box touches and descends only into mixed blocks it
// overlaps, exactly (separating axes for a box, the closest point for a sphere). This
// skips the octree's 11 levels above the bin, its pointer chasing and FCL's generic
// dispatch; the oracle test checks it against FCL on every occupied voxel. Cylinders,
// capsules, convex hulls and triangle meshes descend through their bounding box (which
// contains them, so nothing is missed) and the full blocks that box overlaps go to FCL's
// exact shape-box test, the test FCL's octree traversal makes on the same blocks (its
// pruned leaves). A mesh is its triangles, as in FCL: it meets a block when a triangle
// does, so a block wholly inside a closed mesh is no contact on either path. FCL's octree
// is written only for fcl_only queries (measurements and cross-checks).

// A box (centre c, rotation R, half extents h) or a sphere (centre c, radius r).
struct GridQuery {
  bool sphere = false;
  bool bounding = false;  // the box only bounds the shape: full blocks need the exact test
  Eigen::Vector3d c, h;
  Eigen::Matrix3d R, abs_R;
  double radius = 0;
  Eigen::AlignedBox3d aabb;
};

// Does the query overlap the axis-aligned block [lo, lo + size]^3? Touching counts.
bool overlaps(const GridQuery& q, const Eigen::Vector3d& lo, double size) {
  const Eigen::Vector3d hi = lo + Eigen::Vector3d::Constant(size);
  if ((q.aabb.max().array() < lo.array()).any() || (q.aabb.min().array() > hi.array()).any()) return false;
  if (q.sphere) {
    const Eigen::Vector3d closest = q.c.cwiseMax(lo).cwiseMin(hi);
    return (closest - q.c).squaredNorm() <= q.radius * q.radius;
  }
  // The block's axes were tested by the box test above; the box's own axes and the
  // nine cross products remain (Gottschalk, Lin, Manocha 1996, "OBBTree").
  const double e = size / 2;
  const Eigen::Vector3d t = q.c - (lo + Eigen::Vector3d::Constant(e));
  for (int j = 0; j < 3; ++j) {
    const double ra = e * (q.abs_R(0, j) + q.abs_R(1, j) + q.abs_R(2, j));
    if (std::abs(t.dot(q.R.col(j))) > ra + q.h[j]) return false;
  }
  for (int i = 0; i < 3; ++i) {
    const int i1 = (i + 1) % 3, i2 = (i + 2) % 3;
    for (int j = 0; j < 3; ++j) {
      const int j1 = (j + 1) % 3, j2 = (j + 2) % 3;
      const double ra = e * (q.abs_R(i2, j) + q.abs_R(i1, j));
      const double rb = q.h[j1] * q.abs_R(i, j2) + q.h[j2] * q.abs_R(i, j1);
      if (std::abs(t[i2] * q.R(i1, j) - t[i1] * q.R(i2, j)) > ra + rb) return false;
    }
  }
  return true;
}

class GridChecker {
 public:
  explicit GridChecker(const BinMapData& map) : g_(map.grid), res_(map.resolution) {
    for (int a = 0; a < 3; ++a) origin_[a] = (g_.key_origin[a] - 32768) * res_;
  }

  // `exact(level, centre)`: the exact test against the full block of 2^level voxels
  // centred at `centre` (bin frame), for shapes the query box only bounds.
  template <class Exact>
  bool collides(const GridQuery& q, const Exact& exact) const {
    constexpr int top = VoxelGrid::kBlockLevels;
    const double block = res_ * (1 << top);
    std::array<int, 3> lo, hi;
    for (int a = 0; a < 3; ++a) {
      const int n = g_.dims[a] >> top;
      lo[a] = std::max(0, static_cast<int>(std::floor((q.aabb.min()[a] - origin_[a]) / block)));
      hi[a] = std::min(n - 1, static_cast<int>(std::floor((q.aabb.max()[a] - origin_[a]) / block)));
      if (lo[a] > hi[a]) return false;
    }
    for (int z = lo[2]; z <= hi[2]; ++z)
      for (int y = lo[1]; y <= hi[1]; ++y)
        for (int x = lo[0]; x <= hi[0]; ++x)
          if (descend(q, exact, top, x, y, z)) return true;
    return false;
  }

 private:
  template <class Exact>
  bool descend(const GridQuery& q, const Exact& exact, int level, int x, int y, int z) const {
    const uint8_t state = g_.block(level, x, y, z);
    if (state == VoxelGrid::kEmpty) return false;
    const double size = res_ * (1 << level);
    const Eigen::Vector3d lo = origin_ + Eigen::Vector3d(x, y, z) * size;
    if (!overlaps(q, lo, size)) return false;
    if (state == VoxelGrid::kFull) return !q.bounding || exact(level, Eigen::Vector3d(lo + Eigen::Vector3d::Constant(size / 2)));
    for (int c = 0; c < 8; ++c) {
      if (descend(q, exact, level - 1, 2 * x + (c & 1), 2 * y + ((c >> 1) & 1), 2 * z + ((c >> 2) & 1))) return true;
    }
    return false;
  }

  const VoxelGrid& g_;
  double res_;
  Eigen::Vector3d origin_;
};

GridQuery grid_query(const FclShape& shape, const fcl::Transform3d& bin_from_shape, const Eigen::AlignedBox3d& aabb) {
  GridQuery q;
  q.sphere = shape.kind == FclShape::Kind::kSphere;
  q.bounding = shape.kind != FclShape::Kind::kBox && !q.sphere;
  q.c = bin_from_shape * shape.local_centre;
  q.R = bin_from_shape.linear();
  // A small epsilon keeps near-parallel edge pairs from producing a zero cross axis
  // that would falsely separate (Ericson, Real-Time Collision Detection, 4.4.1).
  q.abs_R = q.R.cwiseAbs().array() + 1e-12;
  q.h = shape.local_half;
  q.radius = shape.local_half.x();
  q.aabb = aabb;
  return q;
}

}  // namespace

CollisionWorld::CollisionWorld(const BinGeometry& bin, const std::vector<PlacedShape>& static_shapes_in_base,
                               const BinMap& map) {
  auto d = std::make_shared<WorldData>();
  d->bin = bin;
  d->bin_from_base = bin.base_from_bin.inverse();
  d->walls_in_bin = bin.wall_shapes();
  d->statics_in_base = static_shapes_in_base;
  for (const auto& w : d->walls_in_bin) d->walls.push_back(fixed(w, Pose::Identity(), "collision world"));
  for (const auto& s : static_shapes_in_base) d->statics.push_back(fixed(s, d->bin_from_base, "collision world"));
  if (!(map.bin().base_from_bin.isApprox(bin.base_from_bin, 1e-9) && map.bin().inner_size.isApprox(bin.inner_size, 1e-9))) {
    throw InputError("collision world", "map", "the bin map was built for another bin");
  }
  d->full = map_entry(map, "bin_map");
  d->target = d->full;
  data_ = std::move(d);
}

CollisionWorld CollisionWorld::with_target_map(const BinMap& target_map) const {
  if (!target_map.bin().base_from_bin.isApprox(data_->bin.base_from_bin, 1e-9)) {
    throw InputError("collision world", "target map", "the target map was built for another bin");
  }
  auto d = std::make_shared<WorldData>(*data_);
  d->target = map_entry(target_map, "bin_map_without_target");
  return CollisionWorld(std::move(d));
}

CollisionWorld CollisionWorld::with_static_clearance(double clearance_m) const {
  if (!(std::isfinite(clearance_m) && clearance_m >= 0 && clearance_m <= 1)) {
    throw InputError("collision world", "static clearance", "must be in [0, 1] m, got " + std::to_string(clearance_m));
  }
  auto d = std::make_shared<WorldData>(*data_);
  d->static_clearance = clearance_m;
  const double c = clearance_m;
  auto grown = [c](PlacedShape s) {
    if (auto* b = std::get_if<Box>(&s.shape)) {
      b->size.array() += 2 * c;
    } else if (auto* y = std::get_if<Cylinder>(&s.shape)) {
      y->radius += c;
      y->length += 2 * c;
    } else if (auto* k = std::get_if<Capsule>(&s.shape)) {
      k->radius += c;
    } else if (auto* p = std::get_if<Sphere>(&s.shape)) {
      p->radius += c;
    }
    return s;
  };
  // The floor is not grown: a scan's floor points occupy the map's first voxel layer
  // over it, and a grasp whose jaws end just above the floor is a grasp to plan.
  d->walls.clear();
  for (const PlacedShape& w : d->walls_in_bin) {
    d->walls.push_back(fixed(w.name == BinGeometry::kBinFloor ? w : grown(w), Pose::Identity(), "collision world"));
  }
  d->statics.clear();
  for (const PlacedShape& s : d->statics_in_base) d->statics.push_back(fixed(grown(s), d->bin_from_base, "collision world"));
  return CollisionWorld(std::move(d));
}

double CollisionWorld::static_clearance() const { return data_->static_clearance; }

const BinMap& CollisionWorld::map() const { return *data_->full.map; }
const BinMap& CollisionWorld::target_map() const { return *data_->target.map; }
const std::vector<PlacedShape>& CollisionWorld::wall_shapes_in_bin() const { return data_->walls_in_bin; }
const std::vector<PlacedShape>& CollisionWorld::static_shapes_in_base() const { return data_->statics_in_base; }

BodySet::BodySet(std::vector<Body> bodies) {
  auto d = std::make_shared<BodySetData>();
  for (const Body& b : bodies) {
    std::vector<FclShape> shapes;
    for (const PlacedShape& s : b.shapes) shapes.push_back(convert(s, "body set", b.name));
    d->first_shape.push_back(d->first_shape.empty() ? 0 : d->first_shape.back());
    d->shapes.push_back(std::move(shapes));
  }
  d->first_shape.push_back(0);
  for (size_t i = 0; i < d->shapes.size(); ++i) d->first_shape[i + 1] = d->first_shape[i] + d->shapes[i].size();
  d->bodies = std::move(bodies);
  data_ = std::move(d);
}

size_t BodySet::size() const { return data_->bodies.size(); }
const Body& BodySet::body(size_t i) const { return data_->bodies.at(i); }

CollisionScratch::CollisionScratch(const CollisionWorld& world, const BodySet& bodies)
    : data_(std::make_unique<ScratchData>()) {
  data_->world_owner = world.data_;
  data_->bodies_owner = bodies.data_;
  data_->world = data_->world_owner.get();
  data_->bodies = data_->bodies_owner.get();
  data_->request.num_max_contacts = 1;
  data_->request.enable_contact = false;
  data_->bin_from_shape.resize(bodies.data().first_shape.back());
  data_->box.resize(bodies.data().first_shape.back());
}

void CollisionScratch::set_fcl_only(bool fcl_only) { data_->fcl_only = fcl_only; }

CollisionScratch::~CollisionScratch() = default;
CollisionScratch::CollisionScratch(CollisionScratch&&) noexcept = default;
CollisionScratch& CollisionScratch::operator=(CollisionScratch&&) noexcept = default;

namespace {

// Poses every shape in the bin frame and boxes it.
// Skipped when the poses are those of the last call (bodies_collide right after
// collides for one robot state, RobotScratch::in_collision).
void place_shapes(ScratchData& s, const std::vector<Pose>& base_from_bodies) {
  const BodySetData& b = *s.bodies;
  assert(base_from_bodies.size() == b.bodies.size());
  bool same = s.placed_valid && s.placed_for.size() == base_from_bodies.size();
  for (size_t i = 0; same && i < base_from_bodies.size(); ++i) {
    same = s.placed_for[i].matrix() == base_from_bodies[i].matrix();
  }
  if (same) return;
  s.placed_for = base_from_bodies;
  s.placed_valid = true;
  size_t k = 0;
  for (size_t i = 0; i < b.shapes.size(); ++i) {
    const Pose bin_from_body = s.world->bin_from_base * base_from_bodies[i];
    for (const FclShape& shape : b.shapes[i]) {
      s.bin_from_shape[k] = bin_from_body * shape.parent_from_shape;
      s.box[k] = box_in(s.bin_from_shape[k], shape);
      ++k;
    }
  }
}

}  // namespace

bool CollisionScratch::map_out_of_reach(const std::vector<Pose>& base_from_bodies, const std::vector<uint32_t>& flags,
                                        double reach) {
  ScratchData& s = *data_;
  const BodySetData& b = *s.bodies;
  if (base_from_bodies.size() != b.bodies.size() || (!flags.empty() && flags.size() != b.bodies.size())) {
    throw std::invalid_argument("CollisionScratch::map_out_of_reach: one pose and none or one flag per body expected");
  }
  place_shapes(s, base_from_bodies);
  const Eigen::Vector3d grow = Eigen::Vector3d::Constant(reach);
  for (size_t i = 0; i < b.shapes.size(); ++i) {
    const uint32_t f = flags.empty() ? kBodyDefault : flags[i];
    if (f & kBodyIgnoresMap) continue;
    const MapEntry& map = (f & kBodyTouchesTarget) ? s.world->target : s.world->full;
    if (!map.occupied()) continue;
    for (size_t j = 0; j < b.shapes[i].size(); ++j) {
      const Eigen::AlignedBox3d& box = s.box[b.first_shape[i] + j];
      if (Eigen::AlignedBox3d(box.min() - grow, box.max() + grow).intersects(map.box)) return false;
    }
  }
  return true;
}

bool CollisionScratch::collides(const std::vector<Pose>& base_from_bodies, const std::vector<uint32_t>& flags,
                                CollisionReport* report) {
  ScratchData& s = *data_;
  const BodySetData& b = *s.bodies;
  const WorldData& w = *s.world;
  if (base_from_bodies.size() != b.bodies.size()) {
    throw std::invalid_argument("CollisionScratch::collides: " + std::to_string(base_from_bodies.size()) +
                                " poses for " + std::to_string(b.bodies.size()) + " bodies");
  }
  if (!flags.empty() && flags.size() != b.bodies.size()) {
    throw std::invalid_argument("CollisionScratch::collides: flags must be empty or one per body");
  }
  s.fcl_calls = 0;
  place_shapes(s, base_from_bodies);
  bool any = false;
  for (size_t i = 0; i < b.shapes.size(); ++i) {
    const uint32_t f = flags.empty() ? kBodyDefault : flags[i];
    const MapEntry& map = (f & kBodyTouchesTarget) ? w.target : w.full;
    bool hit = false;
    Contact contact;
    contact.body = i;
    for (size_t j = 0; j < b.shapes[i].size() && !hit; ++j) {
      const size_t k = b.first_shape[i] + j;
      const FclShape& shape = b.shapes[i][j];
      const fcl::Transform3d& tf = s.bin_from_shape[k];
      const Eigen::AlignedBox3d& box = s.box[k];
      // Cheapest first: walls (five boxes), static shapes, then the octree.
      if (!(f & kBodyIgnoresBin)) {
        for (size_t n = 0; n < w.walls.size() && !hit; ++n) {
          if (!box.intersects(w.walls[n].box)) continue;
          if (s.fcl_collide(shape.geometry.get(), tf, w.walls[n].shape.geometry.get(), w.walls[n].bin_from_shape)) {
            hit = true;
            contact.obstacle = Obstacle::kBinWall;
            contact.index = n;
            contact.obstacle_name = w.walls[n].shape.name;
          }
        }
      }
      if (!(f & kBodyIgnoresStatic)) {
        for (size_t n = 0; n < w.statics.size() && !hit; ++n) {
          if (!box.intersects(w.statics[n].box)) continue;
          if (s.fcl_collide(shape.geometry.get(), tf, w.statics[n].shape.geometry.get(), w.statics[n].bin_from_shape)) {
            hit = true;
            contact.obstacle = Obstacle::kStatic;
            contact.index = n;
            contact.obstacle_name = w.statics[n].shape.name;
          }
        }
      }
      if (!hit && !(f & kBodyIgnoresMap) && map.occupied() && box.intersects(map.box)) {
        const bool grid_path = !s.fcl_only;
        auto exact = [&](int level, const Eigen::Vector3d& centre) {
          fcl::Transform3d bin_from_block = fcl::Transform3d::Identity();
          bin_from_block.translation() = centre;
          return s.fcl_collide(shape.geometry.get(), tf, &(*map.block_boxes)[static_cast<size_t>(level)], bin_from_block);
        };
        if (grid_path ? GridChecker(map.map->data()).collides(grid_query(shape, tf, box), exact)
                      : s.fcl_collide(shape.geometry.get(), tf, map.tree(), fcl::Transform3d::Identity())) {
          hit = true;
          contact.obstacle = Obstacle::kBinMap;
          contact.index = 0;
          contact.obstacle_name = map.name;
        }
      }
    }
    if (hit) {
      any = true;
      if (!report) break;
      report->contacts.push_back(std::move(contact));
    }
  }
  if (report) report->fcl_calls = s.fcl_calls;
  return any;
}

bool CollisionScratch::bodies_collide(const std::vector<Pose>& base_from_bodies, const AllowedPairs& allowed,
                                      std::pair<size_t, size_t>* pair) {
  ScratchData& s = *data_;
  const BodySetData& b = *s.bodies;
  if (base_from_bodies.size() != b.bodies.size() || allowed.size() != b.bodies.size()) {
    throw std::invalid_argument("CollisionScratch::bodies_collide: poses and allowed pairs must match the bodies");
  }
  place_shapes(s, base_from_bodies);
  const std::vector<size_t>& first = b.first_shape;
  for (size_t i = 0; i < b.shapes.size(); ++i) {
    for (size_t j = i + 1; j < b.shapes.size(); ++j) {
      if (allowed.allowed(i, j)) continue;
      for (size_t ki = first[i]; ki < first[i + 1]; ++ki) {
        for (size_t kj = first[j]; kj < first[j + 1]; ++kj) {
          if (!s.box[ki].intersects(s.box[kj])) continue;
          if (s.fcl_collide(b.shapes[i][ki - first[i]].geometry.get(), s.bin_from_shape[ki],
                            b.shapes[j][kj - first[j]].geometry.get(), s.bin_from_shape[kj])) {
            if (pair) *pair = {i, j};
            return true;
          }
        }
      }
    }
  }
  return false;
}

}  // namespace binpick
