// The OMPL side of the planner (all OMPL types stay in ompl_planning.cpp).
#pragma once

#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

#include "planning/motion_checker.h"

namespace binpick::planning_internal {

enum class OmplOutcome { kExact, kTimeout, kNoPath, kInvalidStart, kInvalidGoal };

struct OmplResult {
  OmplOutcome outcome = OmplOutcome::kNoPath;
  std::vector<JointVector> path;  // start ... one of the goals (exact solutions only)
  std::string planner_status;     // OMPL's PlannerStatus text
  std::string planner;            // the planner that ran
  double plan_ms = 0, simplify_ms = 0;
};

bool is_planner_name(const std::string& name);
std::vector<std::string> ompl_planner_names();

// Plans start -> any of `goals` (all valid) with the named planner and binpick's
// workspace-resolution motion validator, then shortcuts the path until no round
// improves it or the budget is spent. Re-seeds OMPL with `seed` under a process-wide
// mutex held for the whole call.
OmplResult plan_with_ompl(MotionChecker& checker, const JointVector& start, const std::vector<JointVector>& goals,
                          const std::string& planner, std::uint64_t seed, bool simplify, const Budget& budget);

// `path` (a free one, start to goal) shortcut as plan_with_ompl shortcuts its own,
// seeded with `seed`, within `budget`.
std::vector<JointVector> simplify_with_ompl(MotionChecker& checker, const std::vector<JointVector>& path,
                                            std::uint64_t seed, const Budget& budget);

// The out-of-the-box baseline: SimpleSetup with its automatic planner choice, OMPL's
// default motion validator (DiscreteMotionValidator at 1% of the extent) on the same
// state validity, and SimpleSetup::simplifySolution within the remaining budget. For a
// joint space (which has a default projection) and a goal of states SimpleSetup chooses
// LBKPIECE1. `planner` names one of ompl_planner_names() to use instead, with OMPL's
// defaults for it and for everything else (empty: SimpleSetup's choice).
OmplResult plan_ompl_default(MotionChecker& checker, const JointVector& start, const std::vector<JointVector>& goals,
                             std::uint64_t seed, const Budget& budget, const std::string& planner = "");

}  // namespace binpick::planning_internal
