#include "planning/leg_planning.h"

#include <algorithm>
#include <chrono>
#include <cstddef>
#include <utility>

namespace binpick::planning_internal {
namespace {

// `path` (its motions free) with each point going straight to the farthest later one
// it reaches; direct_known: the straight line from the first to the last is known
// blocked (not tried).
std::vector<JointVector> shortcut(MotionChecker& checker, const std::vector<JointVector>& path, bool direct_known) {
  std::vector<JointVector> out{path.front()};
  for (size_t at = 0; at + 1 < path.size();) {
    size_t to = at + 1;
    for (size_t j = path.size() - 1; j > at + 1; --j) {
      if (at == 0 && j + 1 == path.size() && direct_known) continue;
      if (checker.motion(path[at], path[j])) {
        to = j;
        break;
      }
    }
    out.push_back(path[to]);
    at = to;
  }
  return out;
}

// The joins of start to `ways` (each ends at a goal), shortest whole path first: the
// first whose motions are all free, shortcut greedily, in *path; *used: its index.
// direct_blocked[w]: start -> the end of ways[w] is known to be blocked (not tried again);
// *blocked: the waypoints start's motion to which is blocked, known and found.
bool along(const JointVector& start, const std::vector<const std::vector<JointVector>*>& ways, MotionChecker& checker,
           const Budget& budget, const std::vector<bool>& direct_blocked, std::vector<JointVector>* blocked,
           std::vector<JointVector>* path, size_t* used) {
  struct Join {
    size_t way, at;
    double length;  // start -> ways[way][at], then along it to its end
  };
  std::vector<Join> joins;
  std::vector<std::vector<int>> segment_free(ways.size());  // [way][i]: i -> i + 1 unknown (-1), blocked (0), free (1)
  std::vector<size_t> blocked_below(ways.size(), 0);        // a join before this index runs through a blocked motion
  for (size_t w = 0; w < ways.size(); ++w) {
    const std::vector<JointVector>& via = *ways[w];
    const size_t n = via.size();
    double rest = 0;  // length from waypoint i to the end, along via
    for (size_t i = n; i-- > 0;) {
      if (i + 1 < n) rest += (via[i + 1] - via[i]).norm();
      joins.push_back({w, i, (via[i] - start).norm() + rest});
    }
    segment_free[w].assign(n, -1);
  }
  std::stable_sort(joins.begin(), joins.end(), [](const Join& a, const Join& b) {
    return a.length != b.length ? a.length < b.length : (a.way != b.way ? a.way < b.way : a.at < b.at);
  });
  for (const Join& join : joins) {
    const std::vector<JointVector>& via = *ways[join.way];
    const size_t n = via.size(), i = join.at;
    std::vector<int>& free = segment_free[join.way];
    const bool direct_known = direct_blocked[join.way];
    if (i < blocked_below[join.way] || (direct_known && i + 1 == n)) continue;
    if (budget.spent()) return false;
    bool ok = true;  // via[i] itself is checked by the join's motion
    for (size_t j = i; ok && j + 1 < n; ++j) {
      if (free[j] < 0) free[j] = checker.motion(via[j], via[j + 1]) ? 1 : 0;
      ok = free[j] == 1;
      if (!ok) blocked_below[join.way] = std::max(blocked_below[join.way], j + 1);
    }
    if (!ok || std::find(blocked->begin(), blocked->end(), via[i]) != blocked->end()) continue;
    if (!checker.motion(start, via[i])) {
      blocked->push_back(via[i]);
      continue;
    }
    std::vector<JointVector> joined{start};
    joined.insert(joined.end(), via.begin() + static_cast<std::ptrdiff_t>(i), via.end());
    *path = shortcut(checker, joined, direct_known);
    *used = join.way;
    return true;
  }
  return false;
}

}  // namespace

LegResult plan_leg(MotionChecker& checker, const JointVector& start, const std::vector<JointVector>& goals,
                   const std::vector<const std::vector<JointVector>*>& ways, const std::string& planner,
                   std::uint64_t seed, bool simplify, bool direct_first, const Budget& budget,
                   const WayMaker& more_ways, const TransferRoadmap* roadmap, const LegTime& motion_time) {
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
  // The known ways that end at a goal, with their index and goal: the given ones, then
  // (only when none of those is joined) the made ones.
  std::vector<std::vector<JointVector>> made;
  std::vector<const std::vector<JointVector>*> to_goal;
  std::vector<bool> direct_blocked;
  std::vector<std::pair<int, int>> way_goal;  // [to_goal index]: (way index, goal index)
  std::vector<JointVector> blocked;           // waypoints the motion from start to which is blocked
  const auto consider = [&](const std::vector<JointVector>* way, int index) {
    if (way == nullptr || way->empty()) return;
    for (size_t c = 0; c < goals.size(); ++c) {
      if (way->back() != goals[c]) continue;
      to_goal.push_back(way);
      direct_blocked.push_back(direct_first && c < 3);
      way_goal.emplace_back(index, static_cast<int>(c));
      return;
    }
  };
  const auto joined = [&](size_t* used) {
    return !to_goal.empty() && along(start, to_goal, checker, budget, direct_blocked, &blocked, &out.path, used);
  };
  for (size_t w = 0; w < ways.size(); ++w) consider(ways[w], static_cast<int>(w));
  size_t used = 0;
  bool found = joined(&used);
  if (!found && more_ways && !budget.spent()) {
    made = more_ways();
    to_goal.clear();
    direct_blocked.clear();
    way_goal.clear();
    for (size_t w = 0; w < made.size(); ++w) consider(&made[w], static_cast<int>(ways.size() + w));
    found = joined(&used);
  }
  // out.path, found before the planner (along a known way, through the roadmap) and
  // ending at goals[goal]: simplified as the planner's paths are. Two waypoints are
  // the straight line (to a goal past the first three, whose lines were not tried),
  // and are said so.
  const auto found_before_the_planner = [&](int goal, const Budget& within) {
    if (simplify) {
      const auto t0 = std::chrono::steady_clock::now();
      out.path = simplify_with_ompl(checker, out.path, seed, within);
      out.simplify_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    }
    out.outcome = OmplOutcome::kExact;
    out.goal = goal;
    out.direct = out.path.size() == 2;
  };
  if (found) {
    found_before_the_planner(way_goal[used].second, budget);
    out.via = !out.direct;
    out.way = out.via ? way_goal[used].first : -1;
    // A way made for this leg starts or ends at its own start or goal; a given (kept) way
    // is the cell's, from elsewhere, and joining it can be a detour the roadmap avoids.
    if (!motion_time || way_goal[used].first >= static_cast<int>(ways.size())) return out;
  }
  // The roadmap's way, shortcut and simplified; when a given way was joined too, the one
  // of the two that takes less time (the given one on a tie), the roadmap then asked
  // within half of what is left of the budget, so that a way already found never leaves
  // the rest of the plan (its other legs, the independent check) short.
  const Budget asked = found ? budget.half_of_what_is_left() : budget;
  if (roadmap != nullptr && !asked.spent()) {
    const TransferRoadmap::Query q = roadmap->query(checker, start, goals, asked);
    if (!q.path.empty()) {
      const LegResult known = out;
      out = LegResult{};
      out.path = shortcut(checker, q.path, direct_first && q.goal < 3);
      found_before_the_planner(q.goal, asked);
      out.roadmap = !out.direct;
      const double simplify_ms = known.simplify_ms + out.simplify_ms;  // both ways'
      if (found && motion_time(known.path) <= motion_time(out.path)) out = known;
      out.simplify_ms = simplify_ms;
      return out;
    }
  }
  if (found) return out;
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
