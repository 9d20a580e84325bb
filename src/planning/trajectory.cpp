#include "binpick/planning/trajectory.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>

namespace binpick {
namespace {

// s(t) and ds/dt of a rest-to-rest trapezoid over length L.
struct Trapezoid {
  double length = 0, v = 0, a = 0, t_acc = 0, duration = 0;

  Trapezoid(double L, double v_bound, double a_bound) : length(L) {
    if (L <= 0 || !std::isfinite(v_bound) || !std::isfinite(a_bound)) return;
    a = a_bound;
    if (L <= v_bound * v_bound / a_bound) {  // never reaches v_bound: triangle
      t_acc = std::sqrt(L / a_bound);
      v = a_bound * t_acc;
      duration = 2 * t_acc;
    } else {
      v = v_bound;
      t_acc = v_bound / a_bound;
      duration = L / v_bound + t_acc;
    }
  }
  double s_acc() const { return 0.5 * a * t_acc * t_acc; }
  double s(double t, double* ds) const {
    if (duration <= 0) {
      if (ds) *ds = 0;
      return t <= 0 ? 0 : length;
    }
    t = std::clamp(t, 0.0, duration);
    if (t < t_acc) {
      if (ds) *ds = a * t;
      return 0.5 * a * t * t;
    }
    if (t <= duration - t_acc) {
      if (ds) *ds = v;
      return s_acc() + v * (t - t_acc);
    }
    const double r = duration - t;
    if (ds) *ds = a * r;
    return length - 0.5 * a * r * r;
  }
  double t_of(double s) const {
    if (duration <= 0) return 0;
    s = std::clamp(s, 0.0, length);
    if (s <= s_acc()) return std::sqrt(2 * s / a);
    if (s <= length - s_acc()) return t_acc + (s - s_acc()) / v;
    return duration - std::sqrt(std::max(0.0, 2 * (length - s) / a));
  }
};

}  // namespace

const char* to_string(TrajectoryStage stage) {
  switch (stage) {
    case TrajectoryStage::kTransfer: return "transfer";
    case TrajectoryStage::kApproach: return "approach";
    case TrajectoryStage::kRetreat: return "retreat";
    case TrajectoryStage::kPlace: return "place";
    case TrajectoryStage::kReturn: return "return";
  }
  return "?";
}

bool is_planned_stage(TrajectoryStage stage) {
  return stage == TrajectoryStage::kTransfer || stage == TrajectoryStage::kPlace || stage == TrajectoryStage::kReturn;
}

double Trajectory::path_length() const {
  double length = 0;
  for (size_t k = 0; k + 1 < waypoints.size(); ++k) length += (waypoints[k + 1] - waypoints[k]).norm();
  return length;
}

int Trajectory::stage_begin(TrajectoryStage stage) const {
  for (size_t k = 0; k < segment_stage.size(); ++k) {
    if (segment_stage[k] == stage) return static_cast<int>(k);
  }
  return -1;
}

void append_waypoint(Trajectory* trajectory, const JointVector& q, TrajectoryStage stage) {
  if (!trajectory->waypoints.empty()) {
    if ((trajectory->waypoints.back() - q).cwiseAbs().maxCoeff() == 0) return;
    trajectory->segment_stage.push_back(stage);
  }
  trajectory->waypoints.push_back(q);
}

Trajectory timed_path(const std::vector<JointVector>& path, TrajectoryStage stage,
                      const std::vector<double>& max_velocity, const std::vector<double>& max_acceleration) {
  Trajectory t;
  for (const JointVector& q : path) append_waypoint(&t, q, stage);
  time_parameterize(&t, max_velocity, max_acceleration);
  return t;
}

void time_parameterize(Trajectory* tr, const std::vector<double>& max_velocity,
                       const std::vector<double>& max_acceleration) {
  tr->times.assign(tr->waypoints.size(), 0.0);
  tr->profiles.clear();
  const size_t segments = tr->segments();
  size_t k = 0;
  double t = 0;
  while (k < segments) {
    // A transfer segment is a profile of its own; an approach or retreat run is one.
    size_t end = k + 1;
    if (!is_planned_stage(tr->segment_stage[k])) {
      while (end < segments && tr->segment_stage[end] == tr->segment_stage[k]) ++end;
    }
    double v_bound = std::numeric_limits<double>::infinity(), a_bound = v_bound;
    for (size_t s = k; s < end; ++s) {
      const JointVector dq = tr->waypoints[s + 1] - tr->waypoints[s];
      for (int j = 0; j < dq.size(); ++j) {
        const double d = std::abs(dq[j]);
        if (d == 0) continue;
        assert(max_velocity[static_cast<size_t>(j)] > 0 && max_acceleration[static_cast<size_t>(j)] > 0);
        v_bound = std::min(v_bound, max_velocity[static_cast<size_t>(j)] / d);
        a_bound = std::min(a_bound, max_acceleration[static_cast<size_t>(j)] / d);
      }
    }
    const Trapezoid law(static_cast<double>(end - k), v_bound, a_bound);
    TimeProfile p;
    p.first = static_cast<int>(k);
    p.last = static_cast<int>(end);
    p.t0 = t;
    p.v_max = law.v;
    p.a_max = law.a;
    p.duration = law.duration;
    for (size_t w = k + 1; w <= end; ++w) tr->times[w] = t + law.t_of(static_cast<double>(w - k));
    t += law.duration;
    tr->times[end] = t;
    tr->profiles.push_back(p);
    k = end;
  }
}

JointVector Trajectory::position_at(double t, JointVector* velocity) const {
  assert(!waypoints.empty());
  if (velocity) *velocity = JointVector::Zero(waypoints[0].size());
  if (profiles.empty() || t <= 0) return waypoints.front();
  if (t >= duration()) return waypoints.back();
  size_t pi = 0;
  while (pi + 1 < profiles.size() && t >= profiles[pi + 1].t0) ++pi;
  const TimeProfile& p = profiles[pi];
  // Rebuild the law from its stored peak values.
  Trapezoid law(0, 0, 0);
  law.length = p.last - p.first;
  law.v = p.v_max;
  law.a = p.a_max;
  law.duration = p.duration;
  law.t_acc = p.a_max > 0 ? p.v_max / p.a_max : 0;
  double ds = 0;
  const double s = law.s(t - p.t0, &ds);
  const int seg = std::min(static_cast<int>(std::floor(s)), p.last - p.first - 1);
  const double u = s - seg;
  const JointVector& a = waypoints[static_cast<size_t>(p.first + seg)];
  const JointVector& b = waypoints[static_cast<size_t>(p.first + seg + 1)];
  if (velocity) *velocity = (b - a) * ds;
  return a + (b - a) * u;
}

}  // namespace binpick
