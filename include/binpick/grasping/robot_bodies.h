// The robot and its tool as collision bodies: one body per robot link that has
// collision shapes, plus the tool (its body, the sensor housing and every TCP's gripper)
// on the flange. Maps a joint configuration to the body poses the collision world needs,
// and knows which body pairs can be skipped in self-collision checks.
//
// Self-collision pairs: adjacent links always touch at their joint; other pairs are
// classified once per cell by sampling random configurations (as MoveIt's setup
// assistant does): a pair that collides in every sample is "always colliding" (modelling
// overlap, skipped), a pair that never collides in any sample is "never colliding"
// (skipped for speed). Everything else is checked. The classification is computed when
// the model is built and kept with it (built once per cell, shared by all threads).
// A cell with an SRDF (robot.srdf) takes the robot's own pairs from it instead: a pair
// it disables is skipped, any other is checked; pairs with the tool are still sampled.
//
// Immutable after construction; thread-safe. Per-thread state lives in RobotScratch.
//
//   RobotBodies robot(cell);
//   RobotScratch scratch(robot, world);
//   bool hit = scratch.in_collision(q);
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "binpick/cell/cell.h"
#include "binpick/cell/cell_check.h"
#include "binpick/scene/collision_world.h"

namespace binpick {

struct RobotBodiesOptions {
  int self_collision_samples = 1000;
  std::uint64_t seed = 1;
};

class RobotBodies {
 public:
  explicit RobotBodies(const Cell& cell, const RobotBodiesOptions& options = {});

  const Cell& cell() const { return *cell_; }
  const BodySet& bodies() const { return *bodies_; }
  // The tool alone, on the flange (for gripper clearance checks before IK).
  const BodySet& tool_only() const { return *tool_only_; }
  size_t tool_body() const { return tool_body_; }
  const AllowedPairs& allowed_pairs() const { return allowed_; }
  // Query flags per body: the fixed base link is never checked against the world; the
  // tool may touch the target when `touch_target`.
  const std::vector<uint32_t>& flags(bool touch_target) const { return touch_target ? flags_touch_ : flags_; }

  // base_from_body for every body at q.
  void body_poses(const JointVector& q, std::vector<Pose>* base_from_bodies) const;

  // Number of pairs checked for self-collision (not skipped).
  size_t checked_pairs() const { return checked_pairs_; }
  // Number of body pairs the cell's SRDF disabled (0 without an SRDF).
  size_t srdf_pairs() const { return srdf_pairs_; }

 private:
  const Cell* cell_;
  std::shared_ptr<const BodySet> bodies_;
  std::shared_ptr<const BodySet> tool_only_;
  std::vector<int> body_link_;  // links()[i] for each robot body, -1 for the tool
  size_t tool_body_ = 0;
  AllowedPairs allowed_;
  std::vector<uint32_t> flags_, flags_touch_;
  size_t checked_pairs_ = 0;
  size_t srdf_pairs_ = 0;
};

// A part in the gripper: its collision bodies (all fixed on the part) and where the
// part sits on the flange. It moves with the flange and meets the world like a tool that may
// touch the target (it is the target: its own voxels left the map with it); it is not
// checked against the robot's own links.
struct CarriedPart {
  std::shared_ptr<const BodySet> body;
  Pose flange_from_part = Pose::Identity();
};

// The part `body` (may be null) as held after the robot grasped it at q_grasp, where it
// lay at base_from_part: flange_from_part = base_from_flange(q_grasp)^-1 base_from_part.
CarriedPart grasped_part(const Cell& cell, std::shared_ptr<const BodySet> body, const JointVector& q_grasp,
                         const Pose& base_from_part);

// Per-thread collision state of one robot in one world (both must outlive it).
class RobotScratch {
 public:
  RobotScratch(const RobotBodies& robot, const CollisionWorld& world);

  // The whole arm and tool at q against the world and itself. With touch_target the
  // tool sees the target-cleared map (final approach).
  bool in_collision(const JointVector& q, bool touch_target = false, CollisionReport* report = nullptr);
  // The two halves of in_collision(q), for reports: against the world only (the first
  // contact of each body in *report), and against itself only (the pair in *pair).
  bool world_collision(const JointVector& q, CollisionReport* report = nullptr);
  bool self_collision(const JointVector& q, std::pair<size_t, size_t>* pair = nullptr);
  // in_collision(q) against the bin map alone (the arm, the tool and the carried part):
  // the bin's walls, the static geometry and the robot itself are left out, for motions
  // already checked against them in a world that differs only in its map.
  bool map_collision(const JointVector& q, bool touch_target = false);
  // True when the arm, the tool and the carried part at q, each moved by at most `reach`
  // metres, cannot meet the map (CollisionScratch::map_out_of_reach): a motion from q
  // whose swept bound is within `reach` has no map collision.
  bool map_out_of_reach(const JointVector& q, bool touch_target, double reach);
  // The tool alone with the flange at base_from_flange.
  bool tool_in_collision(const Pose& base_from_flange, bool touch_target, CollisionReport* report = nullptr);

  // From now on in_collision() also checks `part` (copied; nullptr or no body: nothing
  // carried). A contact of the part in a report has body index bodies().size().
  void carry(const CarriedPart* part);
  const CarriedPart* carried() const { return carried_ ? &*carried_ : nullptr; }

  size_t checks() const { return checks_; }
  // A scratch of its own for the same robot and world (carrying the same part), for
  // another thread.
  RobotScratch fresh() const;

 private:
  const RobotBodies* robot_;
  CollisionWorld world_;  // shares the world's immutable state
  CollisionScratch arm_;
  CollisionScratch tool_;
  std::vector<Pose> poses_;
  std::vector<Pose> tool_pose_;
  std::vector<uint32_t> tool_flags_, tool_flags_touch_;
  std::optional<CarriedPart> carried_;
  std::optional<CollisionScratch> part_;
  std::vector<Pose> part_pose_;
  std::vector<uint32_t> part_flags_;
  // map_collision's flags: the arm's (touching the target or not) and the part's, with
  // the bin and the static geometry left out.
  static constexpr uint32_t kMapOnly = kBodyIgnoresBin | kBodyIgnoresStatic;
  std::array<std::vector<uint32_t>, 2> map_flags_;
  std::vector<uint32_t> map_part_flags_;
  size_t checks_ = 0;

  // The carried part's poses with the flange where poses_ put it.
  const std::vector<Pose>& place_part();
};

// The checks of `cell check` that need the robot's collision bodies, one item each:
//  - every moving link has collision geometry, or is named in robot.links_without_geometry;
//  - at home and at every scan pose, the robot and tool are clear of themselves (the
//    pairs an SRDF or the sampling leaves checked), the bin's walls and the static
//    geometry. A failure names the pose and the two bodies.
std::vector<CellCheckItem> check_cell_collisions(const Cell& cell, const RobotBodies& robot);

}  // namespace binpick
