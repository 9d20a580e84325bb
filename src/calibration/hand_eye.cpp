#include "binpick/calibration/hand_eye.h"

#include <ceres/autodiff_cost_function.h>
#include <ceres/covariance.h>
#include <ceres/loss_function.h>
#include <ceres/manifold.h>
#include <ceres/problem.h>
#include <ceres/product_manifold.h>
#include <ceres/rotation.h>
#include <ceres/solver.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>

#include "binpick/core/error.h"
#include "calibration/motion_pairs.h"

namespace binpick {
namespace {

constexpr double kDeg = M_PI / 180.0;
// Median of the chi-square distribution with 3 degrees of freedom: turns the median
// squared whitened rotation (or translation) residual into a variance factor.
constexpr double kChi2Median3 = 2.366;

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

// A figure for a sentence: "2.1", "0.3", "0.04", "12".
std::string fmt_figure(double v) {
  if (v >= 10) return fmt("%.0f", v);
  if (v >= 0.1) return fmt("%.1f", v);
  return fmt("%.2f", v);
}

// A pose as the 7-vector [qw qx qy qz tx ty tz] the Ceres problem works on.
using PoseParams = std::array<double, 7>;

PoseParams to_params(const Pose& p) {
  const auto q = quat_wxyz(p);
  const Eigen::Vector3d t = p.translation();
  return {q[0], q[1], q[2], q[3], t.x(), t.y(), t.z()};
}

Pose from_params(const PoseParams& v) {
  return make_pose(Eigen::Vector3d(v[4], v[5], v[6]), Eigen::Quaterniond(v[0], v[1], v[2], v[3]));
}

using Matrix6 = Eigen::Matrix<double, 6, 6>;

// Residual of pose i: the measured sensor_from_target B_i against its prediction
// X^-1 A_i^-1 Z, as [rotation vector of B_i B_pred^-1 ; t_B - t_pred], both in the sensor
// frame, multiplied by the whitening matrix W (W^T W = inverse covariance; the stated
// noise per axis gives a diagonal W).
class PoseResidualFunctor {
 public:
  PoseResidualFunctor(const Pose& a_inv, const Pose& b, const Matrix6& whitening)
      : a_inv_(to_params(a_inv)), b_(to_params(b)), w_(whitening) {}

  template <typename T>
  bool operator()(const T* x, const T* z, T* r) const {
    // W = A^-1 Z
    const T qa[4] = {T(a_inv_[0]), T(a_inv_[1]), T(a_inv_[2]), T(a_inv_[3])};
    T qw[4];
    ceres::QuaternionProduct(qa, z, qw);
    T tw[3];
    ceres::UnitQuaternionRotatePoint(qa, z + 4, tw);
    for (int k = 0; k < 3; ++k) tw[k] += T(a_inv_[4 + k]);
    // P = X^-1 W
    const T qx_inv[4] = {x[0], -x[1], -x[2], -x[3]};
    T qp[4];
    ceres::QuaternionProduct(qx_inv, qw, qp);
    const T d[3] = {tw[0] - x[4], tw[1] - x[5], tw[2] - x[6]};
    T tp[3];
    ceres::UnitQuaternionRotatePoint(qx_inv, d, tp);
    // Rotation error R_B R_P^T.
    const T qb[4] = {T(b_[0]), T(b_[1]), T(b_[2]), T(b_[3])};
    const T qp_inv[4] = {qp[0], -qp[1], -qp[2], -qp[3]};
    T qe[4];
    ceres::QuaternionProduct(qb, qp_inv, qe);
    T raw[6];
    ceres::QuaternionToAngleAxis(qe, raw);
    for (int k = 0; k < 3; ++k) raw[3 + k] = T(b_[4 + k]) - tp[k];
    for (int i = 0; i < 6; ++i) {
      r[i] = T(0);
      for (int k = 0; k < 6; ++k) {
        if (w_(i, k) != 0) r[i] += T(w_(i, k)) * raw[k];
      }
    }
    return true;
  }

 private:
  PoseParams a_inv_;
  PoseParams b_;
  Matrix6 w_;
};

// The prior on the target's pose (the bin's in the cell file): [rotation vector of
// R_Z R_prior^T ; t_Z - t_prior] in the base frame, multiplied by its whitening matrix.
class TargetPriorFunctor {
 public:
  TargetPriorFunctor(const Pose& prior, const Matrix6& whitening) : prior_(to_params(prior)), w_(whitening) {}

  template <typename T>
  bool operator()(const T* z, T* r) const {
    const T qp_inv[4] = {T(prior_[0]), T(-prior_[1]), T(-prior_[2]), T(-prior_[3])};
    T qe[4];
    ceres::QuaternionProduct(z, qp_inv, qe);
    T raw[6];
    ceres::QuaternionToAngleAxis(qe, raw);
    for (int k = 0; k < 3; ++k) raw[3 + k] = z[4 + k] - T(prior_[4 + k]);
    for (int i = 0; i < 6; ++i) {
      r[i] = T(0);
      for (int k = 0; k < 6; ++k) r[i] += T(w_(i, k)) * raw[k];
    }
    return true;
  }

 private:
  PoseParams prior_;
  Matrix6 w_;
};

Matrix6 diagonal_whitening(const Eigen::Vector3d& inv_sigma_rot, const Eigen::Vector3d& inv_sigma_t) {
  Matrix6 w = Matrix6::Zero();
  w.diagonal() << inv_sigma_rot, inv_sigma_t;
  return w;
}

using Se3Manifold = ceres::ProductManifold<ceres::QuaternionManifold, ceres::EuclideanManifold<3>>;

struct Observations {
  const std::vector<Pose>* a = nullptr;
  const std::vector<Pose>* b = nullptr;
  std::vector<Matrix6> w;  // per pose
  // A prior on Z (whitened by prior_w), or Z held fixed at it.
  std::optional<Pose> z_prior;
  Matrix6 prior_w = Matrix6::Identity();
  bool z_fixed = false;
};

std::unique_ptr<ceres::LossFunction> make_loss(RobustLoss loss, double scale) {
  switch (loss) {
    case RobustLoss::Huber:
      return std::make_unique<ceres::HuberLoss>(scale);
    case RobustLoss::Cauchy:
      return std::make_unique<ceres::CauchyLoss>(scale);
    case RobustLoss::None:
      break;
  }
  return nullptr;
}

void add_pose_blocks(ceres::Problem& problem, const Observations& p, const std::vector<int>& use,
                     ceres::LossFunction* loss, PoseParams& x, PoseParams& z) {
  problem.AddParameterBlock(x.data(), 7, new Se3Manifold);
  problem.AddParameterBlock(z.data(), 7, new Se3Manifold);
  for (int i : use) {
    auto* cost = new ceres::AutoDiffCostFunction<PoseResidualFunctor, 6, 7, 7>(
        new PoseResidualFunctor((*p.a)[i].inverse(), (*p.b)[i], p.w[static_cast<size_t>(i)]));
    problem.AddResidualBlock(cost, loss, x.data(), z.data());
  }
  if (p.z_fixed) {
    problem.SetParameterBlockConstant(z.data());
  } else if (p.z_prior) {
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<TargetPriorFunctor, 6, 7>(
                                 new TargetPriorFunctor(*p.z_prior, p.prior_w)),
                             nullptr, z.data());
  }
}

// Joint fit of X and Z over the poses in `use`. Returns false when Ceres gives no usable
// solution.
bool solve(const Observations& p, const std::vector<int>& use, RobustLoss loss_type, double loss_scale, PoseParams& x,
           PoseParams& z, std::string* report) {
  ceres::Problem::Options popt;
  popt.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(popt);
  const std::unique_ptr<ceres::LossFunction> loss = make_loss(loss_type, loss_scale);
  add_pose_blocks(problem, p, use, loss.get(), x, z);
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::DENSE_QR;
  options.max_num_iterations = 100;
  options.function_tolerance = 1e-14;
  options.gradient_tolerance = 1e-14;
  options.parameter_tolerance = 1e-14;
  options.logging_type = ceres::SILENT;
  options.minimizer_progress_to_stdout = false;
  options.num_threads = 1;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
  *report = summary.BriefReport();
  return summary.IsSolutionUsable() && std::all_of(x.begin(), x.end(), [](double v) { return std::isfinite(v); }) &&
         std::all_of(z.begin(), z.end(), [](double v) { return std::isfinite(v); });
}

// Covariance of [X ; Z] in the tangent space of the quaternion manifold, from the poses in
// `use` without robust loss (the inliers' least-squares information). Ceres' quaternion
// tangent is half the rotation vector (Plus(q, d) = [cos|d|, sin|d| d/|d|] * q), so the
// rotation rows are doubled to get radians. Returns false when the Jacobian is rank
// deficient.
bool covariance(const Observations& p, const std::vector<int>& use, PoseParams x, PoseParams z,
                Eigen::Matrix<double, 12, 12>* cov) {
  ceres::Problem problem;
  add_pose_blocks(problem, p, use, nullptr, x, z);
  ceres::Covariance::Options copt;
  copt.algorithm_type = ceres::DENSE_SVD;
  copt.null_space_rank = 0;
  copt.num_threads = 1;
  ceres::Covariance c(copt);
  Eigen::Matrix<double, 12, 12, Eigen::RowMajor> m = Eigen::Matrix<double, 12, 12, Eigen::RowMajor>::Zero();
  if (p.z_fixed) {
    // Z is a constant of the problem: X's block alone, the rest zero.
    const std::vector<std::pair<const double*, const double*>> pairs{{x.data(), x.data()}};
    if (!c.Compute(pairs, &problem)) return false;
    Eigen::Matrix<double, 6, 6, Eigen::RowMajor> mx;
    if (!c.GetCovarianceBlockInTangentSpace(x.data(), x.data(), mx.data())) return false;
    m.topLeftCorner<6, 6>() = mx;
  } else {
    const std::vector<const double*> blocks{x.data(), z.data()};
    std::vector<std::pair<const double*, const double*>> pairs{
        {x.data(), x.data()}, {x.data(), z.data()}, {z.data(), z.data()}};
    if (!c.Compute(pairs, &problem)) return false;
    if (!c.GetCovarianceMatrixInTangentSpace(blocks, m.data())) return false;
  }
  Eigen::Matrix<double, 12, 12> scale = Eigen::Matrix<double, 12, 12>::Identity();
  for (int k : {0, 1, 2, 6, 7, 8}) scale(k, k) = 2.0;
  *cov = scale * m * scale;
  return cov->allFinite();
}

PoseResidual pose_residual(const Observations& p, int i, const Pose& x, const Pose& z) {
  const Pose b_pred = x.inverse() * (*p.a)[i].inverse() * z;
  const Pose& b = (*p.b)[i];
  Eigen::Matrix<double, 6, 1> raw;
  raw << calib::rotation_log(b.rotation() * b_pred.rotation().transpose()), b.translation() - b_pred.translation();
  const Eigen::Matrix<double, 6, 1> white = p.w[static_cast<size_t>(i)] * raw;
  PoseResidual r;
  r.rotation_deg = raw.head<3>().norm() / kDeg;
  r.translation_mm = raw.tail<3>().norm() * 1000.0;
  r.whitened_rotation = white.head<3>().norm();
  r.whitened_translation = white.tail<3>().norm();
  r.whitened_norm = std::hypot(r.whitened_rotation, r.whitened_translation);
  return r;
}

const char* axis_name(int k) { return k == 0 ? "x" : (k == 1 ? "y" : "z"); }

void check_options(const HandEyeOptions& o) {
  const std::string src = "hand-eye options";
  if (!(o.rotation_noise_deg.minCoeff() > 0) || !o.rotation_noise_deg.allFinite()) {
    throw InputError(src, "rotation_noise_deg", "must be > 0 for every axis");
  }
  if (!(o.translation_noise_mm.minCoeff() > 0) || !o.translation_noise_mm.allFinite()) {
    throw InputError(src, "translation_noise_mm", "must be > 0 for every axis");
  }
  if (!(o.loss_scale > 0) || !std::isfinite(o.loss_scale)) throw InputError(src, "loss_scale", "must be > 0");
  if (o.min_poses < 3) throw InputError(src, "min_poses", "must be at least 3");
  if (!(o.outlier_threshold > 0)) throw InputError(src, "outlier_threshold", "must be > 0");
}

// J^T J of one pose's whitened residual at (X, Z), J with respect to [X ; Z] in the
// covariance's tangent (rotation vector on the left, radians; translation, metres). The
// measurement is the one (X, Z) predict, so the residual is zero there.
Eigen::Matrix<double, 12, 12> pose_information(const Pose& a, const Pose& sensor_pose, const Pose& target_pose,
                                               const Matrix6& whitening) {
  const Pose b = sensor_pose.inverse() * a.inverse() * target_pose;
  ceres::AutoDiffCostFunction<PoseResidualFunctor, 6, 7, 7> cost(new PoseResidualFunctor(a.inverse(), b, whitening));
  PoseParams x = to_params(sensor_pose);
  PoseParams z = to_params(target_pose);
  const double* params[2] = {x.data(), z.data()};
  double r[6];
  Eigen::Matrix<double, 6, 7, Eigen::RowMajor> jx, jz;
  double* jac[2] = {jx.data(), jz.data()};
  cost.Evaluate(params, r, jac);
  // Ceres' quaternion tangent is half the rotation vector (see covariance()): the
  // rotation columns are halved to get the Jacobian per radian.
  const Se3Manifold manifold;
  Eigen::Matrix<double, 7, 6, Eigen::RowMajor> px, pz;
  manifold.PlusJacobian(x.data(), px.data());
  manifold.PlusJacobian(z.data(), pz.data());
  Eigen::Matrix<double, 6, 12> j;
  j.leftCols<6>() = jx * px;
  j.rightCols<6>() = jz * pz;
  for (int k : {0, 1, 2, 6, 7, 8}) j.col(k) *= 0.5;
  return j.transpose() * j;
}

// Steps 3 to 5 of calibrate_hand_eye (and of the fit from target views): the robust fit
// from (x0, z0), residual scales, outliers and the optional refit, statistics and the
// covariance scaled by the residual variance. Fills *res (status Solved or a failure).
void fit_and_report(const Observations& prob, const std::vector<std::string>& ids, const Pose& x0, const Pose& z0,
                    const HandEyeOptions& opt, const char* x_name, const char* frame, const std::string& unit,
                    HandEyeResult& res) {
  const int n = static_cast<int>(ids.size());
  std::vector<int> all(n);
  for (int i = 0; i < n; ++i) all[i] = i;
  PoseParams x = to_params(x0);
  PoseParams z = to_params(z0);
  std::string report;
  if (!solve(prob, all, opt.loss, opt.loss_scale, x, z, &report)) {
    res.status = HandEyeStatus::SolverFailed;
    res.message = "the nonlinear fit failed: " + report;
    return;
  }

  auto residuals_of = [&](const PoseParams& xp, const PoseParams& zp) {
    std::vector<PoseResidual> r(n);
    const Pose xx = from_params(xp);
    const Pose zz = from_params(zp);
    for (int i = 0; i < n; ++i) {
      r[i] = pose_residual(prob, i, xx, zz);
      r[i].id = ids[i];
    }
    return r;
  };
  // Separate scales for the rotation and the translation residuals, so that a misstated
  // ratio of the two noise levels does not make ordinary poses look like outliers.
  struct Scales {
    double rot = 1;
    double trans = 1;
    double max() const { return std::max(rot, trans); }
  };
  auto robust_scales = [&](const std::vector<PoseResidual>& r) {
    std::vector<double> sr;
    std::vector<double> st;
    for (const PoseResidual& e : r) {
      sr.push_back(e.whitened_rotation * e.whitened_rotation);
      st.push_back(e.whitened_translation * e.whitened_translation);
    }
    std::nth_element(sr.begin(), sr.begin() + sr.size() / 2, sr.end());
    std::nth_element(st.begin(), st.begin() + st.size() / 2, st.end());
    return Scales{std::sqrt(sr[sr.size() / 2] / kChi2Median3), std::sqrt(st[st.size() / 2] / kChi2Median3)};
  };
  std::vector<PoseResidual> resid = residuals_of(x, z);
  Scales scales = robust_scales(resid);
  if (scales.max() > opt.max_residual_scale) {
    res.status = HandEyeStatus::Inconsistent;
    res.message = "the poses do not fit one calibration: typical residuals are " + fmt("%.3g", scales.rot) +
                  " times the stated rotation noise and " + fmt("%.3g", scales.trans) +
                  " times the stated translation noise; check the conventions (base_flange_* is the flange in the "
                  "base frame, sensor_target_* the target in the sensor frame), the units (metres) and the mount, "
                  "or state the real noise levels";
    return;
  }
  if (scales.max() > 1.5) {
    res.warnings.push_back("residuals are " + fmt("%.2g", scales.rot) + " (rotation) and " + fmt("%.2g", scales.trans) +
                           " (translation) times the stated noise: the stated noise levels may be too optimistic");
    if (opt.loss != RobustLoss::None) {
      // Widen the robust loss so that it does not down-weight ordinary poses, and fit again.
      if (!solve(prob, all, opt.loss, opt.loss_scale * scales.max(), x, z, &report)) {
        res.status = HandEyeStatus::SolverFailed;
        res.message = "the nonlinear fit failed: " + report;
        return;
      }
      resid = residuals_of(x, z);
      scales = robust_scales(resid);
    }
  }

  // --- 4. Outliers, optional refit ----------------------------------------------------
  // Normalised by the robust scales, but never below the stated noise.
  const double sr = std::max(scales.rot, 1.0);
  const double st = std::max(scales.trans, 1.0);
  std::vector<int> inliers;
  for (int i = 0; i < n; ++i) {
    const double u = std::hypot(resid[i].whitened_rotation / sr, resid[i].whitened_translation / st);
    resid[i].outlier = u > opt.outlier_threshold;
    if (resid[i].outlier) {
      res.outlier_ids.push_back(ids[i]);
    } else {
      inliers.push_back(i);
    }
  }
  if (static_cast<int>(inliers.size()) < opt.min_poses) {
    res.status = HandEyeStatus::TooFewPoses;
    res.message = "only " + std::to_string(inliers.size()) + " of " + std::to_string(n) +
                  " poses agree with the fit (the others are outliers); at least " + std::to_string(opt.min_poses) +
                  " are needed";
    return;
  }
  if (!res.outlier_ids.empty()) {
    std::string list;
    for (int i = 0; i < n; ++i) {
      if (!resid[i].outlier) continue;
      list += (list.empty() ? "" : ", ") + ids[i] + " (" + fmt("%.2f", resid[i].translation_mm) + " mm, " +
              fmt("%.3f", resid[i].rotation_deg) + " deg)";
    }
    res.warnings.push_back(std::to_string(res.outlier_ids.size()) + " pose(s) flagged as outliers: " + list);
  }
  if (opt.refit_without_outliers && !res.outlier_ids.empty()) {
    // With the outliers gone, plain weighted least squares on the rest: the robust loss has
    // done its job of finding them, and least squares regains the efficiency the loss
    // gives up on good poses (the reweighting step of Rousseeuw & Leroy, "Robust
    // Regression and Outlier Detection", 1987).
    if (!solve(prob, inliers, RobustLoss::None, 1.0, x, z, &report)) {
      res.status = HandEyeStatus::SolverFailed;
      res.message = "the refit without outliers failed: " + report;
      return;
    }
    res.refit = true;
    const std::vector<PoseResidual> again = residuals_of(x, z);
    for (int i = 0; i < n; ++i) {
      const bool flagged = resid[i].outlier;
      resid[i] = again[i];
      resid[i].outlier = flagged;
    }
  }
  res.poses_used = res.refit ? static_cast<int>(inliers.size()) : n;

  // --- 5. Statistics and uncertainty --------------------------------------------------
  double sum_rot2 = 0;
  double sum_t2 = 0;
  double sum_w2 = 0;
  for (int i : inliers) {
    const PoseResidual& e = resid[i];
    sum_rot2 += e.rotation_deg * e.rotation_deg;
    sum_t2 += e.translation_mm * e.translation_mm;
    sum_w2 += e.whitened_norm * e.whitened_norm;
    res.stats.max_rotation_deg = std::max(res.stats.max_rotation_deg, e.rotation_deg);
    res.stats.max_translation_mm = std::max(res.stats.max_translation_mm, e.translation_mm);
  }
  const double m = static_cast<double>(inliers.size());
  res.stats.rms_rotation_deg = std::sqrt(sum_rot2 / m);
  res.stats.rms_translation_mm = std::sqrt(sum_t2 / m);
  // Variance factor: residual sum of squares over the degrees of freedom (6 per pose and
  // per prior, 12 unknowns, 6 with Z fixed).
  const double dof = 6.0 * m + (prob.z_prior && !prob.z_fixed ? 6.0 : 0.0) - (prob.z_fixed ? 6.0 : 12.0);
  const double variance_factor = dof > 0 ? sum_w2 / dof : 1.0;
  res.residual_scale = std::sqrt(variance_factor);
  res.residuals = resid;

  Eigen::Matrix<double, 12, 12> cov;
  if (!covariance(prob, inliers, x, z, &cov)) {
    res.status = HandEyeStatus::SolverFailed;
    res.message = "the data leave " + std::string(x_name) +
                  " partly unobservable (the covariance is rank deficient); add poses with tilts about the sensor's "
                  "x and y axes";
    return;
  }
  for (int k = 0; k < 3; ++k) {
    res.predicted_rotation_std_deg(k) = std::sqrt(std::max(cov(k, k), 0.0)) / kDeg;
    res.predicted_translation_std_mm(k) = std::sqrt(std::max(cov(3 + k, 3 + k), 0.0)) * 1000.0;
  }
  if (prob.z_prior && !prob.z_fixed) {
    // The residual variance scales the data's information, not the prior's (floored: views
    // that agree exactly, as repeated copies of one scan do, would make it zero).
    Observations scaled = prob;
    for (Matrix6& w : scaled.w) w /= std::sqrt(std::max(variance_factor, 1e-4));
    if (!covariance(scaled, inliers, x, z, &cov)) {
      res.status = HandEyeStatus::SolverFailed;
      res.message = "the covariance of the fit could not be computed";
      return;
    }
  } else {
    cov *= variance_factor;
  }
  res.sensor_covariance = cov.topLeftCorner<6, 6>();
  for (int k = 0; k < 3; ++k) {
    res.rotation_std_deg(k) = std::sqrt(std::max(cov(k, k), 0.0)) / kDeg;
    res.translation_std_mm(k) = std::sqrt(std::max(cov(3 + k, 3 + k), 0.0)) * 1000.0;
  }
  for (int k = 0; k < 3; ++k) {
    if (res.rotation_std_deg(k) > opt.max_rotation_std_deg) {
      res.warnings.push_back("rotation about the " + std::string(frame) + " " + axis_name(k) +
                             " axis is poorly observed (std " + fmt("%.3g", res.rotation_std_deg(k)) + " deg)");
    }
    if (res.translation_std_mm(k) > opt.max_translation_std_mm) {
      res.warnings.push_back("position along the " + std::string(frame) + " " + axis_name(k) +
                             " axis is poorly observed (std " + fmt("%.3g", res.translation_std_mm(k)) + " mm)");
    }
  }
  const char* names[6] = {"rotation about x", "rotation about y", "rotation about z",
                          "position along x", "position along y", "position along z"};
  for (int r = 0; r < 6; ++r) {
    for (int c = r + 1; c < 6; ++c) {
      const double den = std::sqrt(cov(r, r) * cov(c, c));
      if (!(den > 0)) continue;
      const double corr = cov(r, c) / den;
      if (std::abs(corr) > opt.max_correlation) {
        res.warnings.push_back(std::string(names[r]) + " and " + names[c] + " (" + frame +
                               " frame) are strongly correlated (" + fmt("%.3f", corr) +
                               "): the data hardly tell them apart; add poses with other tilts");
      }
    }
  }

  res.sensor_pose = from_params(x);
  res.target_pose = from_params(z);
  res.status = HandEyeStatus::Solved;
  res.message = std::string(x_name) + " from " + std::to_string(res.poses_used) + " " + unit + ": residual rms " +
                fmt("%.3g", res.stats.rms_translation_mm) + " mm / " + fmt("%.3g", res.stats.rms_rotation_deg) +
                " deg, std " + fmt("%.3g", res.translation_std_mm.norm()) + " mm / " +
                fmt("%.3g", res.rotation_std_deg.norm()) + " deg";
}

}  // namespace

const char* to_string(RobustLoss loss) {
  switch (loss) {
    case RobustLoss::None:
      return "none";
    case RobustLoss::Huber:
      return "huber";
    case RobustLoss::Cauchy:
      return "cauchy";
  }
  return "?";
}

RobustLoss parse_robust_loss(const std::string& text, const std::string& source) {
  if (text == "none") return RobustLoss::None;
  if (text == "huber") return RobustLoss::Huber;
  if (text == "cauchy") return RobustLoss::Cauchy;
  throw InputError(source, "", "loss must be 'none', 'huber' or 'cauchy', got '" + text + "'");
}

const char* to_string(HandEyeStatus status) {
  switch (status) {
    case HandEyeStatus::Solved:
      return "solved";
    case HandEyeStatus::TooFewPoses:
      return "too_few_poses";
    case HandEyeStatus::InsufficientRotation:
      return "insufficient_rotation";
    case HandEyeStatus::ParallelAxes:
      return "parallel_axes";
    case HandEyeStatus::Inconsistent:
      return "inconsistent";
    case HandEyeStatus::SolverFailed:
      return "solver_failed";
  }
  return "?";
}

HandEyeResult calibrate_hand_eye(const std::vector<PoseSample>& samples, SensorMount mount,
                                 const HandEyeOptions& opt) {
  check_options(opt);
  HandEyeResult res;
  res.mount = mount;
  const int n = static_cast<int>(samples.size());
  const char* x_name = mount == SensorMount::Hand ? "flange_from_sensor" : "base_from_sensor";
  const char* frame = mount == SensorMount::Hand ? "flange" : "base";

  // --- 1. Checks that need no estimate ----------------------------------------------
  if (n < opt.min_poses) {
    res.status = HandEyeStatus::TooFewPoses;
    res.message = std::to_string(n) + " poses given, at least " + std::to_string(opt.min_poses) +
                  " are needed (" + std::to_string(opt.recommended_poses) +
                  " or more recommended, with tilts about the sensor's x and y axes)";
    return res;
  }
  if (n < opt.recommended_poses) {
    res.warnings.push_back("only " + std::to_string(n) + " poses; " + std::to_string(opt.recommended_poses) +
                           " or more are recommended");
  }
  std::vector<Pose> a(n);
  std::vector<Pose> b(n);
  for (int i = 0; i < n; ++i) {
    a[i] = mount == SensorMount::Hand ? samples[i].base_from_flange : samples[i].base_from_flange.inverse();
    b[i] = samples[i].sensor_from_target;
  }
  // Noise in the sensor's rotation enters each motion's angle about sqrt(2) times; keep the
  // congruence tolerance well above it.
  const double screw_tol_deg = std::max(opt.screw_tolerance_deg, 6.0 * std::sqrt(2.0) * opt.rotation_noise_deg.maxCoeff());
  calib::CongruenceTolerance tol;
  tol.angle_rad = screw_tol_deg * kDeg;
  tol.rotation_noise_rad = opt.rotation_noise_deg.maxCoeff() * kDeg;
  tol.translation_noise_m = opt.translation_noise_mm.maxCoeff() / 1000.0;
  const std::vector<calib::MotionPair> all_pairs = calib::make_motion_pairs(a, b, opt.min_motion_rotation_deg * kDeg, tol);
  res.motion_pairs = static_cast<int>(all_pairs.size());
  std::vector<int> bad_pairs_of(n, 0);
  for (const calib::MotionPair& p : all_pairs) {
    if (!p.congruent) {
      ++res.incongruent_pairs;
      ++bad_pairs_of[p.i];
      ++bad_pairs_of[p.j];
    }
  }
  const double bad_fraction = static_cast<double>(res.incongruent_pairs) / std::max<int>(1, res.motion_pairs);
  if (bad_fraction > opt.max_incongruent_fraction) {
    res.status = HandEyeStatus::Inconsistent;
    res.message = "screw congruence fails for " + fmt("%.0f", 100 * bad_fraction) +
                  "% of the motion pairs (between two poses the flange and the sensor rotate by angles differing by more "
                  "than " +
                  fmt("%.2g", screw_tol_deg) +
                  " deg, or move by different amounts along the rotation axis): check that base_flange_* is the flange in the base frame, sensor_target_* the target in the "
                  "sensor frame (not inverted), that both are logged at the same stop, and the mount";
    return res;
  }
  // A pose incongruent with most of its partners is left out of the closed-form start.
  std::vector<bool> suspect(n, false);
  for (int i = 0; i < n; ++i) suspect[i] = 2 * bad_pairs_of[i] > (n - 1);
  std::vector<calib::MotionPair> pairs;
  double max_angle = 0;
  std::vector<bool> rotates(n, false);
  for (const calib::MotionPair& p : all_pairs) {
    if (suspect[p.i] || suspect[p.j]) continue;
    max_angle = std::max(max_angle, p.angle_a);
    if (p.informative) rotates[p.i] = rotates[p.j] = true;
    pairs.push_back(p);
  }
  const int informative = static_cast<int>(std::count_if(pairs.begin(), pairs.end(), [](const calib::MotionPair& p) {
    return p.informative && p.congruent;
  }));
  if (informative == 0) {
    res.status = HandEyeStatus::InsufficientRotation;
    res.message = "no motion between two poses rotates by " + fmt("%.3g", opt.min_motion_rotation_deg) +
                  " deg or more (largest " + fmt("%.2f", max_angle / kDeg) + " deg): with (near) pure translation " +
                  std::string(x_name) + " is not observable; tilt the sensor about its x and y axes between poses";
    return res;
  }
  const double spread = calib::axis_spread(pairs);
  if (informative < 2 || spread < opt.min_axis_spread_deg * kDeg) {
    res.status = HandEyeStatus::ParallelAxes;
    res.message = "the rotation axes of all motions lie within " + fmt("%.2f", spread / kDeg) +
                  " deg of one direction (a single rotation axis): the position of the sensor along that axis is not "
                  "observable; add tilts about the sensor's x and y axes";
    return res;
  }
  for (int i = 0; i < n; ++i) {
    if (suspect[i]) {
      res.warnings.push_back("pose " + samples[i].id + " fails screw congruence with " +
                             std::to_string(bad_pairs_of[i]) + " of " + std::to_string(n - 1) +
                             " other poses (left out of the closed-form start)");
    } else if (!rotates[i]) {
      res.warnings.push_back("pose " + samples[i].id + " rotates less than " + fmt("%.3g", opt.min_motion_rotation_deg) +
                             " deg relative to every other pose");
    }
  }

  // --- 2. Closed-form start ----------------------------------------------------------
  Pose x0;
  if (!calib::closed_form_x(pairs, &x0)) {
    res.status = HandEyeStatus::SolverFailed;
    res.message = "the closed-form start could not be computed";
    return res;
  }
  std::vector<int> start_poses;
  for (int i = 0; i < n; ++i) {
    if (!suspect[i]) start_poses.push_back(i);
  }
  Pose z0 = calib::mean_z(a, b, x0, start_poses);
  res.initial_sensor_pose = x0;
  if (opt.initial_guess) {
    x0 = opt.initial_guess->first;
    z0 = opt.initial_guess->second;
  }

  // --- 3. Robust joint fit on SE(3) ---------------------------------------------------
  Observations prob;
  prob.a = &a;
  prob.b = &b;
  prob.w.assign(static_cast<size_t>(n), diagonal_whitening((opt.rotation_noise_deg * kDeg).cwiseInverse(),
                                                           (opt.translation_noise_mm / 1000.0).cwiseInverse()));
  std::vector<std::string> ids;
  for (const PoseSample& p : samples) ids.push_back(p.id);
  fit_and_report(prob, ids, x0, z0, opt, x_name, frame, "poses", res);
  return res;
}

Eigen::Matrix<double, 12, 12> hand_eye_pose_information(const Pose& base_from_flange, SensorMount mount,
                                                        const Pose& sensor_pose, const Pose& target_pose,
                                                        const HandEyeOptions& opt) {
  check_options(opt);
  const Pose a = mount == SensorMount::Hand ? base_from_flange : base_from_flange.inverse();
  return pose_information(a, sensor_pose, target_pose,
                          diagonal_whitening((opt.rotation_noise_deg * kDeg).cwiseInverse(),
                                             (opt.translation_noise_mm / 1000.0).cwiseInverse()));
}

HandEyePrediction predict_hand_eye(const Eigen::Matrix<double, 12, 12>& information, SensorMount mount) {
  HandEyePrediction p;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 12, 12>> eig(information);
  const double largest = eig.eigenvalues().maxCoeff();
  const char* x_frame = mount == SensorMount::Hand ? "flange" : "base";
  const char* z_frame = mount == SensorMount::Hand ? "base" : "flange";
  // The free directions (an orthonormal basis N of the null space), named per axis: an
  // axis of the sensor pose is unobservable when a free direction moves it noticeably
  // (|N^T e_k| > 0.3); the target's axes are named only when no sensor axis is.
  std::vector<int> free;
  for (int k = 0; k < 12; ++k) {
    if (!(largest > 0) || eig.eigenvalues()(k) <= 1e-9 * largest) free.push_back(k);
  }
  if (!free.empty()) {
    Eigen::MatrixXd n(12, static_cast<Eigen::Index>(free.size()));
    for (size_t c = 0; c < free.size(); ++c) n.col(static_cast<Eigen::Index>(c)) = eig.eigenvectors().col(free[c]);
    for (int part = 0; part < 2 && p.unobservable.empty(); ++part) {
      for (int k = 0; k < 6; ++k) {
        if (n.row(6 * part + k).norm() <= 0.3) continue;
        const bool rotation = k < 3;
        p.unobservable.push_back(std::string(rotation ? "rotation of the " : "position of the ") +
                                 (part == 0 ? "sensor" : "target") + (rotation ? " about the " : " along the ") +
                                 (part == 0 ? x_frame : z_frame) + " " + axis_name(k % 3) + " axis");
      }
    }
    if (p.unobservable.empty()) p.unobservable.push_back("a combination of the sensor's and the target's poses");
  }
  if (!(largest > 0) || !p.unobservable.empty()) return p;
  const Eigen::Matrix<double, 12, 12> cov = eig.eigenvectors() * eig.eigenvalues().cwiseInverse().asDiagonal() *
                                            eig.eigenvectors().transpose();
  p.observable = true;
  p.sensor_covariance = cov.topLeftCorner<6, 6>();
  for (int k = 0; k < 3; ++k) {
    p.rotation_std_deg(k) = std::sqrt(std::max(cov(k, k), 0.0)) / kDeg;
    p.translation_std_mm(k) = std::sqrt(std::max(cov(3 + k, 3 + k), 0.0)) * 1000.0;
  }
  return p;
}

HandEyePrediction predict_hand_eye(const std::vector<Pose>& base_from_flange, SensorMount mount, const Pose& sensor_pose,
                                   const Pose& target_pose, const HandEyeOptions& opt) {
  Eigen::Matrix<double, 12, 12> info = Eigen::Matrix<double, 12, 12>::Zero();
  for (const Pose& a : base_from_flange) info += hand_eye_pose_information(a, mount, sensor_pose, target_pose, opt);
  return predict_hand_eye(info, mount);
}

HandEyeResult calibrate_from_target_views(const std::vector<TargetView>& views, const TargetPrior& prior,
                                          const HandEyeOptions& opt) {
  check_options(opt);
  const std::string src = "target views";
  if (!prior.base_from_target.matrix().allFinite()) throw InputError(src, "prior", "target pose is not finite");
  if (!prior.fixed && !(prior.rotation_std_deg > 0 && prior.translation_std_mm > 0)) {
    throw InputError(src, "prior", "standard deviations must be > 0 (or the target fixed)");
  }
  HandEyeResult res;
  res.mount = SensorMount::Hand;
  const int n = static_cast<int>(views.size());
  if (n < 1) {
    res.status = HandEyeStatus::TooFewPoses;
    res.message = "no view of the target to calibrate from";
    return res;
  }
  std::vector<Pose> a(static_cast<size_t>(n)), b(static_cast<size_t>(n));
  std::vector<std::string> ids;
  Observations prob;
  for (int i = 0; i < n; ++i) {
    const TargetView& v = views[static_cast<size_t>(i)];
    if (!v.base_from_flange.matrix().allFinite() || !v.sensor_from_target.matrix().allFinite()) {
      throw InputError(src, v.id, "pose is not finite");
    }
    const Eigen::LLT<Matrix6> llt(v.covariance.inverse());
    if (!v.covariance.allFinite() || llt.info() != Eigen::Success) {
      throw InputError(src, v.id, "covariance is not positive definite");
    }
    a[static_cast<size_t>(i)] = v.base_from_flange;
    b[static_cast<size_t>(i)] = v.sensor_from_target;
    prob.w.push_back(llt.matrixU());
    ids.push_back(v.id);
  }
  prob.a = &a;
  prob.b = &b;
  prob.z_prior = prior.base_from_target;
  prob.z_fixed = prior.fixed;
  if (!prior.fixed) {
    prob.prior_w = diagonal_whitening(Eigen::Vector3d::Constant(1.0 / (prior.rotation_std_deg * kDeg)),
                                      Eigen::Vector3d::Constant(1.0 / (prior.translation_std_mm / 1000.0)));
  }
  const Pose& z0 = prior.base_from_target;
  const Pose x0 = a[0].inverse() * z0 * b[0].inverse();
  res.initial_sensor_pose = x0;

  // What the views determine without the prior.
  Eigen::Matrix<double, 12, 12> info = Eigen::Matrix<double, 12, 12>::Zero();
  for (int i = 0; i < n; ++i) info += pose_information(a[static_cast<size_t>(i)], x0, z0, prob.w[static_cast<size_t>(i)]);
  const HandEyePrediction alone = predict_hand_eye(info, SensorMount::Hand);
  if (!alone.unobservable.empty()) {
    std::string list;
    for (const std::string& u : alone.unobservable) list += (list.empty() ? "" : "; ") + u;
    // Six free directions of the sensor: views from one flange orientation, which cannot
    // tell the mount from the target's placement at all.
    const std::string what = alone.unobservable.size() >= 6
                                 ? "the views alone cannot tell the mount from the target's pose (they come from one "
                                   "flange orientation)"
                                 : "the views alone leave free: " + list;
    res.warnings.push_back(what + ": the result rests there on the target's pose in the cell file" +
                           (prior.fixed ? std::string()
                                        : " (stated to " + fmt("%.3g", prior.translation_std_mm) + " mm / " +
                                              fmt("%.3g", prior.rotation_std_deg) + " deg, included in the uncertainty)"));
  }
  // One view with the prior determines the mount: no minimum number of views beyond it.
  HandEyeOptions fit_options = opt;
  fit_options.min_poses = 1;
  fit_and_report(prob, ids, x0, z0, fit_options, "flange_from_sensor", "flange", "views", res);
  return res;
}

CalibrationDelta compare_calibrations(const HandEyeResult& result, const Pose& previous, double min_translation_mm,
                                      double min_rotation_deg, double threshold) {
  CalibrationDelta d;
  const Pose& now = result.sensor_pose;
  // Same tangent convention as the covariance: rotation on the left, in the parent frame.
  Eigen::Matrix<double, 6, 1> delta;
  delta.head<3>() = calib::rotation_log(now.rotation() * previous.rotation().transpose());
  delta.tail<3>() = now.translation() - previous.translation();
  d.rotation_deg = delta.head<3>().norm() / kDeg;
  d.translation_mm = delta.tail<3>().norm() * 1000.0;
  // Regularise so that a near-zero covariance (noise-free data) yields a large distance
  // rather than a division by zero; the minimum figures then decide.
  Eigen::Matrix<double, 6, 6> cov = result.sensor_covariance;
  for (int k = 0; k < 3; ++k) {
    cov(k, k) += 1e-18;
    cov(3 + k, 3 + k) += 1e-18;
  }
  d.mahalanobis = std::sqrt(std::max(0.0, delta.dot(cov.ldlt().solve(delta))));
  d.significant = d.mahalanobis > threshold && (d.translation_mm >= min_translation_mm || d.rotation_deg >= min_rotation_deg);
  if (d.significant) {
    d.sentence = "the sensor moved " + fmt_figure(d.translation_mm) + " mm / " + fmt_figure(d.rotation_deg) + " deg";
  } else {
    d.sentence = "no significant change (" + fmt_figure(d.translation_mm) + " mm / " + fmt_figure(d.rotation_deg) +
                 " deg, within the uncertainty)";
  }
  return d;
}

}  // namespace binpick
