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
    : radius_(joint_radius),
      attach_(std::max(1, options.attach)),
      enhance_nodes_(std::max(0, options.enhance_nodes)),
      enhance_rounds_(std::max(0, options.enhance_rounds)),
      enhance_joins_(std::max(1, options.enhance_joins)),
      enhance_sweep_m_(options.enhance_sweep_m),
      enhance_seed_(options.seed) {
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
  const int s = n;  // start; goal g is n + 1 + g; the query's own nodes (enhance) follow
  const int g0 = n + 1, g1 = n + 1 + static_cast<int>(goals.size());
  std::vector<JointVector> added;  // the query's own nodes, index g1 + i
  const auto config = [&](int v) -> const JointVector& {
    return v < n ? q_[static_cast<size_t>(v)] : v == s ? start : v < g1 ? goals[static_cast<size_t>(v - g0)]
                                                                       : added[static_cast<size_t>(v - g1)];
  };
  const auto is_goal = [&](int v) { return v >= g0 && v < g1; };
  // The query's own edges: start to its nearest nodes, the goals' nearest nodes to them;
  // a start or goal that is a node (an anchor: a scan pose, the place) joins by that
  // node's edges, an anchor's to as many nearest, kept free of the fixtures at the build.
  std::vector<std::vector<std::pair<int, double>>> extra(static_cast<size_t>(g1));
  const auto joins = [&](const JointVector& q, int k) {
    std::vector<int> near = nearest(q, k);
    if (!near.empty() && q_[static_cast<size_t>(near.front())] == q) near.resize(1);
    return near;
  };
  const auto join_start = [&](int from, int k) {
    for (int v : joins(config(from), k)) extra[static_cast<size_t>(from)].emplace_back(v, distance(config(from), config(v)));
  };
  const auto join_goal = [&](int to, int k) {
    for (int v : joins(config(to), k)) {
      extra[static_cast<size_t>(v)].emplace_back(to, distance(config(v), config(to)));
    }
  };
  join_start(s, attach_);
  for (int g = g0; g < g1; ++g) join_goal(g, attach_);
  std::unordered_map<std::uint64_t, bool> checked;  // motion -> free, in this world
  const auto known_blocked = [&](int a, int b) {
    const auto it = checked.find(edge_key(a, b));
    return it != checked.end() && !it->second;
  };
  std::vector<char> node_blocked(static_cast<size_t>(g1), 0);
  const auto heuristic = [&](int v) {
    double h = std::numeric_limits<double>::infinity();
    for (const JointVector& g : goals) h = std::min(h, distance(config(v), g));
    return h;
  };
  // Node enhancement (Lazy PRM's): when no way is left, nodes drawn about the end that is
  // cut off (seeded, each joint moved so that the sweep is about enhance_sweep_m, twice
  // that in each later round) join it and their nearest nodes, and the search goes on.
  std::mt19937_64 rng(enhance_seed_);
  std::normal_distribution<double> normal(0.0, 1.0);
  const auto enhance = [&](int end, int round) {
    const JointVector& e = config(end);
    const double sweep = std::ldexp(enhance_sweep_m_, round);
    for (int k = 0; k < enhance_nodes_; ++k) {
      JointVector q = e;
      for (Eigen::Index i = 0; i < q.size(); ++i) {
        q[i] += normal(rng) * sweep / (static_cast<double>(q.size()) * std::max(1e-6, radius_[static_cast<size_t>(i)]));
      }
      if (!checker.chain().within_limits(q)) continue;
      const int v = g1 + static_cast<int>(added.size());
      added.push_back(q);
      extra.emplace_back();
      node_blocked.push_back(0);
      if (end == s) {
        extra[static_cast<size_t>(s)].emplace_back(v, distance(e, q));
        join_start(v, enhance_joins_);
      } else {
        extra[static_cast<size_t>(v)].emplace_back(end, distance(q, e));
        join_goal(v, enhance_joins_);
      }
    }
  };
  int rounds = 0;
  // Enhancing is a search beyond the roadmap: it runs within half of what was left when
  // the roadmap's own ways ran out, so that the planner after it keeps the other half.
  Budget within = budget;
  while (!within.spent()) {
    // A*: the shortest way from start to any goal over motions not known blocked.
    ++out.searches;
    const size_t total = extra.size();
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
      if (is_goal(u)) {
        reached = u;
        break;
      }
      const auto relax = [&](int v, double d) {
        if (node_blocked[static_cast<size_t>(v)] || known_blocked(u, v)) return;
        const double c = cost[static_cast<size_t>(u)] + d;
        if (c < cost[static_cast<size_t>(v)]) {
          cost[static_cast<size_t>(v)] = c;
          parent[static_cast<size_t>(v)] = u;
          open.emplace(c + (is_goal(v) ? 0 : heuristic(v)), v);
        }
      };
      if (u < n) {
        for (const auto& [v, d] : adjacent_[static_cast<size_t>(u)]) relax(v, d);
      }
      for (const auto& [v, d] : extra[static_cast<size_t>(u)]) relax(v, d);
    }
    if (reached < 0) {
      // No way left in the roadmap. The last search reached everything start can reach:
      // start is cut off when that is under half of the roadmap, else the goals are.
      const long reachable = std::count(closed.begin(), closed.begin() + n, char{1});
      if (rounds == enhance_rounds_ || enhance_nodes_ == 0) return out;
      if (rounds == 0) within = budget.half_of_what_is_left();
      if (2 * reachable < n) {
        enhance(s, rounds);
      } else {
        for (int g = g0; g < g1; ++g) enhance(g, rounds);
      }
      ++rounds;
      continue;
    }
    std::vector<int> way;
    for (int v = reached; v >= 0; v = parent[static_cast<size_t>(v)]) way.push_back(v);
    std::reverse(way.begin(), way.end());
    // Its motions, the query's own first: they were never checked, where the roadmap's
    // were free in the static world. Those at the goal's end from the goal back, then the
    // rest in order from start. Each motion is checked from an end already checked
    // (start, a goal, a node a checked motion ended at), so that every node on the way
    // is checked before a motion from it. The order changes only what a blocked way
    // costs: the way returned is the shortest over the free motions whatever the order.
    std::vector<std::pair<int, int>> order;
    size_t back = way.size() - 1;
    for (; back > 0 && (way[back] >= n || way[back - 1] >= n); --back) order.emplace_back(way[back], way[back - 1]);
    for (size_t i = 0; i < back; ++i) order.emplace_back(way[i], way[i + 1]);
    bool ok = true;
    for (size_t k = 0; ok && k < order.size(); ++k) {
      const auto [from, to] = order[k];
      const std::uint64_t key = edge_key(from, to);
      auto it = checked.find(key);
      if (it == checked.end()) {
        if (within.spent()) return out;
        ++out.motions_checked;
        it = checked.emplace(key, checker.motion(config(from), config(to))).first;
        // Blocked at its end: every motion into that node is (not searched again).
        if (!it->second && !is_goal(to) && to != s && !checker.valid(config(to))) node_blocked[static_cast<size_t>(to)] = 1;
      }
      ok = it->second;
    }
    if (!ok) continue;
    for (int v : way) {
      if (out.path.empty() || out.path.back() != config(v)) out.path.push_back(config(v));  // start may be a node
    }
    out.goal = reached - g0;
    return out;
  }
  return out;
}

}  // namespace binpick
