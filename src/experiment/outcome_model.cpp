#include "binpick/experiment/outcome_model.h"

#include <algorithm>
#include <cmath>
#include <Eigen/Eigenvalues>
#include <functional>

#include "binpick/sim/part_shapes.h"
#include "experiment/box_queries.h"

namespace binpick {
namespace {

using box_queries::inside_any;
using box_queries::prepare;
using box_queries::ray_boxes;

// Corners of a shape's box (a mesh: its vertices) in the shape's frame: the shape lies in
// their convex hull.
void hull_points(const Shape& shape, std::vector<Eigen::Vector3d>* points) {
  points->clear();
  Eigen::Vector3d half = Eigen::Vector3d::Zero();
  if (const auto* b = std::get_if<Box>(&shape)) {
    half = b->size / 2;
  } else if (const auto* c = std::get_if<Cylinder>(&shape)) {
    half = Eigen::Vector3d(c->radius, c->radius, c->length / 2);
  } else if (const auto* k = std::get_if<Capsule>(&shape)) {
    half = Eigen::Vector3d(k->radius, k->radius, k->length / 2 + k->radius);
  } else if (const auto* sp = std::get_if<Sphere>(&shape)) {
    half = Eigen::Vector3d::Constant(sp->radius);
  } else {
    const auto& m = std::get<Mesh>(shape);
    if (m.mesh) *points = m.mesh->vertices;
    return;
  }
  for (int k = 0; k < 8; ++k) {
    points->emplace_back((k & 1) ? half.x() : -half.x(), (k & 2) ? half.y() : -half.y(), (k & 4) ? half.z() : -half.z());
  }
}

// The robot's shapes (base frame) at the configurations checked on one segment,
// a + (b - a) * k / steps for k = first..steps, and the coarse-to-fine search for the
// first of them that overlaps a part.
//
// Coarse test of a run of samples: every shape at the run's middle sample, grown by
// the furthest any point of the shape moves between the middle and another sample of
// the run (plus a millimetre for rounding). A rigid motion moves points by an affine
// map, so the largest displacement over the shape's convex hull is that of a hull
// point: the grown shape contains the shape at every sample of the run. No part in
// the grown shapes: none at any sample of the run. Otherwise the run is halved, down to
// single samples checked exactly as the dense check does, in order, so the first hit
// is the one the dense check finds.
class MotionSamples {
 public:
  void place(const RobotBodies& robot, const JointVector& a, const JointVector& b, int first, int steps) {
    if (local_points_.empty()) {
      for (size_t bi = 1; bi < robot.bodies().size(); ++bi) {  // body 0 is the fixed base
        for (const PlacedShape& sh : robot.bodies().body(bi).shapes) {
          shape_body_.push_back(bi);
          local_points_.emplace_back();
          hull_points(sh.shape, &local_points_.back());
          templates_.push_back(sh);
        }
      }
    }
    const int n = steps - first + 1;
    shapes_.resize(static_cast<size_t>(n));
    for (int k = 0; k < n; ++k) {
      robot.body_poses(a + (b - a) * (double(first + k) / steps), &poses_);
      std::vector<PlacedShape>& at = shapes_[static_cast<size_t>(k)];
      at.resize(templates_.size());
      for (size_t j = 0; j < templates_.size(); ++j) {
        at[j].name = templates_[j].name;
        at[j].shape = templates_[j].shape;
        at[j].parent_from_shape = poses_[shape_body_[j]] * templates_[j].parent_from_shape;
      }
    }
  }

  // The first part (id >= 0, not `ignore`) hit by a sample in [k0, k1], or -1.
  int first_hit(const PileSimulator& pile, int ignore, int k0, int k1) {
    if (k0 == k1) return exact(pile, ignore, k0);
    const int m = (k0 + k1) / 2;
    if (run_is_clear(pile, ignore, k0, k1, m)) return -1;
    const int left = first_hit(pile, ignore, k0, m);
    return left >= 0 ? left : first_hit(pile, ignore, m + 1, k1);
  }

 private:
  int exact(const PileSimulator& pile, int ignore, int k) const {
    for (int id : pile.parts_overlapping(shapes_[static_cast<size_t>(k)], 0.0, ignore)) {
      if (id >= 0) return id;
    }
    return -1;
  }

  bool run_is_clear(const PileSimulator& pile, int ignore, int k0, int k1, int m) {
    const std::vector<PlacedShape>& mid = shapes_[static_cast<size_t>(m)];
    for (size_t j = 0; j < mid.size(); ++j) {
      double grow = 0;
      for (int k = k0; k <= k1; ++k) {
        if (k == m) continue;
        const Pose& p = shapes_[static_cast<size_t>(k)][j].parent_from_shape;
        for (const Eigen::Vector3d& c : local_points_[j]) grow = std::max(grow, (p * c - mid[j].parent_from_shape * c).norm());
      }
      one_.assign(1, mid[j]);
      for (int id : pile.parts_overlapping(one_, grow + kCoarseSlack, ignore)) {
        if (id >= 0) return false;
      }
    }
    return true;
  }

  static constexpr double kCoarseSlack = 0.001;
  std::vector<size_t> shape_body_;
  std::vector<std::vector<Eigen::Vector3d>> local_points_;
  std::vector<PlacedShape> templates_;
  std::vector<Pose> poses_;
  std::vector<std::vector<PlacedShape>> shapes_;
  std::vector<PlacedShape> one_;
};

}  // namespace

OutcomeModel::OutcomeModel(const Cell& cell, const RobotBodies& robot, const ObjectModel& object, OutcomeOptions options)
    : cell_(&cell), robot_(&robot), object_(&object), options_(std::move(options)) {
  HoldOptions hold = options_.hold;
  hold.seed = options_.seed;
  hold.seal_depth_tolerance = options_.seal_depth_tolerance;  // one bellows tolerance for both checks
  holds_ = compute_grasp_holds(cell, object, hold);
  for (size_t i = 0; i < holds_.size(); ++i) hold_index_.emplace(holds_[i].grasp_id, i);
}

const GraspHold* OutcomeModel::hold(const std::string& grasp_id) const {
  const auto it = hold_index_.find(grasp_id);
  return it == hold_index_.end() ? nullptr : &holds_[it->second];
}

double OutcomeModel::slip_probability(const Grasp& grasp) const {
  const GraspHold* h = hold(grasp.id);
  return h == nullptr ? 1.0 : h->failure_probability;
}

OutcomeDecision OutcomeModel::check_grasp_geometry(const Pose& base_from_tcp, const TcpInfo& tcp,
                                                   const SimPart& target) const {
  const std::vector<box_queries::PreparedBox> boxes =
      prepare(part_collision_boxes(*target.model), target.base_from_object);
  if (tcp.type == GripperType::Parallel) {
    // The jaws at full opening must not land on the part.
    for (const PlacedShape& s : tcp.collision) {
      if (s.name.find("_jaw_") == std::string::npos) continue;
      const Eigen::Vector3d half = std::get<Box>(s.shape).size / 2;
      for (int i = 0; i <= 4; ++i) {
        for (int j = 0; j <= 4; ++j) {
          for (int k = 0; k <= 8; ++k) {
            const Eigen::Vector3d local(half.x() * (i / 2.0 - 1), half.y() * (j / 2.0 - 1), half.z() * (k / 4.0 - 1));
            if (inside_any(boxes, base_from_tcp * (s.parent_from_shape * local))) {
              return {false, FailureReason::JawOnPart, "jaw " + s.name + " lands on the part"};
            }
          }
        }
      }
    }
    // The closing region between the jaws: material across the closing axis (x) per row
    // of the jaw width (y) and length (z).
    const int nx = 41, ny = 9, nz = 9;
    double widest = 0;
    int rows_with_material = 0;
    for (int j = 0; j < ny; ++j) {
      bool row_has = false;
      for (int k = 0; k < nz; ++k) {
        const double y = tcp.jaw_width * (j / double(ny - 1) - 0.5);
        const double z = tcp.jaw_tip_depth - tcp.jaw_length * (k / double(nz - 1)) * 0.5;
        double lo = 1e9, hi = -1e9;
        for (int i = 0; i < nx; ++i) {
          const double x = tcp.max_opening * (i / double(nx - 1) - 0.5);
          if (inside_any(boxes, base_from_tcp * Eigen::Vector3d(x, y, z))) {
            lo = std::min(lo, x);
            hi = std::max(hi, x);
          }
        }
        if (hi >= lo) {
          widest = std::max(widest, hi - lo + tcp.max_opening / (nx - 1));
          row_has = true;
        }
      }
      rows_with_material += row_has ? 1 : 0;
    }
    if (rows_with_material == 0) return {false, FailureReason::ObjectMissed, "no material between the jaws"};
    const double closed_gap = tcp.max_opening - tcp.stroke;
    if (widest < closed_gap) {
      return {false, FailureReason::ObjectMissed, "material between the jaws is thinner than the closed gap"};
    }
    if (rows_with_material < options_.min_jaw_contact * ny) {
      return {false, FailureReason::ObjectSlipped, "the jaws meet material over too little of their width"};
    }
    return {true, FailureReason::None, ""};
  }
  // Suction: every rim point and the centre must find the part just ahead of the lip.
  const Eigen::Vector3d axis = base_from_tcp.linear().col(2);
  const double r = tcp.cup_diameter / 2, reach = 0.01;
  std::vector<Eigen::Vector3d> hits;
  for (int s = 0; s <= options_.rim_samples; ++s) {
    Eigen::Vector3d local = Eigen::Vector3d::Zero();
    if (s < options_.rim_samples) {
      const double a = 2 * M_PI * s / options_.rim_samples;
      local = Eigen::Vector3d(r * std::cos(a), r * std::sin(a), 0);
    }
    const Eigen::Vector3d origin = base_from_tcp * (local - Eigen::Vector3d(0, 0, reach));
    const double t = ray_boxes(boxes, origin, axis, 2 * reach);
    if (t < 0) return {false, FailureReason::NoSeal, "the cup's rim reaches past the part's edge"};
    hits.push_back(origin + t * axis);
  }
  double dmin = 1e9, dmax = -1e9;
  for (const auto& h : hits) {
    const double d = (base_from_tcp.inverse() * h).z();
    dmin = std::min(dmin, d);
    dmax = std::max(dmax, d);
  }
  if (dmax - dmin > options_.seal_depth_tolerance) return {false, FailureReason::NoSeal, "the patch under the cup is not flat"};
  // The patch's tilt to the cup: the plane through the rim hits.
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const auto& h : hits) centroid += h;
  centroid /= static_cast<double>(hits.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& h : hits) cov += (h - centroid) * (h - centroid).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  const double tilt = std::acos(std::min(1.0, std::abs(eig.eigenvectors().col(0).dot(axis)))) * 180 / M_PI;
  if (tilt > options_.seal_max_tilt_deg) return {false, FailureReason::NoSeal, "the patch is tilted too far for the cup"};
  return {true, FailureReason::None, ""};
}

OutcomeDecision OutcomeModel::decide(const Trajectory& trajectory, const Grasp& grasp, const PileSimulator& pile,
                                     int target_part, std::mt19937_64& rng) const {
  const SimPart* target = pile.find_part(target_part);
  if (target == nullptr || trajectory.empty()) return {false, FailureReason::Other, "nothing to execute"};
  const TcpInfo& tcp = cell_->tool.tcp(grasp.tool);

  // 1. The motion against the true scene, densely. Before the final approach the tool
  // must not touch the target either; from the approach on, only the target may be touched.
  const int approach_begin = trajectory.stage_begin(TrajectoryStage::kApproach);
  MotionSamples samples;
  for (size_t s = 0; s < trajectory.segments(); ++s) {
    const JointVector& a = trajectory.waypoints[s];
    const JointVector& b = trajectory.waypoints[s + 1];
    const int steps = std::max(1, static_cast<int>(std::ceil((b - a).cwiseAbs().maxCoeff() / options_.motion_step_rad)));
    const bool may_touch_target = approach_begin >= 0 && static_cast<int>(s) >= approach_begin;
    const int first = s == 0 ? 0 : 1;
    samples.place(*robot_, a, b, first, steps);
    const int ignore = may_touch_target ? target_part : kNoHit;
    const int id = samples.first_hit(pile, ignore, 0, steps - first);
    if (id >= 0) {
      return {false, FailureReason::CollisionDuringExecution,
              std::string("the ") + to_string(trajectory.segment_stage[s]) + " motion hits part " + std::to_string(id) +
                  (id == target_part ? " (the target)" : "")};
    }
  }

  // 2. The grasp at the true pose.
  const int retreat_begin = trajectory.stage_begin(TrajectoryStage::kRetreat);
  const JointVector& q_grasp = trajectory.waypoints[static_cast<size_t>(
      retreat_begin >= 0 ? retreat_begin : static_cast<int>(trajectory.waypoints.size()) - 1)];
  const OutcomeDecision geometry = check_grasp_geometry(cell_->base_from_tcp(q_grasp, tcp), tcp, *target);
  if (!geometry.success) return geometry;

  // 2b. The part in the gripper on the retreat: its true shape, held where it truly
  // lies, against the other parts and the bin (shrunk by the contact margin, so that the
  // contacts it rests in are not hits; parts resting on it are step 3's).
  if (retreat_begin >= 0 && options_.carried_part_margin_m >= 0) {
    std::vector<PlacedShape> held = part_collision_boxes(*target->model);
    for (PlacedShape& b : held) {
      Box& box = std::get<Box>(b.shape);
      box.size = (box.size - Eigen::Vector3d::Constant(2 * options_.carried_part_margin_m)).cwiseMax(0.001);
    }
    if (held.empty()) held.push_back({target->model->name, Mesh{target->model->mesh}, Pose::Identity()});
    const Pose flange_from_part = grasped_part(*cell_, nullptr, q_grasp, target->base_from_object).flange_from_part;
    // Parts resting on it are step 3's: they may slide off or drag it back.
    const std::vector<int> resting = pile.parts_resting_on(target_part);
    std::vector<PlacedShape> at = held;
    for (size_t s = static_cast<size_t>(retreat_begin); s < trajectory.segments(); ++s) {
      if (trajectory.segment_stage[s] == TrajectoryStage::kReturn) break;  // put down
      const JointVector& a = trajectory.waypoints[s];
      const JointVector& b = trajectory.waypoints[s + 1];
      const int steps = std::max(1, static_cast<int>(std::ceil((b - a).cwiseAbs().maxCoeff() / options_.motion_step_rad)));
      for (int k = 1; k <= steps; ++k) {
        const Pose base_from_part = cell_->base_from_flange(a + (b - a) * (double(k) / steps)) * flange_from_part;
        for (size_t i = 0; i < held.size(); ++i) at[i].parent_from_shape = base_from_part * held[i].parent_from_shape;
        std::vector<int> hits = pile.parts_overlapping(at, 0.0, target_part);
        hits.erase(std::remove_if(hits.begin(), hits.end(),
                                  [&](int id) { return std::count(resting.begin(), resting.end(), id) > 0; }),
                   hits.end());
        if (!hits.empty()) {
          const int id = hits.front();
          return {false, FailureReason::CollisionDuringExecution,
                  "the carried part hits " + (id == kBinId ? std::string("the bin") : "part " + std::to_string(id)) +
                      " on the " + to_string(trajectory.segment_stage[s])};
        }
      }
    }
  }

  // 3. Neighbours lying on the part.
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int id : pile.parts_resting_on(target_part)) {
    if (u(rng) < options_.drag_probability) {
      return {false, FailureReason::Interference, "part " + std::to_string(id) + " lying on the target drags it back"};
    }
  }
  // 4. The hold under the retreat's load, with what the physics misses.
  if (u(rng) < slip_probability(grasp)) return {false, FailureReason::ObjectSlipped, "the part slipped out of the grip"};
  return {true, FailureReason::None, ""};
}

}  // namespace binpick
