#include "planning/leg_planning.h"

#include <algorithm>
#include <cstddef>
#include <numeric>

namespace binpick::planning_internal {
namespace {

// direct_blocked: start -> via.back() is known to be blocked (not tried again).
bool along(const JointVector& start, const std::vector<JointVector>& via, MotionChecker& checker, const Budget& budget,
           bool direct_blocked, std::vector<JointVector>* path) {
  const size_t n = via.size();
  std::vector<double> rest(n, 0.0);  // length from waypoint i to the end, along via
  for (size_t i = n - 1; i-- > 0;) rest[i] = rest[i + 1] + (via[i + 1] - via[i]).norm();
  std::vector<size_t> order(n);
  std::iota(order.begin(), order.end(), size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    return (via[a] - start).norm() + rest[a] < (via[b] - start).norm() + rest[b];
  });
  std::vector<int> segment_free(n, -1);  // via[i] -> via[i + 1]: unknown (-1), blocked (0), free (1)
  size_t blocked_below = 0;              // a join before this index runs through a blocked motion
  for (const size_t i : order) {
    if (i < blocked_below || (direct_blocked && i + 1 == n)) continue;
    if (budget.spent()) return false;
    bool ok = true;  // via[i] itself is checked by the join's motion
    for (size_t j = i; ok && j + 1 < n; ++j) {
      if (segment_free[j] < 0) segment_free[j] = checker.motion(via[j], via[j + 1]) ? 1 : 0;
      ok = segment_free[j] == 1;
      if (!ok) blocked_below = std::max(blocked_below, j + 1);
    }
    if (!ok || !checker.motion(start, via[i])) continue;
    std::vector<JointVector> joined{start};
    joined.insert(joined.end(), via.begin() + static_cast<std::ptrdiff_t>(i), via.end());
    path->assign(1, start);
    for (size_t at = 0; at + 1 < joined.size();) {
      size_t to = at + 1;
      for (size_t j = joined.size() - 1; j > at + 1; --j) {
        if (at == 0 && j + 1 == joined.size() && direct_blocked) continue;
        if (checker.motion(joined[at], joined[j])) {
          to = j;
          break;
        }
      }
      path->push_back(joined[to]);
      at = to;
    }
    return true;
  }
  return false;
}

}  // namespace

LegResult plan_leg(MotionChecker& checker, const JointVector& start, const std::vector<JointVector>& goals,
                   const std::vector<JointVector>* via, const std::string& planner, std::uint64_t seed, bool simplify,
                   bool direct_first, const Budget& budget) {
  LegResult out;
  if (direct_first) {
    for (size_t c = 0; c < goals.size() && c < 3; ++c) {
      if (checker.motion(start, goals[c])) {
        out.outcome = OmplOutcome::kExact;
        out.path = {start, goals[c]};
        out.goal = static_cast<int>(c);
        out.direct = true;
        return out;
      }
    }
  }
  if (via != nullptr && goals.size() == 1 && !via->empty() && via->back() == goals[0] &&
      along(start, *via, checker, budget, direct_first, &out.path)) {
    out.outcome = OmplOutcome::kExact;
    out.goal = 0;
    out.via = true;
    return out;
  }
  OmplResult r = plan_with_ompl(checker, start, goals, planner, seed, simplify, budget);
  out.outcome = r.outcome;
  out.planner_status = std::move(r.planner_status);
  out.simplify_ms = r.simplify_ms;
  if (r.outcome != OmplOutcome::kExact) return out;
  out.path = std::move(r.path);
  double best = 1e300;
  for (size_t c = 0; c < goals.size(); ++c) {
    const double d = (goals[c] - out.path.back()).cwiseAbs().maxCoeff();
    if (d < best) {
      best = d;
      out.goal = static_cast<int>(c);
    }
  }
  if (best > 1e-9) out.goal = -1;  // not at a goal: the caller's error
  return out;
}

}  // namespace binpick::planning_internal
