#include "binpick/grasping/grasp_filter.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>

#include "binpick/core/error.h"

namespace binpick {
namespace {

using Clock = std::chrono::steady_clock;

double us_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::micro>(Clock::now() - t0).count();
}

double max_abs_diff(const JointVector& a, const JointVector& b) { return (a - b).cwiseAbs().maxCoeff(); }

// The TCP of grasp g of `db`; InputError when the cell's tool has none of that name.
const TcpInfo& tcp_of(const Cell& cell, const GraspDatabase& db, const Grasp& g) {
  const TcpInfo* tcp = cell.tool.find_tcp(g.tool);
  if (tcp == nullptr) throw InputError(db.object, "grasp " + g.id, "tool '" + g.tool + "' is not on the cell's tool");
  return *tcp;
}

// Reused between the variants of a filter call.
struct VariantBuffers {
  std::vector<JointVector> grasp_ik, pre_ik;
  std::vector<std::pair<JointVector, JointVector>> pairs;
};

// Steps 2-4 for variant v of `variants` of grasp g (database index gi) at base_from_tcp;
// true with *out filled when it passes, else *reached is raised to the stage it got to.
bool check_variant(const Cell& cell, const GraspFilterOptions& options, const Grasp& g, int gi, int v, int variants,
                   const Pose& base_from_tcp, double down, const TcpInfo& tcp, RobotScratch& scratch,
                   VariantBuffers& b, GraspFilterTimings* timings, GraspRejection* reached, FeasibleGrasp* out) {
  const IkSolver& ik = *cell.ik;
  const double angle = 2.0 * M_PI * v / variants;
  const Pose tcp_pose = variant_pose(base_from_tcp, g, angle);
  const Pose pre_pose = pregrasp_pose(tcp_pose, g);
  // How far a variant got: later stages are better reasons to report.
  auto note = [reached](GraspRejection r) {
    if (*reached == GraspRejection::kNone || static_cast<int>(r) > static_cast<int>(*reached)) *reached = r;
  };
  auto t0 = Clock::now();
  const int ng = ik.solve(cell.flange_target(tcp_pose, tcp), &b.grasp_ik);
  const int np = ng > 0 ? ik.solve(cell.flange_target(pre_pose, tcp), &b.pre_ik) : 0;
  std::vector<std::pair<JointVector, JointVector>>& pairs = b.pairs;
  pairs.clear();
  if (ng > 0 && np > 0) {
    for (const JointVector& qp : b.pre_ik) {
      int best_g = -1;
      double best_d = options.max_branch_jump_rad;
      for (size_t k = 0; k < b.grasp_ik.size(); ++k) {
        const double d = max_abs_diff(qp, b.grasp_ik[k]);
        if (d <= best_d) {
          best_d = d;
          best_g = static_cast<int>(k);
        }
      }
      if (best_g >= 0) pairs.emplace_back(qp, b.grasp_ik[static_cast<size_t>(best_g)]);
    }
    if (options.reference.size() == cell.robot->dof()) {
      const JointVector& ref = options.reference;
      std::stable_sort(pairs.begin(), pairs.end(), [&ref](const auto& a, const auto& c) {
        return (a.first - ref).squaredNorm() < (c.first - ref).squaredNorm();
      });
    }
  }
  timings->ik_us += us_since(t0);
  if (ng == 0 || np == 0) {
    note(GraspRejection::kNoIk);
    return false;
  }
  if (pairs.empty()) {
    note(GraspRejection::kBranchSwitch);
    return false;
  }
  t0 = Clock::now();
  const bool tool_pre = scratch.tool_in_collision(cell.flange_target(pre_pose, tcp), false);
  const bool tool_grasp = !tool_pre && scratch.tool_in_collision(cell.flange_target(tcp_pose, tcp), true);
  timings->tool_us += us_since(t0);
  if (tool_pre) {
    note(GraspRejection::kPregraspToolCollision);
    return false;
  }
  if (tool_grasp) {
    note(GraspRejection::kToolCollision);
    return false;
  }
  t0 = Clock::now();
  for (size_t k = 0; k < pairs.size(); ++k) {
    if (scratch.in_collision(pairs[k].first, false)) continue;
    if (scratch.in_collision(pairs[k].second, true)) continue;
    out->grasp_index = gi;
    out->variant = v;
    out->variant_angle_rad = angle;
    out->approach_angle_deg = std::acos(std::clamp(down, -1.0, 1.0)) * 180.0 / M_PI;
    out->base_from_tcp = tcp_pose;
    out->base_from_pregrasp_tcp = pre_pose;
    out->q_pregrasp = pairs[k].first;
    out->q_grasp = pairs[k].second;
    std::rotate(pairs.begin(), pairs.begin() + static_cast<long>(k), pairs.begin() + static_cast<long>(k) + 1);
    out->pairs = pairs;
    timings->arm_us += us_since(t0);
    return true;
  }
  timings->arm_us += us_since(t0);
  note(GraspRejection::kArmCollision);
  return false;
}

}  // namespace

const char* to_string(GraspRejection r) {
  switch (r) {
    case GraspRejection::kNone: return "none";
    case GraspRejection::kNotFromAbove: return "not_from_above";
    case GraspRejection::kNoIk: return "no_ik";
    case GraspRejection::kBranchSwitch: return "branch_switch";
    case GraspRejection::kToolCollision: return "tool_collision";
    case GraspRejection::kPregraspToolCollision: return "pregrasp_tool_collision";
    case GraspRejection::kArmCollision: return "arm_collision";
  }
  return "unknown";
}

const char* to_string(GraspFilterStatus s) {
  switch (s) {
    case GraspFilterStatus::kOk: return "ok";
    case GraspFilterStatus::kNoneFeasible: return "none_feasible";
    case GraspFilterStatus::kInvalidPose: return "invalid_pose";
  }
  return "unknown";
}

void GraspFilterOptions::validate() const {
  if (!(cone_deg >= 0 && cone_deg <= 90)) throw InputError("grasp filter options", "cone_deg", "must be in [0, 90]");
  if (!(max_branch_jump_rad > 0 && max_branch_jump_rad <= M_PI)) {
    throw InputError("grasp filter options", "max_branch_jump_rad", "must be in (0, pi]");
  }
}

Eigen::Vector3d approach_in_base(const Pose& base_from_tcp, const Grasp& grasp) {
  return base_from_tcp.linear() * grasp.approach_in_tcp;
}

bool from_above(const Pose& base_from_tcp, const Grasp& grasp, double cone_deg) {
  return -approach_in_base(base_from_tcp, grasp).z() >= std::cos(cone_deg * M_PI / 180.0);
}

Pose pregrasp_pose(const Pose& base_from_tcp, const Grasp& grasp) {
  Pose p = base_from_tcp;
  p.translation() -= approach_in_base(base_from_tcp, grasp) * grasp.pregrasp_distance;
  return p;
}

Pose variant_pose(const Pose& base_from_tcp, const Grasp& grasp, double angle_rad) {
  if (angle_rad == 0) return base_from_tcp;
  Pose p = base_from_tcp;
  p.linear() = base_from_tcp.linear() * Eigen::AngleAxisd(angle_rad, grasp.approach_in_tcp).toRotationMatrix();
  return p;
}

CollisionWorld make_pick_world(const CollisionWorld& world, const ObjectModel& object, const Pose& base_from_object,
                               double padding) {
  return world.with_target_map(world.map().without_object(*object.mesh, base_from_object, padding));
}

std::string pose_problem(const BinGeometry& bin, const Pose& base_from_object) {
  if (!base_from_object.matrix().allFinite()) return "pose estimate is not finite";
  const Eigen::Vector3d in_bin = bin.base_from_bin.inverse() * base_from_object.translation();
  const Eigen::Vector3d half = bin.inner_size / 2;
  const double margin = 0.02;  // a part's size
  if (in_bin.z() < -margin) return "pose estimate lies " + std::to_string(-in_bin.z()) + " m below the bin floor";
  if (std::abs(in_bin.x()) > half.x() + margin || std::abs(in_bin.y()) > half.y() + margin ||
      in_bin.z() > bin.inner_size.z() + 0.5) {
    return "pose estimate lies outside the bin";
  }
  return {};
}

GraspFilter::GraspFilter(const RobotBodies& robot, GraspFilterOptions options)
    : robot_(&robot), options_(std::move(options)) {
  options_.validate();
}

GraspFilterResult GraspFilter::filter(const ObjectModel& object, const Pose& base_from_object,
                                      RobotScratch& scratch) const {
  const auto t_start = Clock::now();
  GraspFilterResult result;
  const Cell& cell = robot_->cell();
  result.message = pose_problem(cell.bin, base_from_object);
  if (!result.message.empty()) {
    result.status = GraspFilterStatus::kInvalidPose;
    return result;
  }

  const GraspDatabase& db = object.grasps;
  std::vector<int> order(db.grasps.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return db.grasps[static_cast<size_t>(a)].priority < db.grasps[static_cast<size_t>(b)].priority; });

  VariantBuffers buffers;
  for (const int gi : order) {
    const Grasp& g = db.grasps[static_cast<size_t>(gi)];
    auto t0 = Clock::now();
    const Pose base_from_tcp = base_from_object * g.object_from_tcp;
    const Eigen::Vector3d approach = approach_in_base(base_from_tcp, g);
    const double down = -approach.z();  // cosine of the angle to straight down
    const bool above = from_above(base_from_tcp, g, options_.cone_deg);
    result.timings.from_above_us += us_since(t0);
    if (!above) {
      result.rejected.push_back({gi, GraspRejection::kNotFromAbove});
      continue;
    }
    const TcpInfo* tcp = &tcp_of(cell, db, g);
    const int variants = options_.try_variants ? std::max(1, tcp->variants) : 1;
    GraspRejection best = GraspRejection::kNone;
    bool found = false;
    for (int v = 0; v < variants && !found; ++v) {
      FeasibleGrasp f;
      found = check_variant(cell, options_, g, gi, v, variants, base_from_tcp, down, *tcp, scratch, buffers,
                            &result.timings, &best, &f);
      if (found) result.feasible.push_back(std::move(f));
    }
    if (!found) result.rejected.push_back({gi, best});
  }
  for (const RejectedGrasp& r : result.rejected) ++result.reason_counts[static_cast<size_t>(r.reason)];
  result.status = result.feasible.empty() ? GraspFilterStatus::kNoneFeasible : GraspFilterStatus::kOk;
  if (result.feasible.empty()) result.message = "no grasp of " + object.name + " is feasible at this pose";
  result.timings.total_us = us_since(t_start);
  return result;
}

std::vector<FeasibleGrasp> GraspFilter::other_variants(const ObjectModel& object, const Pose& base_from_object,
                                                       const FeasibleGrasp& found, RobotScratch& scratch) const {
  std::vector<FeasibleGrasp> out;
  const GraspDatabase& db = object.grasps;
  if (found.grasp_index < 0 || static_cast<size_t>(found.grasp_index) >= db.grasps.size()) {
    throw InputError(db.object, "grasp index", std::to_string(found.grasp_index) + " is out of range");
  }
  const Grasp& g = db.grasps[static_cast<size_t>(found.grasp_index)];
  const Cell& cell = robot_->cell();
  const TcpInfo* tcp = &tcp_of(cell, db, g);
  const int variants = options_.try_variants ? std::max(1, tcp->variants) : 1;
  const Pose base_from_tcp = base_from_object * g.object_from_tcp;
  const double down = -approach_in_base(base_from_tcp, g).z();
  VariantBuffers buffers;
  GraspFilterTimings timings;
  GraspRejection reached = GraspRejection::kNone;
  // The turns before found.variant failed in filter() (it stops at the first that passes).
  for (int v = found.variant + 1; v < variants; ++v) {
    FeasibleGrasp f;
    if (check_variant(cell, options_, g, found.grasp_index, v, variants, base_from_tcp, down, *tcp, scratch, buffers,
                      &timings, &reached, &f)) {
      out.push_back(std::move(f));
    }
  }
  return out;
}

}  // namespace binpick
