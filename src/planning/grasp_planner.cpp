#include "binpick/planning/grasp_planner.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <utility>
#include <vector>

#include "binpick/core/error.h"
#include "grasping/collision_text.h"
#include "planning/leg_planning.h"
#include "planning/motion_checker.h"
#include "planning/ompl_planning.h"
#include "planning/sweep_bounds.h"

namespace binpick {

using planning_internal::Budget;
using planning_internal::Clock;
using planning_internal::MotionChecker;
using planning_internal::OmplOutcome;

namespace {

double ms_between(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

std::string fmt(const char* format, double a, double b = 0) {
  char buf[200];
  std::snprintf(buf, sizeof buf, format, a, b);
  return buf;
}

enum class CartesianResult { kOk, kNoIk, kJump, kCollision, kTimeout };

// The directions the search tries, in order: `axis` tilted by each of
// approach_tilts_deg towards approach_azimuths directions cos(phi) u + sin(phi) v, each
// with its tilt; only those within approach_cone_deg of `reference`.
std::vector<std::pair<double, Eigen::Vector3d>> tilted_directions(const Eigen::Vector3d& axis, const Eigen::Vector3d& u,
                                                                  const Eigen::Vector3d& v,
                                                                  const Eigen::Vector3d& reference,
                                                                  const MotionOptions& o) {
  std::vector<std::pair<double, Eigen::Vector3d>> out;
  const double cos_cone = std::cos(o.approach_cone_deg * M_PI / 180);
  for (double tilt : o.approach_tilts_deg) {
    const double t = tilt * M_PI / 180;
    for (int k = 0; k < o.approach_azimuths; ++k) {
      const double phi = 2 * M_PI * k / o.approach_azimuths;
      const Eigen::Vector3d dir = std::cos(t) * axis + std::sin(t) * (std::cos(phi) * u + std::sin(phi) * v);
      if (dir.dot(reference) >= cos_cone) out.emplace_back(tilt, dir);
    }
  }
  return out;
}

}  // namespace

const char* to_string(PlanStatus status) {
  switch (status) {
    case PlanStatus::kSolved: return "solved";
    case PlanStatus::kNoPath: return "no_path";
    case PlanStatus::kTimeout: return "timeout";
    case PlanStatus::kApproachBlocked: return "approach_blocked";
    case PlanStatus::kRetreatBlocked: return "retreat_blocked";
    case PlanStatus::kRetreatBlockedByPart: return "retreat_blocked_by_part";
    case PlanStatus::kPlaceBlocked: return "place_blocked";
    case PlanStatus::kStartInCollision: return "start_in_collision";
    case PlanStatus::kGoalInCollision: return "goal_in_collision";
    case PlanStatus::kInvalidTrajectory: return "invalid_trajectory";
    case PlanStatus::kNoFeasibleGrasp: return "no_feasible_grasp";
    case PlanStatus::kNoObject: return "no_object";
    case PlanStatus::kScanOutOfRange: return "scan_out_of_range";
    case PlanStatus::kNoPointsInBin: return "no_points_in_bin";
    case PlanStatus::kCancelled: return "cancelled";
  }
  return "?";
}

FailureReason failure_reason(PlanStatus status) {
  switch (status) {
    case PlanStatus::kSolved: return FailureReason::None;
    case PlanStatus::kNoPath: return FailureReason::NoPath;
    case PlanStatus::kTimeout: return FailureReason::PlanningTimeout;
    case PlanStatus::kApproachBlocked: return FailureReason::ApproachBlocked;
    case PlanStatus::kRetreatBlocked: return FailureReason::RetreatBlocked;
    case PlanStatus::kRetreatBlockedByPart: return FailureReason::RetreatBlockedByPart;
    case PlanStatus::kPlaceBlocked: return FailureReason::PlaceBlocked;
    // Every pre-grasp with a good approach collides: no way to get there.
    case PlanStatus::kGoalInCollision: return FailureReason::NoPath;
    case PlanStatus::kNoFeasibleGrasp: return FailureReason::NoFeasibleGrasp;
    case PlanStatus::kStartInCollision:
    case PlanStatus::kInvalidTrajectory:
    case PlanStatus::kNoObject:
    case PlanStatus::kScanOutOfRange:
    case PlanStatus::kNoPointsInBin:
    case PlanStatus::kCancelled: return FailureReason::Other;
  }
  return FailureReason::Other;
}

MotionOptions MotionOptions::straight_lines_only() const {
  MotionOptions m = *this;
  m.approach_search = false;
  m.max_step_halvings = 0;
  return m;
}

void MotionOptions::validate() const {
  const char* src = "motion options";
  if (!planning_internal::is_planner_name(planner)) {
    std::string names;
    for (const auto& n : planner_names()) names += (names.empty() ? "" : ", ") + n;
    throw InputError(src, "planner", "unknown planner '" + planner + "' (known: " + names + ")");
  }
  auto positive = [&](double v, const char* field, double max) {
    if (!(v > 0) || !(v <= max)) throw InputError(src, field, fmt("must be in (0, %g]", max));
  };
  positive(resolution_m, "resolution_m", 0.1);
  positive(cartesian_step_m, "cartesian_step_m", 0.1);
  positive(cartesian_step_rad, "cartesian_step_rad", 1.0);
  positive(max_joint_jump_rad, "max_joint_jump_rad", M_PI);
  if (!(lift_m >= 0) || !(lift_m <= 1.0)) throw InputError(src, "lift_m", "must be in [0, 1]");
  if (!(approach_cone_deg >= 0) || !(approach_cone_deg <= 90)) {
    throw InputError(src, "approach_cone_deg", "must be in [0, 90]");
  }
  for (double t : approach_tilts_deg) {
    if (!(t > 0) || !(t < 90)) throw InputError(src, "approach_tilts_deg", fmt("%g: each must be in (0, 90)", t));
  }
  if (max_step_halvings < 0 || max_step_halvings > 10) {
    throw InputError(src, "max_step_halvings", "must be in [0, 10]");
  }
  if (approach_azimuths < 1 || approach_azimuths > 64) {
    throw InputError(src, "approach_azimuths", "must be in [1, 64]");
  }
  for (size_t w = 0; w < place_via.size(); ++w) {
    const std::string key = "place_via[" + std::to_string(w) + "]";
    if (!place) throw InputError(src, key, "needs a place position");
    if (place_via[w] == nullptr || place_via[w]->empty() || place_via[w]->back() != *place) {
      throw InputError(src, key, "must end at the place position");
    }
    for (const JointVector& q : *place_via[w]) {
      if (q.size() != place->size() || !q.allFinite()) {
        throw InputError(src, key, "every waypoint needs " + std::to_string(place->size()) + " finite joint values");
      }
    }
  }
}

std::vector<std::string> planner_names() { return planning_internal::ompl_planner_names(); }

namespace {

// One planning call's clock, checker, budget and result: what plan() and plan_motion()
// share. finish() stamps the result (an unsolved one loses its trajectory).
struct PlanRun {
  PlanRun(RobotScratch& scratch, const KinematicChain& chain, const std::vector<double>& joint_radius,
          const MotionOptions& o, double budget_ms)
      : t0(Clock::now()),
        checker(scratch, chain, joint_radius, o.resolution_m),
        budget(t0 + std::chrono::duration_cast<Clock::duration>(
                        std::chrono::duration<double, std::milli>(std::max(0.0, budget_ms))),
               checker, o.max_state_checks, o.cancel) {}

  GraspPlan finish(PlanStatus status, std::string message) {
    out.status = status;
    out.message = std::move(message);
    out.timings.total_ms = ms_between(t0, Clock::now());
    out.state_checks = checker.states();
    if (status != PlanStatus::kSolved) out.trajectory = Trajectory{};
    return out;
  }

  Clock::time_point t0;
  MotionChecker checker;
  Budget budget;
  GraspPlan out;
};

}  // namespace

struct GraspPlanner::Impl {
  const RobotBodies* robot = nullptr;
  planning_internal::SweepBounds bounds;

  const Cell& cell() const { return robot->cell(); }

  // A straight TCP line from_tcp -> to_tcp starting at q_start (whose TCP is from_tcp),
  // with the IK solution nearest the previous one at every step; every joint-space
  // segment between steps is checked at the workspace resolution. A step whose nearest
  // solution is more than max_joint_jump_rad away is halved, up to max_step_halvings
  // times (1/32 of a step by default): near a wrist singularity joints 4 and 6 turn fast
  // for a small TCP motion, which finer steps follow; a branch switch (a wrist flip
  // through the singularity) stays a jump however fine the step, and fails the line.
  // checked = false: IK and jumps only (the caller checks the motions).
  CartesianResult cartesian(const Pose& from_tcp, const Pose& to_tcp, const JointVector& q_start, const TcpInfo& tcp,
                            MotionChecker& checker, const MotionOptions& o, const Budget& budget,
                            std::vector<JointVector>* out, bool checked = true) const {
    const Eigen::Quaterniond r0(from_tcp.linear()), r1(to_tcp.linear());
    const double distance = (to_tcp.translation() - from_tcp.translation()).norm();
    const double angle = r0.angularDistance(r1);
    const int n = std::max(1, static_cast<int>(std::ceil(std::max(distance / o.cartesian_step_m, angle / o.cartesian_step_rad))));
    std::vector<JointVector> solutions;
    JointVector q = q_start;
    out->assign(1, q);
    // From q (at u0) to u1, halving while the nearest solution jumps.
    const std::function<CartesianResult(double, double, int)> advance = [&](double u0, double u1, int depth) {
      if (budget.spent()) return CartesianResult::kTimeout;
      Pose base_from_tcp = Pose::Identity();
      base_from_tcp.linear() = r0.slerp(u1, r1).toRotationMatrix();
      base_from_tcp.translation() = from_tcp.translation() + u1 * (to_tcp.translation() - from_tcp.translation());
      if (cell().ik->solve(cell().flange_target(base_from_tcp, tcp), &solutions) == 0) return CartesianResult::kNoIk;
      const JointVector* best = nullptr;
      double best_jump = 1e300;
      for (const JointVector& s : solutions) {
        const double jump = (s - q).cwiseAbs().maxCoeff();
        if (jump < best_jump) {
          best_jump = jump;
          best = &s;
        }
      }
      if (best_jump > o.max_joint_jump_rad) {
        if (depth >= o.max_step_halvings) return CartesianResult::kJump;
        const double mid = (u0 + u1) / 2;
        const CartesianResult first = advance(u0, mid, depth + 1);
        return first != CartesianResult::kOk ? first : advance(mid, u1, depth + 1);
      }
      const JointVector next = *best;  // `solutions` is reused by the next solve
      if (checked && !checker.motion(q, next, true)) return CartesianResult::kCollision;
      q = next;
      out->push_back(q);
      return CartesianResult::kOk;
    };
    for (int k = 1; k <= n; ++k) {
      const CartesianResult r = advance(static_cast<double>(k - 1) / n, static_cast<double>(k) / n, 0);
      if (r != CartesianResult::kOk) return r;
    }
    return CartesianResult::kOk;
  }

  // The approach search of one IK pair whose straight approach failed: approaches traced
  // out from the grasp configuration q_grasp (so the grasp end is the filter's), first
  // the pre-grasp at half the standoff on the axis, then dog-legs whose last
  // straight_approach_m lie on the axis and whose upper part is tilted. The first whose
  // every step and pre-grasp are free wins; *approach runs pre-grasp -> grasp.
  bool search_approach(const Grasp& grasp, const FeasibleGrasp& feasible, const JointVector& q_grasp,
                       const TcpInfo& tcp, MotionChecker& checker, const MotionOptions& o, const Budget& budget,
                       std::vector<JointVector>* approach, double* tilt_deg, double* standoff_m, bool* planned) const {
    if (budget.spent() || !checker.valid(q_grasp, true)) return false;
    const Pose& at = feasible.base_from_tcp;
    const Eigen::Vector3d axis = approach_in_base(at, grasp);  // towards the part
    const double d = grasp.pregrasp_distance;
    const double straight = std::min(tcp.straight_approach_m, d);
    const auto moved = [&at](const Eigen::Vector3d& by) {
      Pose p = at;
      p.translation() += by;
      return p;
    };
    std::vector<JointVector> out, upper;
    const auto finish = [&](double tilt, double standoff) {
      if (!checker.valid(out.back())) return false;  // the pre-grasp itself, touching nothing
      approach->assign(out.rbegin(), out.rend());
      *tilt_deg = tilt;
      *standoff_m = standoff;
      return true;
    };
    // A nearer pre-grasp on the axis (an obstacle at the far end of the line).
    const double near = std::max(straight, d / 2);
    if (near < d && cartesian(at, moved(-near * axis), q_grasp, tcp, checker, o, budget, &out) == CartesianResult::kOk &&
        finish(0, near)) {
      return true;
    }
    if (straight >= d || budget.spent()) return false;
    // The straight part, shared by every tilt.
    const Pose bend = moved(-straight * axis);
    if (cartesian(at, bend, q_grasp, tcp, checker, o, budget, &out) != CartesianResult::kOk) return false;
    const std::vector<JointVector> lower = out;
    const Eigen::Vector3d u = axis.unitOrthogonal();
    for (const auto& [tilt, dir] : tilted_directions(axis, u, axis.cross(u), -Eigen::Vector3d::UnitZ(), o)) {
      if (budget.spent()) return false;
      Pose pre = bend;
      pre.translation() -= (d - straight) * dir;
      if (cartesian(bend, pre, lower.back(), tcp, checker, o, budget, &upper) != CartesianResult::kOk) continue;
      out = lower;
      out.insert(out.end(), upper.begin() + 1, upper.end());
      if (finish(tilt, d)) return true;
    }
    // The planner's turn: the pre-grasp where the straight part begins, which the
    // transfer reaches however it can.
    out = lower;
    *planned = o.plan_approach && !budget.spent() && finish(0, straight);
    return *planned;
  }

  // The retreat search of an IK pair whose straight lift failed: straight up for the
  // tool's straight part (the part's straight lift was checked by the pick planner),
  // then tilted from vertical up to the straight lift's height; the first whose steps
  // are free, for the arm and (carried_free) the part, wins.
  bool search_retreat(const FeasibleGrasp& feasible, const JointVector& q_grasp, const TcpInfo& tcp,
                      MotionChecker& checker, const MotionOptions& o, const Budget& budget,
                      std::vector<JointVector>* retreat, double* tilt_deg, bool* planned) const {
    const Pose& at = feasible.base_from_tcp;
    const double straight = std::min(tcp.straight_approach_m, o.lift_m);
    if (straight >= o.lift_m || budget.spent()) return false;
    Pose bend = at;
    bend.translation().z() += straight;
    std::vector<JointVector> lower, upper;
    if (cartesian(at, bend, q_grasp, tcp, checker, o, budget, &lower) != CartesianResult::kOk) return false;
    const Eigen::Vector3d from(0, 0, straight), up = Eigen::Vector3d::UnitZ();
    for (const auto& [tilt, dir] : tilted_directions(up, Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(), up, o)) {
      if (budget.spent()) return false;
      const double length = (o.lift_m - straight) / dir.z();  // up to the straight lift's height
      if (o.carried_free && !o.carried_free(from, from + length * dir)) continue;
      Pose top = bend;
      top.translation() += length * dir;
      if (cartesian(bend, top, lower.back(), tcp, checker, o, budget, &upper) != CartesianResult::kOk) continue;
      *retreat = lower;
      retreat->insert(retreat->end(), upper.begin() + 1, upper.end());
      *tilt_deg = tilt;
      return true;
    }
    // The planner's turn, with a place position: the place leg starts at the top of the
    // straight part (the part's straight lift was the pick planner's check).
    *planned = o.plan_approach && o.place.has_value() && !budget.spent();
    if (*planned) *retreat = lower;
    return *planned;
  }

  // The straight vertical TCP line from q's TCP up to the height top_z, q first, in
  // steps of kFromAboveStepM (IK only: the leg that uses it checks the motions); empty
  // when it rises less than kFromAboveMinRiseM, or has no IK or jumps.
  static constexpr double kFromAboveStepM = 0.02;
  static constexpr double kFromAboveMinRiseM = 0.03;
  std::vector<JointVector> vertical(const JointVector& q, double top_z, const TcpInfo& tcp, MotionChecker& checker,
                                    const MotionOptions& o, const Budget& budget) const {
    MotionOptions coarse = o;
    coarse.cartesian_step_m = std::max(o.cartesian_step_m, kFromAboveStepM);
    const Pose from = cell().base_from_tcp(q, tcp);
    if (top_z - from.translation().z() < kFromAboveMinRiseM) return {};
    Pose top = from;
    top.translation().z() = top_z;
    std::vector<JointVector> up;
    if (cartesian(from, top, q, tcp, checker, coarse, budget, &up, false) != CartesianResult::kOk) return {};
    return up;
  }

  // The way in from above each goal, for the transfer: the pre-grasp's TCP raised
  // straight up to the height of start's TCP (vertical()), reversed so that it ends at
  // the goal.
  std::vector<std::vector<JointVector>> ways_from_above(const JointVector& start, const std::vector<JointVector>& goals,
                                                        const TcpInfo& tcp, MotionChecker& checker, const MotionOptions& o,
                                                        const Budget& budget) const {
    const double top_z = cell().base_from_tcp(start, tcp).translation().z();
    std::vector<std::vector<JointVector>> ways;
    for (const JointVector& goal : goals) {
      std::vector<JointVector> up = vertical(goal, top_z, tcp, checker, o, budget);
      if (!up.empty()) ways.emplace_back(up.rbegin(), up.rend());
    }
    return ways;
  }

  // The way up out of the bin, for the place leg: the lift's TCP raised straight up to
  // top_z (vertical()), then straight to the place, or on to the start of one of `ways`
  // (the kept ways to the place) and along it.
  std::vector<std::vector<JointVector>> ways_up_from(const JointVector& lift, double top_z, const JointVector& place,
                                                     const std::vector<const std::vector<JointVector>*>& ways,
                                                     const TcpInfo& tcp, MotionChecker& checker, const MotionOptions& o,
                                                     const Budget& budget) const {
    std::vector<JointVector> up = vertical(lift, top_z, tcp, checker, o, budget);
    if (up.empty()) return {};
    std::vector<std::vector<JointVector>> out;
    out.push_back(up);
    out.back().push_back(place);
    for (const std::vector<JointVector>* w : ways) {
      if (w == nullptr || w->empty() || w->back() != place) continue;
      out.push_back(up);
      out.back().insert(out.back().end(), w->begin(), w->end());
    }
    return out;
  }

  // The transfer from `start` to one of `goals` (planning_internal::plan_leg): the
  // straight joint-space line to each of the first three goals, then along the known
  // ways (`ways`, then what `more` makes: the ways in from above the goals, the way up
  // from the lift), then OMPL towards all of them at once. Solved: *path runs start ->
  // goals[*goal]; out->direct, out->place_via (one of `ways` joined),
  // out->transfer_from_above (one of more's) and out->timings' plan and simplify times
  // are set.
  PlanStatus transfer(const JointVector& start, const std::vector<JointVector>& goals, MotionChecker& checker,
                      const MotionOptions& o, const Budget& budget, std::vector<JointVector>* path, int* goal,
                      GraspPlan* out, std::string* message, const std::vector<const std::vector<JointVector>*>& ways = {},
                      const planning_internal::WayMaker& more = nullptr) const {
    const Clock::time_point tp = Clock::now();
    const planning_internal::LegTime motion_time = [this](const std::vector<JointVector>& path) {
      return timed_path(path, TrajectoryStage::kTransfer, cell().max_velocity, cell().max_acceleration).duration();
    };
    planning_internal::LegResult r = planning_internal::plan_leg(checker, start, goals, ways, o.planner, o.seed,
                                                                 o.simplify, o.direct_first, budget, more, o.roadmap.get(),
                                                                 motion_time);
    out->timings.simplify_ms = r.simplify_ms;
    out->timings.plan_ms = ms_between(tp, Clock::now()) - out->timings.simplify_ms;
    *goal = r.goal;
    const auto failed = [&](PlanStatus status, std::string why) {
      *message = std::move(why);
      return status;
    };
    switch (r.outcome) {
      case OmplOutcome::kExact: break;
      case OmplOutcome::kTimeout:
        if (budget.cancelled()) return failed(PlanStatus::kCancelled, o.planner + ": cancelled");
        return failed(PlanStatus::kTimeout, o.planner + ": " + r.planner_status);
      case OmplOutcome::kInvalidStart: return failed(PlanStatus::kStartInCollision, o.planner + ": " + r.planner_status);
      case OmplOutcome::kInvalidGoal: return failed(PlanStatus::kGoalInCollision, o.planner + ": " + r.planner_status);
      case OmplOutcome::kNoPath: return failed(PlanStatus::kNoPath, o.planner + ": " + r.planner_status);
    }
    if (r.goal < 0) return failed(PlanStatus::kInvalidTrajectory, "the planned path does not end at a goal");
    out->direct = r.direct;
    out->place_via = r.via && r.way < static_cast<int>(ways.size());
    out->transfer_from_above = r.via && r.way >= static_cast<int>(ways.size());
    out->transfer_roadmap = r.roadmap;
    *path = std::move(r.path);
    return PlanStatus::kSolved;
  }

  // At most this many refused stretches are planned again in one pass.
  static constexpr int kMaxMends = 3;

  // What the independent check refused (`verdict`) on a planned stage of
  // out->trajectory, mended where it was refused: a transfer or place segment that
  // grazes something between two of the planner's checks. The stretch from the refused
  // segment's start to the next waypoint of its stage that is valid (the segment's own
  // end, unless that collides) is planned again (transfer(): the straight line first)
  // with motions checked at half the checker's resolution, on a place stage with the
  // part (`held`, not modelled when null) in the gripper, spliced in, and checked again
  // (recheck()); up to kMaxMends times, all of them within half of what is left of
  // `budget`, so that a mend that fails leaves the rest to the whole grasp planned again
  // at half the resolution (refine_if_refused). A stretch that comes back as the
  // refused segment itself, or cannot be planned, ends the mending. The last verdict;
  // out->segments_replanned counts the mends (*place_mends, when given, those on place
  // segments), *lift_end (a waypoint index after the transfer) moves with those before
  // it, and the checker is left holding as `holding` says.
  template <class Recheck>
  TrajectoryCheck mend(TrajectoryCheck verdict, MotionChecker& checker, const MotionOptions& o, const Budget& budget,
                       const CarriedPart* held, bool holding, GraspPlan* out, size_t* lift_end, int* place_mends,
                       const Recheck& recheck) const {
    Trajectory& tr = out->trajectory;
    const double resolution = checker.resolution();
    const std::vector<double> held_radius =
        held != nullptr ? planning_internal::carried_radius(bounds, *held) : std::vector<double>{};
    const Budget mending = budget.half_of_what_is_left();
    for (int n = 0; !verdict.ok && n < kMaxMends && !mending.spent(); ++n) {
      if (verdict.segment < 0 || static_cast<size_t>(verdict.segment) >= tr.segment_stage.size()) break;
      const size_t k = static_cast<size_t>(verdict.segment);
      const TrajectoryStage stage = tr.segment_stage[k];
      if (stage != TrajectoryStage::kTransfer && stage != TrajectoryStage::kPlace) break;
      checker.hold(stage == TrajectoryStage::kPlace, held, held_radius);
      checker.set_resolution(resolution / 2);
      size_t end = k + 1;
      bool end_valid = checker.valid(tr.waypoints[end]);
      while (!end_valid && end < tr.segment_stage.size() && tr.segment_stage[end] == stage) {
        end_valid = checker.valid(tr.waypoints[++end]);
      }
      std::vector<JointVector> path;
      int goal = -1;
      GraspPlan leg;
      std::string why;
      MotionOptions again = o;
      again.seed = o.seed + 1 + static_cast<std::uint64_t>(n);
      const PlanStatus ps = end_valid ? transfer(tr.waypoints[k], {tr.waypoints[end]}, checker, again, mending, &path,
                                                 &goal, &leg, &why)
                                      : PlanStatus::kGoalInCollision;
      checker.set_resolution(resolution);
      checker.hold(holding, held, held_radius);
      out->timings.add_stages(leg.timings);
      if (ps != PlanStatus::kSolved || path.size() < 2 || (path.size() == 2 && end == k + 1)) break;
      const auto w = tr.waypoints.begin() + static_cast<std::ptrdiff_t>(k);
      tr.waypoints.erase(w + 1, w + static_cast<std::ptrdiff_t>(end - k));
      tr.waypoints.insert(tr.waypoints.begin() + static_cast<std::ptrdiff_t>(k + 1), path.begin() + 1, path.end() - 1);
      const auto st = tr.segment_stage.begin() + static_cast<std::ptrdiff_t>(k);
      tr.segment_stage.erase(st, st + static_cast<std::ptrdiff_t>(end - k));
      tr.segment_stage.insert(tr.segment_stage.begin() + static_cast<std::ptrdiff_t>(k), path.size() - 1, stage);
      if (lift_end != nullptr && k + 1 < *lift_end) *lift_end = *lift_end + (path.size() - 1) - (end - k);
      ++out->segments_replanned;
      if (place_mends != nullptr && stage == TrajectoryStage::kPlace) ++*place_mends;
      verdict = recheck();
    }
    return verdict;
  }
};

GraspPlanner::GraspPlanner(const RobotBodies& robot) : impl_(std::make_unique<Impl>()) {
  impl_->robot = &robot;
  impl_->bounds = planning_internal::compute_sweep_bounds(robot);
}
GraspPlanner::~GraspPlanner() = default;
GraspPlanner::GraspPlanner(GraspPlanner&&) noexcept = default;
GraspPlanner& GraspPlanner::operator=(GraspPlanner&&) noexcept = default;

const std::vector<double>& GraspPlanner::joint_radii() const { return impl_->bounds.joint_radius; }
const RobotBodies& GraspPlanner::robot() const { return *impl_->robot; }

double GraspPlanner::sweep_bound(const JointVector& a, const JointVector& b) const {
  return planning_internal::sweep_distance(impl_->bounds.joint_radius, a, b);
}

namespace {

// `pass` (options, budget_ms) once, and when the independent check refuses its plan
// once more at half the resolution within what is left of both budgets: the checks and
// times of both passes, the refusal named in the message.
template <class Pass>
GraspPlan refine_if_refused(const MotionOptions& o, double budget_ms, const Pass& pass) {
  o.validate();
  if (std::isnan(budget_ms) || budget_ms > kMaxBudgetMs) {
    throw InputError("grasp planner", "budget_ms", fmt("must be a number of milliseconds up to %g", kMaxBudgetMs));
  }
  const Clock::time_point t0 = Clock::now();
  GraspPlan first = pass(o, budget_ms);
  first.resolution_m = o.resolution_m;
  if (first.status != PlanStatus::kInvalidTrajectory) return first;
  const double left_ms = budget_ms - ms_between(t0, Clock::now());
  const bool cancelled = o.cancel != nullptr && o.cancel->load(std::memory_order_relaxed);
  if (left_ms <= 0 || cancelled || (o.max_state_checks > 0 && first.state_checks >= o.max_state_checks)) return first;
  MotionOptions fine = o;
  fine.resolution_m = o.resolution_m / 2;
  if (o.max_state_checks > 0) fine.max_state_checks = o.max_state_checks - first.state_checks;
  GraspPlan second = pass(fine, left_ms);
  second.resolution_m = fine.resolution_m;
  second.state_checks += first.state_checks;
  second.timings.add_stages(first.timings);
  second.timings.total_ms = ms_between(t0, Clock::now());
  second.message = fmt("planned again at %.1f mm, the plan at %.1f mm refused (", 1000 * fine.resolution_m,
                       1000 * o.resolution_m) +
                   first.message + "): " + second.message;
  return second;
}

// What the message says of the stretches mended after the independent check (Impl::mend).
std::string mended(const GraspPlan& p, double resolution_m) {
  if (p.segments_replanned == 0) return "";
  return fmt(p.segments_replanned == 1 ? ", %.0f stretch the independent check refused planned again at %.1f mm"
                                       : ", %.0f stretches the independent check refused planned again at %.1f mm",
             p.segments_replanned, 500 * resolution_m);
}

}  // namespace

GraspPlan GraspPlanner::plan(const Grasp& grasp, const FeasibleGrasp& feasible, const JointVector& start,
                             RobotScratch& scratch, const MotionOptions& o, double budget_ms) const {
  return refine_if_refused(o, budget_ms, [&](const MotionOptions& mo, double ms) {
    return plan_pass(grasp, feasible, start, scratch, mo, ms);
  });
}

GraspPlan GraspPlanner::plan_motion(const JointVector& start, const JointVector& goal, RobotScratch& scratch,
                                    const MotionOptions& o, double budget_ms, const CarriedPart* held) const {
  return refine_if_refused(o, budget_ms, [&](const MotionOptions& mo, double ms) {
    return motion_pass(start, goal, scratch, mo, ms, held);
  });
}

GraspPlan GraspPlanner::plan_pass(const Grasp& grasp, const FeasibleGrasp& feasible, const JointVector& start,
                                  RobotScratch& scratch, const MotionOptions& o, double budget_ms) const {
  const Cell& cell = impl_->cell();
  const TcpInfo& tcp = cell.tool.tcp(grasp.tool);
  PlanRun run(scratch, *cell.robot, impl_->bounds.joint_radius, o, budget_ms);
  MotionChecker& checker = run.checker;
  const Budget& budget = run.budget;
  GraspPlan& out = run.out;
  const auto finish = [&run](PlanStatus status, std::string message) { return run.finish(status, std::move(message)); };
  if (start.size() != cell.robot->dof() || !checker.valid(start)) {
    return finish(PlanStatus::kStartInCollision, "the start configuration collides or is outside the joint limits");
  }

  // 1. Approach and retreat per IK pair: they decide which pre-grasps are goals.
  struct Candidate {
    int pair = -1;
    std::vector<JointVector> approach, retreat;
    double tilt_deg = 0, standoff_m = 0, retreat_tilt_deg = 0;
    bool approach_planned = false, retreat_planned = false;
  };
  std::vector<Candidate> candidates;
  int goal_collisions = 0, approach_failures = 0, retreat_failures = 0;
  bool searched = false;
  CartesianResult last_approach = CartesianResult::kOk, last_retreat = CartesianResult::kOk;
  Pose base_from_lift_tcp = feasible.base_from_tcp;
  base_from_lift_tcp.translation().z() += o.lift_m;
  const Clock::time_point ta = Clock::now();
  // The straight lines of every pair first (cheap); the search only when none passes,
  // pair by pair until one does.
  std::vector<std::vector<JointVector>> straight_approach(feasible.pairs.size());
  for (size_t i = 0; i < feasible.pairs.size(); ++i) {
    if (budget.spent()) break;
    const JointVector& pre = feasible.pairs[i].first;
    if (!checker.valid(pre)) {
      ++goal_collisions;
      continue;
    }
    Candidate c;
    c.pair = static_cast<int>(i);
    c.standoff_m = grasp.pregrasp_distance;
    last_approach = impl_->cartesian(feasible.base_from_pregrasp_tcp, feasible.base_from_tcp, pre, tcp, checker, o, budget,
                                     &c.approach);
    if (last_approach != CartesianResult::kOk) {
      ++approach_failures;
      continue;
    }
    straight_approach[i] = c.approach;
    last_retreat =
        impl_->cartesian(feasible.base_from_tcp, base_from_lift_tcp, c.approach.back(), tcp, checker, o, budget, &c.retreat);
    if (last_retreat != CartesianResult::kOk) {
      ++retreat_failures;
      continue;
    }
    candidates.push_back(std::move(c));
  }
  for (size_t i = 0; o.approach_search && candidates.empty() && i < feasible.pairs.size() && !budget.spent(); ++i) {
    searched = true;
    Candidate c;
    c.pair = static_cast<int>(i);
    c.standoff_m = grasp.pregrasp_distance;
    if (!straight_approach[i].empty()) {
      c.approach = straight_approach[i];  // its straight lift failed
    } else if (!impl_->search_approach(grasp, feasible, feasible.pairs[i].second, tcp, checker, o, budget, &c.approach,
                                       &c.tilt_deg, &c.standoff_m, &c.approach_planned)) {
      continue;
    } else if (impl_->cartesian(feasible.base_from_tcp, base_from_lift_tcp, c.approach.back(), tcp, checker, o, budget,
                                &c.retreat) == CartesianResult::kOk) {
      candidates.push_back(std::move(c));
      break;
    }
    if (impl_->search_retreat(feasible, c.approach.back(), tcp, checker, o, budget, &c.retreat, &c.retreat_tilt_deg,
                              &c.retreat_planned)) {
      candidates.push_back(std::move(c));
    }
  }
  out.timings.approach_ms = ms_between(ta, Clock::now());
  auto why = [](CartesianResult r) {
    switch (r) {
      case CartesianResult::kNoIk: return "no IK on the straight line";
      case CartesianResult::kJump: return "a joint jump (branch switch) on the straight line";
      case CartesianResult::kCollision: return "a collision on the straight line";
      case CartesianResult::kTimeout: return "out of time";
      default: return "";
    }
  };
  if (candidates.empty()) {
    if (budget.cancelled()) return finish(PlanStatus::kCancelled, "cancelled while checking approaches");
    if (budget.spent() || last_approach == CartesianResult::kTimeout || last_retreat == CartesianResult::kTimeout) {
      return finish(PlanStatus::kTimeout, "the budget ran out while checking approaches");
    }
    const std::string search = searched ? " (and none of the search was free)" : "";
    if (retreat_failures > 0) {
      return finish(PlanStatus::kRetreatBlocked, fmt("%.0f IK pairs: retreat failed on each, last by ", retreat_failures) +
                                                     why(last_retreat) + search);
    }
    if (approach_failures > 0) {
      return finish(PlanStatus::kApproachBlocked, fmt("%.0f IK pairs: approach failed on each, last by ", approach_failures) +
                                                      why(last_approach) + search);
    }
    return finish(PlanStatus::kGoalInCollision, fmt("all %.0f pre-grasp configurations collide", goal_collisions) + search);
  }

  // 2. The transfer: straight line first, then OMPL towards every goal at once.
  std::vector<JointVector> goals;
  for (const Candidate& c : candidates) goals.push_back(c.approach.front());
  std::vector<JointVector> transfer;
  int chosen = -1;
  std::string transfer_message;
  const PlanStatus ts =
      impl_->transfer(start, goals, checker, o, budget, &transfer, &chosen, &out, &transfer_message, {},
                      o.ways_from_above ? planning_internal::WayMaker([&] {
                        return impl_->ways_from_above(start, goals, tcp, checker, o, budget);
                      })
                                            : nullptr);
  if (ts != PlanStatus::kSolved) {
    // Every goal a planned approach's: say so (the search found no Cartesian way in).
    const bool planned = std::all_of(candidates.begin(), candidates.end(), [](const Candidate& c) { return c.approach_planned; });
    return finish(ts, (planned ? "transfer to the approach's straight part: " : "") + transfer_message);
  }

  // 3. The whole trajectory, its time law, and the independent check.
  const Candidate& c = candidates[static_cast<size_t>(chosen)];
  out.pair_index = c.pair;
  out.approach_tilt_deg = c.tilt_deg;
  out.approach_standoff_m = c.standoff_m;
  out.retreat_tilt_deg = c.retreat_tilt_deg;
  out.approach_planned = c.approach_planned;
  out.retreat_planned = c.retreat_planned;
  Trajectory& tr = out.trajectory;
  for (const JointVector& q : transfer) append_waypoint(&tr, q, TrajectoryStage::kTransfer);
  for (const JointVector& q : c.approach) append_waypoint(&tr, q, TrajectoryStage::kApproach);
  for (const JointVector& q : c.retreat) append_waypoint(&tr, q, TrajectoryStage::kRetreat);

  // 4. The place leg, the part in the gripper where it was grasped.
  const CarriedPart part = grasped_part(cell, o.carried, c.approach.back(), o.base_from_part);
  const CarriedPart* held = o.carried ? &part : nullptr;
  size_t lift_end = tr.waypoints.size();
  // The leg from the lift to the place (joining one of `ways` when given), appended to the
  // trajectory; a status other than kSolved, with *failure, ends the plan.
  const auto place_leg = [&](const std::vector<const std::vector<JointVector>*>& ways, PlanStatus* status,
                             std::string* failure) {
    checker.hold(true, held, held ? planning_internal::carried_radius(impl_->bounds, part) : std::vector<double>{});
    std::vector<JointVector> place_path;
    GraspPlan leg;
    std::string place_message = "the place position collides";
    int reached = -1;
    const JointVector& lift = tr.waypoints.back();
    const planning_internal::WayMaker up = [&] {
      return impl_->ways_up_from(lift, cell.base_from_tcp(start, tcp).translation().z(), *o.place, ways, tcp, checker,
                                 o, budget);
    };
    const PlanStatus ps = checker.valid(*o.place)
                              ? impl_->transfer(lift, {*o.place}, checker, o, budget, &place_path, &reached, &leg,
                                                &place_message, ways, o.ways_from_above ? up : nullptr)
                              : PlanStatus::kGoalInCollision;
    checker.hold(false);
    out.timings.add_stages(leg.timings);  // the leg's plan and simplify times
    if (c.retreat_planned) place_message = "from the lift's straight part: " + place_message;
    *status = ps;
    if (ps == PlanStatus::kCancelled || ps == PlanStatus::kTimeout) {
      *failure = "place: " + place_message;
    } else if (ps != PlanStatus::kSolved) {
      *status = PlanStatus::kPlaceBlocked;
      *failure = "lift to place with the part" + std::string(held ? "" : " (not modelled)") + ": " + place_message;
    }
    out.place_direct = leg.direct;
    out.place_via = leg.place_via;
    out.place_up = leg.transfer_from_above;
    out.place_roadmap = leg.transfer_roadmap;
    for (const JointVector& q : place_path) append_waypoint(&tr, q, TrajectoryStage::kPlace);
    return *status == PlanStatus::kSolved;
  };
  PlanStatus place_status = PlanStatus::kSolved;
  std::string place_failure;
  std::vector<const std::vector<JointVector>*> ways;
  for (const auto& w : o.place_via) ways.push_back(w.get());
  if (o.place && !place_leg(ways, &place_status, &place_failure)) return finish(place_status, place_failure);
  const auto recheck = [&] { return time_and_check(start, scratch, o, &out, held); };
  int place_mends = 0;
  TrajectoryCheck verdict =
      impl_->mend(recheck(), checker, o, budget, held, false, &out, &lift_end, &place_mends, recheck);
  // A mended straight line is straight no more.
  const auto one_segment = [&tr](TrajectoryStage stage) {
    return std::count(tr.segment_stage.begin(), tr.segment_stage.end(), stage) == 1;
  };
  out.direct = out.direct && one_segment(TrajectoryStage::kTransfer);
  out.place_direct = out.place_direct && one_segment(TrajectoryStage::kPlace);
  if (!verdict.ok && out.place_via && verdict.segment >= static_cast<int>(lift_end) - 1) {
    // The joined way passed the planner's checks but not the independent one, which
    // samples twice as densely (a graze between two checks): the planner's own leg.
    tr.waypoints.resize(lift_end);
    tr.segment_stage.resize(lift_end - 1);
    out.segments_replanned -= place_mends;  // those stretches are gone with the leg
    if (!place_leg({}, &place_status, &place_failure)) return finish(place_status, place_failure);
    verdict = time_and_check(start, scratch, o, &out, held);
  }
  if (!verdict.ok) return finish(PlanStatus::kInvalidTrajectory, verdict.problem);
  std::string how = out.direct                ? "direct transfer"
                    : out.transfer_from_above ? "transfer in from above the pre-grasp"
                    : out.transfer_roadmap    ? "transfer through the cell's roadmap"
                                              : o.planner + " transfer";
  if (c.approach_planned) {
    how += fmt(", transfer planned to the approach's last %.0f mm (no way in from the pre-grasp at %.0f mm)",
               1000 * c.standoff_m, 1000 * grasp.pregrasp_distance);
  } else if (c.tilt_deg > 0) {
    how += fmt(", approach tilted %.0f deg above the last %.0f mm", c.tilt_deg, 1000 * std::min(tcp.straight_approach_m, c.standoff_m));
  } else if (c.standoff_m < grasp.pregrasp_distance) {
    how += fmt(", pre-grasp at %.0f mm instead of %.0f", 1000 * c.standoff_m, 1000 * grasp.pregrasp_distance);
  }
  if (c.retreat_planned) {
    how += fmt(", the place leg planned from the lift's first %.0f mm", 1000 * std::min(tcp.straight_approach_m, o.lift_m));
  } else if (c.retreat_tilt_deg > 0) {
    how += fmt(", retreat tilted %.0f deg above the first %.0f mm", c.retreat_tilt_deg,
               1000 * std::min(tcp.straight_approach_m, o.lift_m));
  }
  if (o.place) {
    how += out.place_direct ? ", direct to the place"
           : out.place_via  ? ", to the place along the kept way"
           : out.place_up   ? ", straight up out of the bin, then to the place"
           : out.place_roadmap ? ", to the place through the cell's roadmap"
                            : ", " + o.planner + " to the place";
  }
  return finish(PlanStatus::kSolved, how + mended(out, o.resolution_m));
}

GraspPlan GraspPlanner::motion_pass(const JointVector& start, const JointVector& goal, RobotScratch& scratch,
                                    const MotionOptions& o, double budget_ms, const CarriedPart* held) const {
  const Cell& cell = impl_->cell();
  PlanRun run(scratch, *cell.robot, impl_->bounds.joint_radius, o, budget_ms);
  if (held != nullptr && held->body == nullptr) held = nullptr;
  struct Holding {  // the part in the gripper until the plan returns
    MotionChecker* checker;
    ~Holding() {
      if (checker) checker->hold(false);
    }
  } holding{held ? &run.checker : nullptr};
  if (held) run.checker.hold(true, held, planning_internal::carried_radius(impl_->bounds, *held));
  if (start.size() != cell.robot->dof() || !run.checker.valid(start)) {
    return run.finish(PlanStatus::kStartInCollision, "the start configuration collides or is outside the joint limits");
  }
  if (goal.size() != cell.robot->dof() || !run.checker.valid(goal)) {
    return run.finish(PlanStatus::kGoalInCollision, "the goal configuration collides or is outside the joint limits");
  }
  std::vector<JointVector> path;
  int reached = -1;
  std::string message;
  const PlanStatus ts = impl_->transfer(start, {goal}, run.checker, o, run.budget, &path, &reached, &run.out, &message);
  if (ts != PlanStatus::kSolved) return run.finish(ts, message);
  for (const JointVector& q : path) {
    append_waypoint(&run.out.trajectory, q, held ? TrajectoryStage::kPlace : TrajectoryStage::kTransfer);
  }
  const auto recheck = [&] { return time_and_check(start, scratch, o, &run.out, held); };
  const TrajectoryCheck verdict =
      impl_->mend(recheck(), run.checker, o, run.budget, held, held != nullptr, &run.out, nullptr, nullptr, recheck);
  run.out.direct = run.out.direct && run.out.trajectory.segments() == 1;  // a mended line is straight no more
  if (!verdict.ok) return run.finish(PlanStatus::kInvalidTrajectory, verdict.problem);
  return run.finish(PlanStatus::kSolved,
                    (run.out.direct ? "direct motion" : o.planner + " motion") + mended(run.out, o.resolution_m));
}

TrajectoryCheck GraspPlanner::time_and_check(const JointVector& start, RobotScratch& scratch, const MotionOptions& o,
                                             GraspPlan* out, const CarriedPart* carried) const {
  const Cell& cell = impl_->cell();
  time_parameterize(&out->trajectory, cell.max_velocity, cell.max_acceleration);
  if (o.tamper) o.tamper(&out->trajectory);
  const Clock::time_point tv = Clock::now();
  TrajectoryCheck verdict = check(out->trajectory, start, scratch, o.resolution_m, carried);
  out->timings.validate_ms += ms_between(tv, Clock::now());
  if (!verdict.ok) verdict.problem = "independent check: " + verdict.problem;
  return verdict;
}

TrajectoryCheck GraspPlanner::check(const Trajectory& tr, const JointVector& start, RobotScratch& scratch,
                                    double resolution_m, const CarriedPart* carried, CheckScope scope) const {
  TrajectoryCheck v;
  const Cell& cell = impl_->cell();
  const KinematicChain& chain = *cell.robot;
  auto fail = [&v](int segment, std::string problem) {
    v.ok = false;
    v.segment = segment;
    v.problem = std::move(problem);
    return v;
  };
  const size_t n = tr.waypoints.size();
  if (n == 0) return fail(-1, "no waypoints");
  if (tr.segment_stage.size() + 1 != n) return fail(-1, "one stage per segment expected");
  if (tr.times.size() != n) return fail(-1, "one time per waypoint expected (time_parameterize)");
  for (size_t k = 0; k < n; ++k) {
    const JointVector& q = tr.waypoints[k];
    if (q.size() != chain.dof() || !q.allFinite()) return fail(static_cast<int>(k), "waypoint " + std::to_string(k) + " is not a finite configuration");
    // Limits are convex boxes: the straight segments between waypoints stay inside.
    if (!chain.within_limits(q, 1e-9)) return fail(static_cast<int>(k), "waypoint " + std::to_string(k) + " is outside the joint limits");
    if (!std::isfinite(tr.times[k]) || (k > 0 && tr.times[k] < tr.times[k - 1])) return fail(static_cast<int>(k), "times decrease");
  }
  if ((tr.waypoints[0] - start).cwiseAbs().maxCoeff() > 1e-9) return fail(0, "does not start at the start configuration");
  // Velocity: the mean speed of every joint over every segment (a necessary condition)
  // and the profiles' peak speeds.
  for (size_t k = 0; k + 1 < n; ++k) {
    const JointVector dq = tr.waypoints[k + 1] - tr.waypoints[k];
    const double dt = tr.times[k + 1] - tr.times[k];
    for (int j = 0; j < dq.size(); ++j) {
      const double vmax = cell.max_velocity[static_cast<size_t>(j)] * (1 + 1e-6);
      if (std::abs(dq[j]) > vmax * dt + 1e-12) return fail(static_cast<int>(k), "joint " + std::to_string(j + 1) + " too fast");
    }
  }
  for (const TimeProfile& p : tr.profiles) {
    for (int k = p.first; k < p.last && k + 1 < static_cast<int>(n); ++k) {
      const JointVector dq = tr.waypoints[static_cast<size_t>(k + 1)] - tr.waypoints[static_cast<size_t>(k)];
      for (int j = 0; j < dq.size(); ++j) {
        if (std::abs(dq[j]) * p.v_max > cell.max_velocity[static_cast<size_t>(j)] * (1 + 1e-6)) {
          return fail(k, "joint " + std::to_string(j + 1) + " peak speed above its limit");
        }
      }
    }
  }
  // Collisions, densely: per-body bounds at half the resolution (on place segments the
  // part's as well).
  const std::vector<std::vector<double>>& body_radius = impl_->bounds.radius;
  const std::vector<double> part_radius =
      carried != nullptr ? planning_internal::carried_radius(impl_->bounds, *carried) : std::vector<double>{};
  const double step = resolution_m / 2;
  // The scratch carries the part on place segments only; its own state comes back.
  struct Restore {
    RobotScratch& s;
    std::optional<CarriedPart> before;
    ~Restore() { s.carry(before ? &*before : nullptr); }
  } restore{scratch, scratch.carried() ? std::optional<CarriedPart>(*scratch.carried()) : std::nullopt};
  const CarriedPart* in_gripper = nullptr;
  scratch.carry(nullptr);
  const auto collides = [&scratch, scope](const JointVector& q, bool touch) {
    return scope == CheckScope::kMapOnly ? scratch.map_collision(q, touch) : scratch.in_collision(q, touch);
  };
  if (collides(tr.waypoints[0], false)) return fail(0, "the start collides");
  ++v.configurations;
  for (size_t k = 0; k + 1 < n; ++k) {
    const JointVector& a = tr.waypoints[k];
    const JointVector dq = tr.waypoints[k + 1] - a;
    double sweep = 0;
    const bool with_part = tr.segment_stage[k] == TrajectoryStage::kPlace && !part_radius.empty();
    const auto swept = [&](const std::vector<double>& r) {
      return planning_internal::sweep_distance(r, a, tr.waypoints[k + 1]);
    };
    for (const auto& r : body_radius) sweep = std::max(sweep, swept(r));
    if (with_part) sweep = std::max(sweep, swept(part_radius));
    const int steps = std::max(1, static_cast<int>(std::ceil(sweep / step)));
    const bool touch = tr.segment_stage[k] != TrajectoryStage::kTransfer;
    const CarriedPart* want = tr.segment_stage[k] == TrajectoryStage::kPlace ? carried : nullptr;
    if (want != in_gripper) scratch.carry(want);
    in_gripper = want;
    // Against the map alone, the segment goes in runs of kRun steps: a run none of whose
    // bodies can reach the map from its first configuration within the run's sweep bound
    // has no collision, and its configurations count as checked.
    constexpr int kRun = 32;
    for (int s0 = 0; s0 < steps; s0 += kRun) {
      const int s1 = std::min(steps, s0 + kRun);
      if (scope == CheckScope::kMapOnly &&
          scratch.map_out_of_reach(a + dq * (static_cast<double>(s0) / steps), touch, sweep * (s1 - s0) / steps)) {
        v.configurations += static_cast<size_t>(s1 - s0);
        continue;
      }
      for (int s = s0 + 1; s <= s1; ++s) {
        ++v.configurations;
        const JointVector q = a + dq * (static_cast<double>(s) / steps);
        if (collides(q, touch)) {
          const std::string what =
              scope == CheckScope::kMapOnly ? std::string("the bin map") : grasping_internal::collision_text(*impl_->robot, scratch, q, touch);
          return fail(static_cast<int>(k), std::string(to_string(tr.segment_stage[k])) + " segment " + std::to_string(k) +
                                               " collides at " + fmt("%.3f of its length", static_cast<double>(s) / steps) +
                                               (what.empty() ? "" : " (" + what + ")"));
        }
      }
    }
  }
  return v;
}

}  // namespace binpick
