#include "binpick/scene/scan_calibration.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <tuple>

#include "binpick/core/error.h"
#include "calibration/motion_pairs.h"

namespace binpick {
namespace {

using Matrix6 = Eigen::Matrix<double, 6, 6>;
// Matches needed on the walls facing each horizontal axis (wall_shapes(): 1, 2 face x,
// 3, 4 face y).
constexpr int kMinWallPoints = 30;
using Vector6 = Eigen::Matrix<double, 6, 1>;

std::string fmt(const char* f, double a, double b = 0) {
  char buf[160];
  std::snprintf(buf, sizeof buf, f, a, b);
  return buf;
}

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

Pose exp_se3_right(const Pose& p, const Vector6& d) {
  Pose step = Pose::Identity();
  step.linear() = calib::rotation_exp(d.head<3>());
  step.translation() = d.tail<3>();
  return p * step;
}

// A box surface the points are matched to, in the bin frame.
struct Surface {
  Pose box_from_bin;
  Eigen::Vector3d half;
  bool fit = true;  // its points enter the fit (else they are only kept away from the rest)
};

// The nearest face to q (bin frame) among the faces the sensor (at `eye`, bin frame) can
// see: a face whose outward normal points away from the sensor is culled, so that the
// points on a wall's inner face never match its outer face, the wall's thickness away
// (a start off by more than half of it would otherwise settle there). distance: to the
// face's rectangle (for the gate); plane_residual: signed, along the face's normal.
struct Match {
  double distance = std::numeric_limits<double>::infinity();
  double plane_residual = 0;
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
  int surface = -1;
};

Match nearest_face(const std::vector<Surface>& surfaces, const Eigen::Vector3d& q, const Eigen::Vector3d& eye) {
  Match best;
  for (size_t k = 0; k < surfaces.size(); ++k) {
    const Surface& s = surfaces[k];
    const Eigen::Vector3d p = s.box_from_bin * q;
    const Eigen::Vector3d e = s.box_from_bin * eye;
    for (int j = 0; j < 3; ++j) {
      for (double sign : {1.0, -1.0}) {
        if (sign * e(j) <= s.half(j)) continue;  // seen from behind
        const double plane = sign * p(j) - s.half(j);
        double overflow2 = 0;
        for (int i = 0; i < 3; ++i) {
          if (i == j) continue;
          const double o = std::max(std::abs(p(i)) - s.half(i), 0.0);
          overflow2 += o * o;
        }
        const double distance = std::sqrt(plane * plane + overflow2);
        if (distance >= best.distance) continue;
        best.distance = distance;
        best.plane_residual = plane;
        best.normal = s.box_from_bin.linear().transpose().col(j) * sign;
        best.surface = static_cast<int>(k);
      }
    }
  }
  return best;
}

const char* axis_name(int k) { return k == 0 ? "x" : (k == 1 ? "y" : "z"); }

}  // namespace

void BinRegistrationOptions::validate() const {
  const std::string src = "registration options";
  if (candidate_points < 100) throw InputError(src, "candidate_points", "must be >= 100");
  if (max_points < 10 || max_points > candidate_points) throw InputError(src, "max_points", "must be in [10, candidate_points]");
  if (min_points < 6 || min_points > max_points) throw InputError(src, "min_points", "must be in [6, max_points]");
  if (!(final_gate_m > 0) || !(initial_gate_m >= final_gate_m) || !std::isfinite(initial_gate_m)) {
    throw InputError(src, "gate", "need 0 < final_gate_m <= initial_gate_m");
  }
  if (max_iterations < 1 || max_iterations > 1000) throw InputError(src, "max_iterations", "must be in [1, 1000]");
  if (!(loss_scale_m > 0) || !std::isfinite(loss_scale_m)) throw InputError(src, "loss_scale_m", "must be > 0");
  if (!(max_rms_mm > 0)) throw InputError(src, "max_rms_mm", "must be > 0");
  if (!(min_inlier_fraction >= 0 && min_inlier_fraction <= 1)) {
    throw InputError(src, "min_inlier_fraction", "must be in [0, 1]");
  }
}

BinRegistration register_bin(const PointCloud& cloud, const BinGeometry& bin, const std::vector<PlacedShape>& statics,
                             const Pose& base_from_sensor_guess, const BinRegistrationOptions& o) {
  o.validate();
  BinRegistration r;
  const auto fail = [&r](std::string why) {
    r.ok = false;
    r.message = std::move(why);
    return r;
  };
  if (!base_from_sensor_guess.matrix().allFinite()) return fail("the starting sensor pose is not finite");
  // The surfaces in the bin frame: the bin's five boxes (the floor only matched unless
  // use_floor), then the cell's static boxes (only matched).
  std::vector<Surface> surfaces;
  const Pose bin_from_base = bin.base_from_bin.inverse();
  for (const PlacedShape& w : bin.wall_shapes()) {
    surfaces.push_back({w.parent_from_shape.inverse(), std::get<Box>(w.shape).size / 2, w.name != BinGeometry::kBinFloor || o.use_floor});
  }
  for (const PlacedShape& s : statics) {
    if (const Box* b = std::get_if<Box>(&s.shape)) surfaces.push_back({(bin_from_base * s.parent_from_shape).inverse(), b->size / 2, false});
  }

  // Candidates: the cloud thinned on its pixel grid (organised) or by index.
  std::vector<Eigen::Vector3d> candidates;
  const size_t n_all = cloud.points.size();
  const size_t target = static_cast<size_t>(o.candidate_points);
  if (cloud.is_organised()) {
    const int step = std::max(1, static_cast<int>(std::floor(std::sqrt(static_cast<double>(n_all) / target))));
    for (int row = step / 2; row < cloud.height; row += step) {
      for (int col = step / 2; col < cloud.width; col += step) {
        const Eigen::Vector3f& p = cloud.points[static_cast<size_t>(row) * cloud.width + col];
        if (p.allFinite()) candidates.push_back(p.cast<double>());
      }
    }
  } else {
    const size_t step = std::max<size_t>(1, n_all / target);
    for (size_t i = 0; i < n_all; i += step) {
      if (cloud.points[i].allFinite()) candidates.push_back(cloud.points[i].cast<double>());
    }
  }
  Pose bin_from_sensor = bin_from_base * base_from_sensor_guess;
  std::vector<Eigen::Vector3d> points;
  for (const Eigen::Vector3d& p : candidates) {
    const Match m = nearest_face(surfaces, bin_from_sensor * p, bin_from_sensor.translation());
    if (m.surface >= 0 && surfaces[static_cast<size_t>(m.surface)].fit && std::abs(m.distance) < o.initial_gate_m) {
      points.push_back(p);
    }
  }
  if (points.size() > static_cast<size_t>(o.max_points)) {
    std::vector<Eigen::Vector3d> kept;
    const double step = static_cast<double>(points.size()) / o.max_points;
    for (int k = 0; k < o.max_points; ++k) kept.push_back(points[static_cast<size_t>(k * step)]);
    points.swap(kept);
  }
  if (static_cast<int>(points.size()) < o.min_points) {
    return fail(std::to_string(points.size()) + " points near the bin's walls (at least " + std::to_string(o.min_points) +
                " needed): is the bin in view, and the calibration and flange pose roughly right?");
  }

  Matrix6 h = Matrix6::Zero();
  double sum_wr2 = 0, sum_w = 0;
  int used = 0;
  double gate = o.initial_gate_m;
  bool converged = false;
  int at_level = 0;
  std::vector<int> per_surface(surfaces.size(), 0);  // matches per surface, last iteration
  for (int it = 0; it < o.max_iterations; ++it) {
    r.iterations = it + 1;
    // Coarse to fine: within a wide gate every match counts about equally (the loss
    // scale follows the gate), so that the far-off start moves as a whole.
    const double scale = std::max(o.loss_scale_m, gate / 4);
    h.setZero();
    Vector6 g = Vector6::Zero();
    sum_wr2 = sum_w = 0;
    used = 0;
    std::fill(per_surface.begin(), per_surface.end(), 0);
    const Eigen::Matrix3d rt = bin_from_sensor.linear().transpose();
    for (const Eigen::Vector3d& p : points) {
      const Match m = nearest_face(surfaces, bin_from_sensor * p, bin_from_sensor.translation());
      if (m.surface < 0 || !surfaces[static_cast<size_t>(m.surface)].fit || std::abs(m.distance) >= gate) continue;
      const double res = m.plane_residual;
      const Eigen::Vector3d n_s = rt * m.normal;  // the face normal in the sensor frame
      Vector6 j;
      j << p.cross(n_s), n_s;
      const double u = res / scale;
      const double w = 1.0 / (1.0 + u * u);  // Cauchy
      h += w * j * j.transpose();
      g += w * j * res;
      sum_wr2 += w * res * res;
      sum_w += w;
      ++used;
      ++per_surface[static_cast<size_t>(m.surface)];
    }
    if (used < o.min_points) {
      return fail(std::to_string(used) + " points within " + fmt("%.1f", gate * 1000) +
                  " mm of the bin's walls (at least " + std::to_string(o.min_points) + " needed)");
    }
    Vector6 step = -h.ldlt().solve(g);
    if (!step.allFinite()) return fail("the fit diverged");
    // Steps no larger than the gate allows (a far-off start must not flip the pose).
    const double limit = std::max(step.head<3>().norm() / 0.02, step.tail<3>().norm() / gate);
    if (limit > 1) step /= limit;
    bin_from_sensor = exp_se3_right(bin_from_sensor, step);
    const bool small = step.head<3>().norm() < 1e-6 && step.tail<3>().norm() < 1e-6;
    const bool settled = step.head<3>().norm() < 1e-5 && step.tail<3>().norm() < 1e-5;
    ++at_level;
    // Converged at the final gate; a point whose match flips between two faces can make
    // the last steps cycle by a micrometre, which counts as converged after a few
    // iterations there.
    const bool final_level = gate <= o.final_gate_m && scale <= o.loss_scale_m;
    if (final_level && (small || (at_level >= 3 && settled))) {
      converged = true;
      break;
    }
    // The next level once this one has settled (or had its share of iterations).
    if (!final_level && (settled || at_level >= 8)) {
      gate = std::max(o.final_gate_m, gate * 0.6);
      at_level = 0;
    }
  }
  r.points_used = used;
  r.rms_mm = std::sqrt(sum_wr2 / std::max(sum_w, 1e-300)) * 1000.0;
  // Observability of the sensor pose from the faces seen.
  const Eigen::SelfAdjointEigenSolver<Matrix6> eig(h);
  const double largest = eig.eigenvalues().maxCoeff();
  for (int k = 0; k < 6; ++k) {
    if (eig.eigenvalues()(k) > 1e-8 * largest) continue;
    int c = 0;
    eig.eigenvectors().col(k).cwiseAbs().maxCoeff(&c);
    r.unobservable.push_back(std::string(c < 3 ? "rotation about" : "position along") + " the sensor " + axis_name(c % 3) +
                             " axis");
  }
  if (!r.unobservable.empty()) {
    std::string list;
    for (const std::string& u : r.unobservable) list += (list.empty() ? "" : ", ") + u;
    return fail("the bin's faces in view leave free: " + list);
  }
  if (!converged) return fail("no convergence in " + std::to_string(o.max_iterations) + " iterations");
  // Both horizontal directions need a wall facing them: a bin whose x walls are out of
  // the gate slides along its y walls' rims (the start is far off).
  for (const auto& [a, b, axis] : {std::tuple<int, int, const char*>{1, 2, "x"}, {3, 4, "y"}}) {
    const int seen = per_surface[static_cast<size_t>(a)] + per_surface[static_cast<size_t>(b)];
    if (seen < kMinWallPoints) {
      return fail("only " + std::to_string(seen) + " points on the bin's walls across its " + axis +
                  " axis (at least " + std::to_string(kMinWallPoints) +
                  "): its position along it is not measured (is the starting pose far off?)");
    }
  }
  // Matches were only made within the gate: a fit that carried the bin further than that
  // from where the start put it has matched the wrong faces.
  const Pose start_bin_from_sensor = bin_from_base * base_from_sensor_guess;
  double shift = 0;
  for (const PlacedShape& w : bin.wall_shapes()) {
    for (const Eigen::Vector3d& corner : {Eigen::Vector3d(1, 1, 1), Eigen::Vector3d(-1, -1, 1)}) {
      const Eigen::Vector3d c = w.parent_from_shape * corner.cwiseProduct(std::get<Box>(w.shape).size / 2);
      shift = std::max(shift, ((bin_from_sensor * start_bin_from_sensor.inverse()) * c - c).norm());
    }
  }
  if (shift > o.initial_gate_m) {
    return fail("the fit moved the bin " + fmt("%.1f", shift * 1000) + " mm from where the start put it, beyond the " +
                fmt("%.0f", o.initial_gate_m * 1000) + " mm gate: a wrong match (is the starting pose far off?)");
  }
  if (used < o.min_inlier_fraction * static_cast<double>(points.size())) {
    return fail("only " + std::to_string(used) + " of the " + std::to_string(points.size()) +
                " points first matched fit the bin's walls: a wrong match (is the starting pose far off?)");
  }
  if (r.rms_mm > o.max_rms_mm) {
    return fail("residual rms " + fmt("%.2f", r.rms_mm) + " mm beyond " + fmt("%.2f", o.max_rms_mm) +
                " mm: the points do not fit the bin of the cell file");
  }
  // Covariance of the right perturbation of bin_from_sensor, then of sensor_from_bin in
  // TargetView's convention: B = S^-1 moves by [-w ; [t_B]x w - v].
  const double variance = sum_wr2 / std::max(1.0, sum_w) * static_cast<double>(used) / std::max(1, used - 6);
  const Matrix6 cov_s = variance * h.inverse();
  r.sensor_from_bin = bin_from_sensor.inverse();
  Matrix6 m = Matrix6::Zero();
  m.topLeftCorner<3, 3>() = -Eigen::Matrix3d::Identity();
  m.bottomLeftCorner<3, 3>() = skew(r.sensor_from_bin.translation());
  m.bottomRightCorner<3, 3>() = -Eigen::Matrix3d::Identity();
  r.covariance = m * cov_s * m.transpose();
  r.base_from_sensor = bin.base_from_bin * bin_from_sensor;
  r.ok = true;
  r.message = std::to_string(used) + " points on the bin's walls, rms " + fmt("%.2f", r.rms_mm) + " mm, " +
              std::to_string(r.iterations) + " iterations";
  return r;
}

namespace {

// The bin registered in one scan from the flange pose at capture and `mount`; the view
// of the bin it gives when it registered.
BinRegistration register_scan(const Scan& scan, const BinGeometry& bin, const std::vector<PlacedShape>& statics,
                              const Pose& mount, const BinRegistrationOptions& o) {
  return register_bin(scan.cloud, bin, statics, scan.base_from_flange * mount, o);
}

TargetView view_of(const Scan& scan, const std::string& id, const BinRegistration& reg) {
  return {id, scan.base_from_flange, reg.sensor_from_bin, reg.covariance};
}

}  // namespace

ScanCalibrationResult calibrate_from_scans(const std::vector<Scan>& scans, const std::vector<std::string>& ids,
                                           const BinGeometry& bin, const std::vector<PlacedShape>& statics,
                                           const Pose& flange_from_sensor_guess, const ScanCalibrationOptions& o) {
  o.registration.validate();
  if (ids.size() != scans.size()) throw InputError("scan calibration", "ids", "one id per scan expected");
  if (!o.bin_fixed && !(o.bin_rotation_std_deg > 0 && o.bin_translation_std_mm > 0)) {
    throw InputError("scan calibration", "bin std", "must be > 0 (or the bin fixed)");
  }
  ScanCalibrationResult out;
  out.scans = static_cast<int>(scans.size());
  std::vector<TargetView> views;
  for (size_t i = 0; i < scans.size(); ++i) {
    BinRegistration reg = register_scan(scans[i], bin, statics, flange_from_sensor_guess, o.registration);
    if (reg.ok) {
      views.push_back(view_of(scans[i], ids[i], reg));
    } else {
      out.skipped.push_back({ids[i], reg.message});
    }
    out.registrations.push_back(std::move(reg));
  }
  out.scans_used = static_cast<int>(views.size());
  TargetPrior prior;
  prior.base_from_target = bin.base_from_bin;
  prior.rotation_std_deg = o.bin_rotation_std_deg;
  prior.translation_std_mm = o.bin_translation_std_mm;
  prior.fixed = o.bin_fixed;
  out.calibration = calibrate_from_target_views(views, prior, o.solver);
  if (!out.skipped.empty()) {
    out.calibration.warnings.push_back(std::to_string(out.skipped.size()) + " of " + std::to_string(out.scans) +
                                       " scans not registered (first: " + out.skipped.front().id + ": " +
                                       out.skipped.front().reason + ")");
  }
  return out;
}

void DriftWatchOptions::validate() const {
  const std::string src = "drift watch options";
  if (window < 1 || window > 10000) throw InputError(src, "window", "must be in [1, 10000]");
  if (!(threshold > 0) || !std::isfinite(threshold)) throw InputError(src, "threshold", "must be > 0");
  if (!(min_translation_mm >= 0) || !(min_rotation_deg >= 0)) throw InputError(src, "minimum change", "must be >= 0");
  calibration.registration.validate();
}

namespace {

DriftCheck compare_window(const std::vector<TargetView>& views, const BinGeometry& bin, const Pose& previous,
                          const DriftWatchOptions& o) {
  DriftCheck c;
  c.checked = true;
  c.scans_in_window = static_cast<int>(views.size());
  TargetPrior prior;
  prior.base_from_target = bin.base_from_bin;
  prior.fixed = true;
  HandEyeResult fit = calibrate_from_target_views(views, prior, o.calibration.solver);
  if (fit.status == HandEyeStatus::Inconsistent && views.size() >= 2) {
    // The scans no longer agree on one mount: the sensor moved within the window (its
    // newest scans are the ones after the move), or the bin is not the cell file's.
    const std::vector<TargetView> newest(views.end() - static_cast<long>((views.size() + 1) / 2), views.end());
    const HandEyeResult recent = calibrate_from_target_views(newest, prior, o.calibration.solver);
    if (recent.status == HandEyeStatus::Solved) {
      c.flange_from_sensor = recent.sensor_pose;
      c.delta = compare_calibrations(recent, previous, o.min_translation_mm, o.min_rotation_deg, o.threshold);
      c.moved = true;
      c.sentence = c.delta.sentence + " (the newest " + std::to_string(newest.size()) + " of " +
                   std::to_string(views.size()) + " scans; the older ones disagree)";
      if (!c.delta.significant) c.sentence = "the scans do not fit one mount: " + fit.message;
      return c;
    }
  }
  if (fit.status == HandEyeStatus::Inconsistent) {
    c.moved = true;
    c.sentence = "the scans do not fit one mount: " + fit.message;
    return c;
  }
  if (fit.status != HandEyeStatus::Solved) {
    c.sentence = "no check: " + fit.message;
    return c;
  }
  c.flange_from_sensor = fit.sensor_pose;
  c.delta = compare_calibrations(fit, previous, o.min_translation_mm, o.min_rotation_deg, o.threshold);
  c.moved = c.delta.significant;
  c.sentence = c.delta.sentence;
  return c;
}

}  // namespace

DriftWatch::DriftWatch(const BinGeometry& bin, std::vector<PlacedShape> statics, const Pose& previous,
                       const DriftWatchOptions& o)
    : bin_(bin), statics_(std::move(statics)), previous_(previous), options_(o) {
  o.validate();
}

DriftCheck DriftWatch::add(const Scan& scan, const std::string& id) {
  ++seen_;
  const BinRegistration reg = register_scan(scan, bin_, statics_, previous_, options_.calibration.registration);
  DriftCheck c;
  if (!reg.ok) {
    ++skipped_;
    ++failed_in_a_row_;
    if (failed_in_a_row_ >= options_.window) {
      c.checked = c.moved = true;
      c.sentence = "the last " + std::to_string(failed_in_a_row_) +
                   " scans do not fit the bin where the calibration puts it (" + reg.message +
                   "): the sensor may have moved beyond what a scan can correct";
    }
  } else {
    failed_in_a_row_ = 0;
    views_.push_back(view_of(scan, id, reg));
    if (static_cast<int>(views_.size()) > options_.window) views_.erase(views_.begin());
    if (static_cast<int>(views_.size()) == options_.window) c = compare_window(views_, bin_, previous_, options_);
  }
  c.scans_in_window = static_cast<int>(views_.size());
  c.scans_seen = seen_;
  c.scans_skipped = skipped_;
  return c;
}

DriftCheck check_drift(const std::vector<Scan>& scans, const std::vector<std::string>& ids, const BinGeometry& bin,
                       const std::vector<PlacedShape>& statics, const Pose& previous, const DriftWatchOptions& o) {
  o.validate();
  if (ids.size() != scans.size()) throw InputError("drift check", "ids", "one id per scan expected");
  std::vector<TargetView> views;
  int skipped = 0;
  std::string last_reason;
  for (size_t i = 0; i < scans.size(); ++i) {
    const BinRegistration reg = register_scan(scans[i], bin, statics, previous, o.calibration.registration);
    if (reg.ok) {
      views.push_back(view_of(scans[i], ids[i], reg));
    } else {
      ++skipped;
      last_reason = ids[i] + ": " + reg.message;
    }
  }
  DriftCheck c;
  if (scans.empty()) {
    c.sentence = "no scans";
  } else if (2 * skipped > static_cast<int>(scans.size())) {
    c.checked = c.moved = true;
    c.sentence = std::to_string(skipped) + " of " + std::to_string(scans.size()) +
                 " scans do not fit the bin where the calibration puts it (last " + last_reason +
                 "): the sensor may have moved beyond what a scan can correct";
  } else {
    c = compare_window(views, bin, previous, o);
  }
  c.scans_seen = static_cast<int>(scans.size());
  c.scans_skipped = skipped;
  return c;
}

}  // namespace binpick
