#include "binpick/planning/grasp_planner.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "binpick/core/error.h"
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

}  // namespace

const char* to_string(PlanStatus status) {
  switch (status) {
    case PlanStatus::kSolved: return "solved";
    case PlanStatus::kNoPath: return "no_path";
    case PlanStatus::kTimeout: return "timeout";
    case PlanStatus::kApproachBlocked: return "approach_blocked";
    case PlanStatus::kRetreatBlocked: return "retreat_blocked";
    case PlanStatus::kRetreatBlockedByPart: return "retreat_blocked_by_part";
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
}

std::vector<std::string> planner_names() { return planning_internal::ompl_planner_names(); }

struct GraspPlanner::Impl {
  const RobotBodies* robot = nullptr;
  planning_internal::SweepBounds bounds;

  const Cell& cell() const { return robot->cell(); }

  // A straight TCP line from_tcp -> to_tcp starting at q_start (whose TCP is from_tcp),
  // with the IK solution nearest the previous one at every step; every joint-space
  // segment between steps is checked at the workspace resolution.
  CartesianResult cartesian(const Pose& from_tcp, const Pose& to_tcp, const JointVector& q_start, const TcpInfo& tcp,
                            MotionChecker& checker, const MotionOptions& o, const Budget& budget,
                            std::vector<JointVector>* out) const {
    const Eigen::Quaterniond r0(from_tcp.linear()), r1(to_tcp.linear());
    const double distance = (to_tcp.translation() - from_tcp.translation()).norm();
    const double angle = r0.angularDistance(r1);
    const int n = std::max(1, static_cast<int>(std::ceil(std::max(distance / o.cartesian_step_m, angle / o.cartesian_step_rad))));
    std::vector<JointVector> solutions;
    JointVector q = q_start;
    out->assign(1, q);
    for (int k = 1; k <= n; ++k) {
      if (budget.spent()) return CartesianResult::kTimeout;
      const double u = static_cast<double>(k) / n;
      Pose base_from_tcp = Pose::Identity();
      base_from_tcp.linear() = r0.slerp(u, r1).toRotationMatrix();
      base_from_tcp.translation() = from_tcp.translation() + u * (to_tcp.translation() - from_tcp.translation());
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
      if (best_jump > o.max_joint_jump_rad) return CartesianResult::kJump;
      if (!checker.motion(q, *best, true)) return CartesianResult::kCollision;
      q = *best;
      out->push_back(q);
    }
    return CartesianResult::kOk;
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
  double d = 0;
  for (int i = 0; i < a.size(); ++i) d += impl_->bounds.joint_radius[static_cast<size_t>(i)] * std::abs(b[i] - a[i]);
  return d;
}

GraspPlan GraspPlanner::plan(const Grasp& grasp, const FeasibleGrasp& feasible, const JointVector& start,
                             RobotScratch& scratch, const MotionOptions& o, double budget_ms) const {
  o.validate();
  const Clock::time_point t0 = Clock::now();
  const Clock::time_point deadline =
      t0 + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double, std::milli>(std::max(0.0, budget_ms)));
  const Cell& cell = impl_->cell();
  const TcpInfo& tcp = cell.tool.tcp(grasp.tool);
  MotionChecker checker(scratch, *cell.robot, impl_->bounds.joint_radius, o.resolution_m);
  const Budget budget(deadline, checker, o.max_state_checks, o.cancel);
  GraspPlan out;
  auto finish = [&](PlanStatus status, std::string message) {
    out.status = status;
    out.message = std::move(message);
    out.timings.total_ms = ms_between(t0, Clock::now());
    out.state_checks = checker.states();
    if (status != PlanStatus::kSolved) out.trajectory = Trajectory{};
    return out;
  };
  if (start.size() != cell.robot->dof() || !checker.valid(start)) {
    return finish(PlanStatus::kStartInCollision, "the start configuration collides or is outside the joint limits");
  }

  // 1. Approach and retreat per IK pair: they decide which pre-grasps are goals.
  struct Candidate {
    int pair = -1;
    std::vector<JointVector> approach, retreat;
  };
  std::vector<Candidate> candidates;
  int goal_collisions = 0, approach_failures = 0, retreat_failures = 0;
  CartesianResult last_approach = CartesianResult::kOk, last_retreat = CartesianResult::kOk;
  Pose base_from_lift_tcp = feasible.base_from_tcp;
  base_from_lift_tcp.translation().z() += o.lift_m;
  const Clock::time_point ta = Clock::now();
  for (size_t i = 0; i < feasible.pairs.size(); ++i) {
    if (budget.spent()) break;
    const JointVector& pre = feasible.pairs[i].first;
    if (!checker.valid(pre)) {
      ++goal_collisions;
      continue;
    }
    Candidate c;
    c.pair = static_cast<int>(i);
    last_approach = impl_->cartesian(feasible.base_from_pregrasp_tcp, feasible.base_from_tcp, pre, tcp, checker, o, budget,
                                     &c.approach);
    if (last_approach != CartesianResult::kOk) {
      ++approach_failures;
      continue;
    }
    last_retreat =
        impl_->cartesian(feasible.base_from_tcp, base_from_lift_tcp, c.approach.back(), tcp, checker, o, budget, &c.retreat);
    if (last_retreat != CartesianResult::kOk) {
      ++retreat_failures;
      continue;
    }
    candidates.push_back(std::move(c));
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
    if (retreat_failures > 0) {
      return finish(PlanStatus::kRetreatBlocked, fmt("%.0f IK pairs: retreat failed on each, last by ", retreat_failures) +
                                                     why(last_retreat));
    }
    if (approach_failures > 0) {
      return finish(PlanStatus::kApproachBlocked, fmt("%.0f IK pairs: approach failed on each, last by ", approach_failures) +
                                                      why(last_approach));
    }
    return finish(PlanStatus::kGoalInCollision, fmt("all %.0f pre-grasp configurations collide", goal_collisions));
  }

  // 2. The transfer: straight line first, then OMPL towards every goal at once.
  const Clock::time_point tp = Clock::now();
  std::vector<JointVector> transfer;
  int chosen = -1;
  if (o.direct_first) {
    for (size_t c = 0; c < candidates.size() && c < 3; ++c) {
      const JointVector& goal = candidates[c].approach.front();
      if (checker.motion(start, goal)) {
        transfer = {start, goal};
        chosen = static_cast<int>(c);
        out.direct = true;
        break;
      }
    }
  }
  if (chosen < 0) {
    std::vector<JointVector> goals;
    for (const Candidate& c : candidates) goals.push_back(c.approach.front());
    const planning_internal::OmplResult r =
        planning_internal::plan_with_ompl(checker, start, goals, o.planner, o.seed, o.simplify, budget);
    out.timings.simplify_ms = r.simplify_ms;
    switch (r.outcome) {
      case OmplOutcome::kExact: break;
      case OmplOutcome::kTimeout:
        out.timings.plan_ms = ms_between(tp, Clock::now());
        if (budget.cancelled()) return finish(PlanStatus::kCancelled, o.planner + ": cancelled");
        return finish(PlanStatus::kTimeout, o.planner + ": " + r.planner_status);
      case OmplOutcome::kInvalidStart:
        out.timings.plan_ms = ms_between(tp, Clock::now());
        return finish(PlanStatus::kStartInCollision, o.planner + ": " + r.planner_status);
      case OmplOutcome::kInvalidGoal:
        out.timings.plan_ms = ms_between(tp, Clock::now());
        return finish(PlanStatus::kGoalInCollision, o.planner + ": " + r.planner_status);
      case OmplOutcome::kNoPath:
        out.timings.plan_ms = ms_between(tp, Clock::now());
        return finish(PlanStatus::kNoPath, o.planner + ": " + r.planner_status);
    }
    transfer = r.path;
    double best = 1e300;
    for (size_t c = 0; c < candidates.size(); ++c) {
      const double d = (candidates[c].approach.front() - transfer.back()).cwiseAbs().maxCoeff();
      if (d < best) {
        best = d;
        chosen = static_cast<int>(c);
      }
    }
    if (best > 1e-9) return finish(PlanStatus::kInvalidTrajectory, "the planned path does not end at a goal");
  }
  out.timings.plan_ms = ms_between(tp, Clock::now()) - out.timings.simplify_ms;

  // 3. The whole trajectory, its time law, and the independent check.
  const Candidate& c = candidates[static_cast<size_t>(chosen)];
  out.pair_index = c.pair;
  Trajectory& tr = out.trajectory;
  for (const JointVector& q : transfer) append_waypoint(&tr, q, TrajectoryStage::kTransfer);
  for (const JointVector& q : c.approach) append_waypoint(&tr, q, TrajectoryStage::kApproach);
  for (const JointVector& q : c.retreat) append_waypoint(&tr, q, TrajectoryStage::kRetreat);
  time_parameterize(&tr, cell.max_velocity, cell.max_acceleration);
  if (o.tamper) o.tamper(&tr);
  const Clock::time_point tv = Clock::now();
  const TrajectoryCheck verdict = check(tr, start, scratch, o.resolution_m);
  out.timings.validate_ms = ms_between(tv, Clock::now());
  if (!verdict.ok) return finish(PlanStatus::kInvalidTrajectory, "independent check: " + verdict.problem);
  return finish(PlanStatus::kSolved, out.direct ? "direct transfer" : o.planner + " transfer");
}

TrajectoryCheck GraspPlanner::check(const Trajectory& tr, const JointVector& start, RobotScratch& scratch,
                                    double resolution_m) const {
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
  // Collisions, densely: per-body bounds at half the resolution.
  const auto& radius = impl_->bounds.radius;
  const double step = resolution_m / 2;
  if (scratch.in_collision(tr.waypoints[0], false)) return fail(0, "the start collides");
  ++v.configurations;
  for (size_t k = 0; k + 1 < n; ++k) {
    const JointVector& a = tr.waypoints[k];
    const JointVector dq = tr.waypoints[k + 1] - a;
    double sweep = 0;
    for (const auto& r : radius) {
      double d = 0;
      for (int i = 0; i < dq.size(); ++i) d += r[static_cast<size_t>(i)] * std::abs(dq[i]);
      sweep = std::max(sweep, d);
    }
    const int steps = std::max(1, static_cast<int>(std::ceil(sweep / step)));
    const bool touch = tr.segment_stage[k] != TrajectoryStage::kTransfer;
    for (int s = 1; s <= steps; ++s) {
      ++v.configurations;
      if (scratch.in_collision(a + dq * (static_cast<double>(s) / steps), touch)) {
        return fail(static_cast<int>(k), std::string(to_string(tr.segment_stage[k])) + " segment " + std::to_string(k) +
                                             " collides at " + fmt("%.3f of its length", static_cast<double>(s) / steps));
      }
    }
  }
  return v;
}

}  // namespace binpick
