// Binary collision checks of moving bodies (robot links, tools) against the bin scene:
// bin walls and floor, static cell geometry, and the bin map (octree), with FCL 0.7.
//
// Model / data split (as in Pinocchio): CollisionWorld and BodySet are immutable once
// built and shared by all threads; every thread owns a CollisionScratch with the mutable
// state of a query. No locks: a query touches only its own scratch.
//
// Cost model: the planner asks ~10^4-10^5 times per pick about the same ~10 bodies in new
// poses, so geometry is converted to FCL once (BodySet) and a query only transforms.
// Each shape is first culled by axis-aligned boxes in the bin frame (against each wall,
// each static shape and the map's occupied box), and only survivors reach the narrow
// phase: the octree's root box spans 2^16 voxels (FCL's broad phase cannot reject it)
// and FCL 0.7 distance queries against octrees are wrong (fcl#504, #639, #640), so only
// binary collide() is used. Boxes and spheres meet the map in binpick's own exact test
// on the map's voxel pyramid; cylinders and capsules descend the pyramid through their
// box and meet the full blocks it reaches in FCL's exact shape-box test; meshes go to
// FCL's octree test.
//
//   CollisionWorld world(cell.bin, cell.static_geometry, map);
//   CollisionWorld pick_world = world.with_target_map(map.without_object(mesh, p, 0.003));
//   BodySet arm(bodies_from_robot_model);                 // once
//   CollisionScratch scratch(pick_world, arm);            // once per thread
//   std::vector<Pose> base_from_links = fk(q);            // per query
//   std::vector<uint32_t> flags(arm.size(), 0);
//   flags[tool] = kBodyTouchesTarget;                     // final approach only
//   CollisionReport report;
//   if (scratch.collides(base_from_links, flags, &report)) { ... report.contacts ... }
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "binpick/core/pose.h"
#include "binpick/core/shapes.h"
#include "binpick/scene/bin_map.h"

namespace binpick {

// A rigid body: shapes fixed in its frame (parent_from_shape = body_from_shape).
struct Body {
  std::string name;
  std::vector<PlacedShape> shapes;
};

// Per-body query flags (bit mask).
enum BodyFlag : uint32_t {
  kBodyDefault = 0,
  kBodyIgnoresMap = 1u << 0,      // not checked against the bin map at all
  kBodyIgnoresBin = 1u << 1,      // not checked against the bin walls and floor
  kBodyIgnoresStatic = 1u << 2,   // not checked against the static cell geometry
  kBodyTouchesTarget = 1u << 3,   // checked against the target-cleared map (with_target_map)
};

enum class Obstacle { kBinMap, kBinWall, kStatic, kBody };

struct Contact {
  size_t body = 0;       // index into the BodySet
  Obstacle obstacle = Obstacle::kBinMap;
  size_t index = 0;      // wall or static shape index, or the other body for kBody
  std::string obstacle_name;
};

// What collided: the first obstacle found per colliding body, in body order.
struct CollisionReport {
  std::vector<Contact> contacts;
  size_t fcl_calls = 0;  // FCL calls made (after culling; box and sphere tests on the voxel pyramid are not)
  void clear() {
    contacts.clear();
    fcl_calls = 0;
  }
};

namespace scene_internal {
struct WorldData;
struct BodySetData;
struct ScratchData;
}  // namespace scene_internal

// The static scene. Copies share their state; immutable.
class CollisionWorld {
 public:
  // `static_shapes_in_base`: cell geometry (fences, conveyor, sensor frame) in the base
  // frame. Throws InputError("collision world", shape name, problem) for degenerate shapes.
  CollisionWorld(const BinGeometry& bin, const std::vector<PlacedShape>& static_shapes_in_base, const BinMap& map);

  // The same world in which bodies flagged kBodyTouchesTarget see `target_map` (the bin
  // map without the target, BinMap::without_object) while the others see the full map.
  CollisionWorld with_target_map(const BinMap& target_map) const;

  // The same world with every static shape and the bin's four walls grown by
  // `clearance_m` on every side (boxes by 2 clearance_m per edge, spheres', cylinders'
  // and capsules' radii by clearance_m, cylinders' lengths by 2 clearance_m): each grown
  // shape holds every point within clearance_m of the shape it grows. Grown from the
  // shapes the world was built with, not from an earlier growth; static_shapes_in_base()
  // and wall_shapes_in_bin() still list those. Meshes are kept as they are (no exact
  // offset surface), and so are the bin's floor (a scan's floor points fill the map's
  // first voxel layer over it) and the map.
  // Throws InputError("collision world", "static clearance", ...) unless 0 <= it <= 1.
  CollisionWorld with_static_clearance(double clearance_m) const;
  double static_clearance() const;  // 0 unless with_static_clearance was used

  const BinMap& map() const;
  const BinMap& target_map() const;  // the full map unless with_target_map was used
  const std::vector<PlacedShape>& wall_shapes_in_bin() const;
  const std::vector<PlacedShape>& static_shapes_in_base() const;

  const scene_internal::WorldData& data() const { return *data_; }

 private:
  friend class CollisionScratch;
  explicit CollisionWorld(std::shared_ptr<const scene_internal::WorldData> data) : data_(std::move(data)) {}
  std::shared_ptr<const scene_internal::WorldData> data_;
};

// Which body pairs may touch (adjacent links, tool and flange). Symmetric.
class AllowedPairs {
 public:
  explicit AllowedPairs(size_t body_count = 0) : n_(body_count), allowed_(body_count * body_count, 0) {}
  void allow(size_t a, size_t b) {
    allowed_[a * n_ + b] = 1;
    allowed_[b * n_ + a] = 1;
  }
  bool allowed(size_t a, size_t b) const { return a == b || allowed_[a * n_ + b] != 0; }
  size_t size() const { return n_; }

 private:
  size_t n_;
  std::vector<uint8_t> allowed_;
};

// The moving bodies' geometry, converted once. Immutable, shareable across threads.
class BodySet {
 public:
  // Throws InputError("body set", body/shape name, problem) for degenerate shapes.
  explicit BodySet(std::vector<Body> bodies);
  size_t size() const;
  const Body& body(size_t i) const;

  const scene_internal::BodySetData& data() const { return *data_; }

 private:
  friend class CollisionScratch;
  std::shared_ptr<const scene_internal::BodySetData> data_;
};

// Per-thread query state for one (world, bodies) pair (it shares their state, so they
// may be temporaries). Not thread-safe itself: one scratch per thread.
class CollisionScratch {
 public:
  CollisionScratch(const CollisionWorld& world, const BodySet& bodies);
  ~CollisionScratch();
  CollisionScratch(CollisionScratch&&) noexcept;
  CollisionScratch& operator=(CollisionScratch&&) noexcept;

  // True when any body collides with the world. `base_from_bodies` has one pose per
  // body; `flags` is empty or one BodyFlag mask per body. With a report, every body is
  // checked and its first obstacle recorded; without, the query stops at the first hit.
  bool collides(const std::vector<Pose>& base_from_bodies, const std::vector<uint32_t>& flags = {},
                CollisionReport* report = nullptr);

  // True when no body that sees the map (flags as in collides) can reach it: every such
  // shape's box, grown by `reach` metres on every side, misses the box of the map's
  // occupied voxels. A bound: true proves that the bodies, each moved by at most `reach`,
  // meet no voxel; false proves nothing.
  bool map_out_of_reach(const std::vector<Pose>& base_from_bodies, const std::vector<uint32_t>& flags, double reach);

  // Every shape (boxes, spheres, cylinders, capsules, convex hulls, meshes) is checked
  // against the map's voxel pyramid (exact, and faster than FCL's octree traversal,
  // which also needs the octree written first); true sends every shape to FCL's octree
  // test, for measurements and cross-checks.
  void set_fcl_only(bool fcl_only);

  // True when two bodies that are not allowed to touch overlap; the first such pair is
  // stored in *pair (lowest indices first).
  bool bodies_collide(const std::vector<Pose>& base_from_bodies, const AllowedPairs& allowed,
                      std::pair<size_t, size_t>* pair = nullptr);

 private:
  std::unique_ptr<scene_internal::ScratchData> data_;
};

}  // namespace binpick
