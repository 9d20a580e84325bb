#include "planning/transfer_roadmap.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <random>
#include <unordered_map>
#include <utility>

#include "learning/random.h"
#include "planning/sweep_bounds.h"

namespace binpick {
namespace {

using learning_random::uniform01;
using planning_internal::Budget;
using planning_internal::MotionChecker;

// An edge's key in a query's verdicts: the two node indices, smaller first (start and
// goals have indices past the roadmap's).
std::uint64_t edge_key(int a, int b) {
  const auto lo = static_cast<std::uint64_t>(std::min(a, b)), hi = static_cast<std::uint64_t>(std::max(a, b));
  return (lo << 32) | hi;
}

}  // namespace

double TransferRoadmap::distance(const JointVector& a, const JointVector& b) const {
  return planning_internal::sweep_distance(radius_, a, b);
}

std::vector<int> TransferRoadmap::nearest(const JointVector& q, int k) const {
  std::vector<std::pair<double, int>> d;
  d.reserve(q_.size());
  for (size_t i = 0; i < q_.size(); ++i) d.emplace_back(distance(q, q_[i]), static_cast<int>(i));
  const size_t n = std::min(d.size(), static_cast<size_t>(std::max(k, 0)));
  std::partial_sort(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(n), d.end());
  std::vector<int> out;
  for (size_t i = 0; i < n; ++i) out.push_back(d[i].second);
  return out;
}

TransferRoadmap::TransferRoadmap(MotionChecker& checker, const Cell& cell, const std::vector<double>& joint_radius,
                                 const std::vector<JointVector>& anchors, const TransferRoadmapOptions& options)
    : radius_(joint_radius), attach_(std::max(1, options.attach)) {
  const KinematicChain& chain = *cell.robot;
  const int dof = chain.dof();
  std::mt19937_64 rng(options.seed);
  const auto keep = [&](const JointVector& q) {
    if (q.size() != dof || !checker.valid(q)) return false;
    if (std::find(q_.begin(), q_.end(), q) != q_.end()) return false;
    q_.push_back(q);
    return true;
  };
  for (const JointVector& q : anchors) keep(q);
  const size_t anchored = q_.size();
  // The flange over and in the bin, oriented as at the first anchor, turned about the
  // vertical and tilted.
  if (!anchors.empty() && cell.ik) {
    const Pose& bin = cell.bin.base_from_bin;
    double top = 0;  // the anchors' highest flange, in the bin frame
    for (const JointVector& q : anchors) {
      top = std::max(top, (bin.inverse() * cell.base_from_flange(q)).translation().z());
    }
    const Eigen::Matrix3d r0 = cell.base_from_flange(anchors.front()).rotation();
    const double hx = cell.bin.inner_size.x() / 2 + 0.15, hy = cell.bin.inner_size.y() / 2 + 0.15;
    const double max_tilt = options.tilt_deg * M_PI / 180.0;
    std::vector<JointVector> solutions;
    int kept = 0;
    for (int attempt = 0; kept < options.ik_nodes && attempt < 20 * options.ik_nodes; ++attempt) {
      const double x = (2 * uniform01(rng) - 1) * hx, y = (2 * uniform01(rng) - 1) * hy;
      const Eigen::Vector3d p_bin(x, y, uniform01(rng) * (top + 0.05));
      const double yaw = 2 * M_PI * uniform01(rng), tilt_dir = 2 * M_PI * uniform01(rng);
      const double tilt = max_tilt * uniform01(rng);
      const Eigen::Vector3d tilt_axis(std::cos(tilt_dir), std::sin(tilt_dir), 0);
      Pose target = Pose::Identity();
      target.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix() *
                        Eigen::AngleAxisd(tilt, tilt_axis).toRotationMatrix() * r0;
      target.translation() = bin * p_bin;
      if (cell.ik->solve(target, &solutions) == 0) continue;
      const auto pick = learning_random::uniform_index(rng, solutions.size());
      if (keep(solutions[static_cast<size_t>(pick)])) ++kept;
    }
  }
  // Uniform in the joint box of what is kept so far, widened, within the limits.
  if (!q_.empty()) {
    JointVector lo = q_.front(), hi = q_.front();
    for (const JointVector& q : q_) {
      lo = lo.cwiseMin(q);
      hi = hi.cwiseMax(q);
    }
    for (int i = 0; i < dof; ++i) {
      const JointInfo& j = chain.joints()[static_cast<size_t>(i)];
      lo[i] = std::max(lo[i] - options.joint_margin_rad, j.lower);
      hi[i] = std::min(hi[i] + options.joint_margin_rad, j.upper);
    }
    int kept = 0;
    for (int attempt = 0; kept < options.uniform_nodes && attempt < 20 * options.uniform_nodes; ++attempt) {
      JointVector q(dof);
      for (int i = 0; i < dof; ++i) q[i] = lo[i] + (hi[i] - lo[i]) * uniform01(rng);
      if (keep(q)) ++kept;
    }
  }
  // Each node's motions to its nearest (an anchor's to as many as a query joins), free
  // in the static world at the build's resolution, both ways.
  const double resolution = checker.resolution();
  checker.set_resolution(std::max(resolution, options.build_resolution_m));
  adjacent_.assign(q_.size(), {});
  for (size_t i = 0; i < q_.size(); ++i) {
    for (int j : nearest(q_[i], (i < anchored ? std::max(options.neighbours, attach_) : options.neighbours) + 1)) {
      if (static_cast<size_t>(j) == i) continue;
      auto& a = adjacent_[i];
      if (std::any_of(a.begin(), a.end(), [&](const std::pair<int, double>& e) { return e.first == j; })) continue;
      if (!checker.motion(q_[i], q_[static_cast<size_t>(j)])) continue;
      const double d = distance(q_[i], q_[static_cast<size_t>(j)]);
      a.emplace_back(j, d);
      adjacent_[static_cast<size_t>(j)].emplace_back(static_cast<int>(i), d);
      ++edges_;
    }
  }
  checker.set_resolution(resolution);
}

TransferRoadmap::Query TransferRoadmap::query(MotionChecker& checker, const JointVector& start,
                                              const std::vector<JointVector>& goals, const Budget& budget) const {
  Query out;
  if (q_.empty() || goals.empty()) return out;
  const int n = static_cast<int>(q_.size());
  const int s = n;  // start; goal g is n + 1 + g
  const auto config = [&](int v) -> const JointVector& {
    return v < n ? q_[static_cast<size_t>(v)] : v == s ? start : goals[static_cast<size_t>(v - n - 1)];
  };
  // The query's own edges: start to its nearest nodes, the goals' nearest nodes to them;
  // a start or goal that is a node (an anchor: a scan pose, the place) joins by that
  // node's edges, an anchor's to as many nearest, kept free of the fixtures at the build.
  std::vector<std::vector<std::pair<int, double>>> extra(static_cast<size_t>(n) + 1 + goals.size());
  const auto joins = [&](const JointVector& q) {
    std::vector<int> near = nearest(q, attach_);
    if (!near.empty() && q_[static_cast<size_t>(near.front())] == q) near.resize(1);
    return near;
  };
  for (int v : joins(start)) {
    extra[static_cast<size_t>(s)].emplace_back(v, distance(start, q_[static_cast<size_t>(v)]));
  }
  for (size_t g = 0; g < goals.size(); ++g) {
    const int goal = n + 1 + static_cast<int>(g);
    for (int v : joins(goals[g])) {
      extra[static_cast<size_t>(v)].emplace_back(goal, distance(goals[g], q_[static_cast<size_t>(v)]));
    }
  }
  std::unordered_map<std::uint64_t, bool> checked;  // motion -> free, in this world
  std::vector<char> node_blocked(static_cast<size_t>(n), 0);
  const auto heuristic = [&](int v) {
    double h = std::numeric_limits<double>::infinity();
    for (const JointVector& g : goals) h = std::min(h, distance(config(v), g));
    return h;
  };
  const size_t total = static_cast<size_t>(n) + 1 + goals.size();
  while (!budget.spent()) {
    // A*: the shortest way from start to any goal over motions not known blocked.
    ++out.searches;
    std::vector<double> cost(total, std::numeric_limits<double>::infinity());
    std::vector<int> parent(total, -1);
    std::vector<char> closed(total, 0);
    using Item = std::pair<double, int>;
    std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
    cost[static_cast<size_t>(s)] = 0;
    open.emplace(heuristic(s), s);
    int reached = -1;
    while (!open.empty()) {
      const int u = open.top().second;
      open.pop();
      if (closed[static_cast<size_t>(u)]) continue;
      closed[static_cast<size_t>(u)] = 1;
      if (u > n) {
        reached = u;
        break;
      }
      const auto relax = [&](int v, double d) {
        if (v < n && node_blocked[static_cast<size_t>(v)]) return;
        const auto it = checked.find(edge_key(u, v));
        if (it != checked.end() && !it->second) return;
        const double c = cost[static_cast<size_t>(u)] + d;
        if (c < cost[static_cast<size_t>(v)]) {
          cost[static_cast<size_t>(v)] = c;
          parent[static_cast<size_t>(v)] = u;
          open.emplace(c + (v > n ? 0 : heuristic(v)), v);
        }
      };
      if (u < n) {
        for (const auto& [v, d] : adjacent_[static_cast<size_t>(u)]) relax(v, d);
      }
      for (const auto& [v, d] : extra[static_cast<size_t>(u)]) relax(v, d);
    }
    if (reached < 0) return out;  // no way left in the roadmap
    std::vector<int> way;
    for (int v = reached; v >= 0; v = parent[static_cast<size_t>(v)]) way.push_back(v);
    std::reverse(way.begin(), way.end());
    // Its motions in order from start (each checks its end: every node on it is
    // checked before a motion from it).
    bool ok = true;
    for (size_t i = 0; ok && i + 1 < way.size(); ++i) {
      const std::uint64_t key = edge_key(way[i], way[i + 1]);
      auto it = checked.find(key);
      if (it == checked.end()) {
        if (budget.spent()) return out;
        ++out.motions_checked;
        it = checked.emplace(key, checker.motion(config(way[i]), config(way[i + 1]))).first;
        // Blocked at its end: every motion into that node is (not searched again).
        const int to = way[i + 1];
        if (!it->second && to < n && !checker.valid(config(to))) node_blocked[static_cast<size_t>(to)] = 1;
      }
      ok = it->second;
    }
    if (!ok) continue;
    for (int v : way) {
      if (out.path.empty() || out.path.back() != config(v)) out.path.push_back(config(v));  // start may be a node
    }
    out.goal = reached - n - 1;
    return out;
  }
  return out;
}

}  // namespace binpick
