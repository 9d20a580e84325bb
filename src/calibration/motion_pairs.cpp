#include "calibration/motion_pairs.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <Eigen/SVD>
#include <cmath>

namespace binpick::calib {
namespace {

// Beyond this angle the rotation axis from log() may flip sign between the robot and the
// sensor side of a pair, so such pairs are left out of the axis-based estimates.
constexpr double kMaxAxisAngle = 170.0 * M_PI / 180.0;

Eigen::Matrix3d project_to_rotation(const Eigen::Matrix3d& m) {
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(m, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d d = Eigen::Matrix3d::Identity();
  d(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1.0 : 1.0;
  return svd.matrixU() * d * svd.matrixV().transpose();
}

bool usable_for_axes(const MotionPair& p) { return p.informative && p.congruent && p.angle_a < kMaxAxisAngle; }

}  // namespace

Eigen::Vector3d rotation_log(const Eigen::Matrix3d& r) {
  const Eigen::AngleAxisd aa(r);
  return aa.axis() * aa.angle();
}

Eigen::Matrix3d rotation_exp(const Eigen::Vector3d& v) {
  const double a = v.norm();
  return a > 0 ? Eigen::Matrix3d(Eigen::AngleAxisd(a, v / a).toRotationMatrix()) : Eigen::Matrix3d::Identity();
}

std::vector<MotionPair> make_motion_pairs(const std::vector<Pose>& a, const std::vector<Pose>& b,
                                          double min_rotation_rad, const CongruenceTolerance& tol) {
  std::vector<MotionPair> pairs;
  const int n = static_cast<int>(a.size());
  pairs.reserve(static_cast<size_t>(n) * (n > 0 ? n - 1 : 0) / 2);
  for (int i = 0; i < n; ++i) {
    const Pose a_inv = a[i].inverse();
    for (int j = i + 1; j < n; ++j) {
      MotionPair p;
      p.i = i;
      p.j = j;
      p.a = a_inv * a[j];
      p.b = b[i] * b[j].inverse();
      const Eigen::AngleAxisd aa(p.a.rotation());
      const Eigen::AngleAxisd ab(p.b.rotation());
      p.angle_a = std::abs(aa.angle());
      p.angle_b = std::abs(ab.angle());
      p.informative = p.angle_a >= min_rotation_rad;
      p.congruent = std::abs(p.angle_a - p.angle_b) <= tol.angle_rad;
      if (p.informative && p.angle_a < kMaxAxisAngle && p.congruent) {
        // Both angles are in [0, pi], so the two axes carry the same sign convention.
        p.pitch_a = aa.axis().dot(p.a.translation());
        p.pitch_b = ab.axis().dot(p.b.translation());
        const double lever = 0.5 * (p.a.translation().norm() + p.b.translation().norm());
        const double sigma = std::sqrt(2.0) * (tol.translation_noise_m + lever * tol.rotation_noise_rad / p.angle_a);
        p.congruent = std::abs(p.pitch_a - p.pitch_b) <= std::max(tol.min_pitch_m, 6.0 * sigma);
      }
      pairs.push_back(p);
    }
  }
  return pairs;
}

double axis_spread(const std::vector<MotionPair>& pairs) {
  // Scatter of the unit axes (sign-free as n n^T). For two axes at angle d the eigenvalue
  // ratio is tan^2(d/2), hence the angle 2 atan(sqrt(l2 / l1)).
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  int count = 0;
  for (const MotionPair& p : pairs) {
    if (!usable_for_axes(p)) continue;
    const Eigen::Vector3d n = Eigen::AngleAxisd(p.a.rotation()).axis();
    scatter += n * n.transpose();
    ++count;
  }
  if (count < 2) return 0.0;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(scatter / count);
  const Eigen::Vector3d l = es.eigenvalues();  // ascending
  if (l(2) <= 0) return 0.0;
  return 2.0 * std::atan(std::sqrt(std::max(l(1), 0.0) / l(2)));
}

bool closed_form_x(const std::vector<MotionPair>& pairs, Pose* x) {
  // Rotation: log R_A = R_X log R_B for every pair (Park & Martin 1994); the
  // least-squares R_X is the orthogonal Procrustes solution of M = sum alpha beta^T.
  Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
  int count = 0;
  for (const MotionPair& p : pairs) {
    if (!usable_for_axes(p)) continue;
    m += rotation_log(p.a.rotation()) * rotation_log(p.b.rotation()).transpose();
    ++count;
  }
  if (count < 2) return false;
  const Eigen::Matrix3d r_x = project_to_rotation(m);

  // Translation: (R_A - I) t_X = R_X t_B - t_A, stacked over the pairs, solved by
  // iteratively reweighted least squares (Cauchy weights) so that a few gross outliers
  // that passed the screw check do not drag the start far from the solution.
  Eigen::Vector3d t_x = Eigen::Vector3d::Zero();
  std::vector<double> w(pairs.size(), 1.0);
  constexpr double kCauchyScale = 0.005;  // m; well above measurement noise
  for (int iter = 0; iter < 6; ++iter) {
    Eigen::Matrix3d normal = Eigen::Matrix3d::Zero();
    Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
    for (size_t k = 0; k < pairs.size(); ++k) {
      const MotionPair& p = pairs[k];
      if (!usable_for_axes(p)) continue;
      const Eigen::Matrix3d c = p.a.rotation() - Eigen::Matrix3d::Identity();
      const Eigen::Vector3d d = r_x * p.b.translation() - p.a.translation();
      normal += w[k] * c.transpose() * c;
      rhs += w[k] * c.transpose() * d;
    }
    t_x = normal.ldlt().solve(rhs);
    for (size_t k = 0; k < pairs.size(); ++k) {
      const MotionPair& p = pairs[k];
      if (!usable_for_axes(p)) continue;
      const Eigen::Vector3d r =
          (p.a.rotation() - Eigen::Matrix3d::Identity()) * t_x - (r_x * p.b.translation() - p.a.translation());
      w[k] = 1.0 / (1.0 + r.squaredNorm() / (kCauchyScale * kCauchyScale));
    }
  }
  *x = Pose::Identity();
  x->linear() = r_x;
  x->translation() = t_x;
  return t_x.allFinite();
}

Pose mean_z(const std::vector<Pose>& a, const std::vector<Pose>& b, const Pose& x, const std::vector<int>& use) {
  Eigen::Matrix3d sum_r = Eigen::Matrix3d::Zero();
  std::vector<Eigen::Vector3d> t;
  for (int i : use) {
    const Pose z = a[i] * x * b[i];
    sum_r += z.rotation();
    t.push_back(z.translation());
  }
  Pose z = Pose::Identity();
  if (t.empty()) return z;
  z.linear() = project_to_rotation(sum_r);
  // Coordinate-wise median: robust to the odd gross outlier in the start value.
  Eigen::Vector3d med;
  for (int c = 0; c < 3; ++c) {
    std::vector<double> v;
    for (const Eigen::Vector3d& p : t) v.push_back(p(c));
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    med(c) = v[v.size() / 2];
  }
  z.translation() = med;
  return z;
}

}  // namespace binpick::calib
