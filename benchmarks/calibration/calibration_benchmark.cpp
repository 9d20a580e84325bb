// Hand-eye calibration speed on synthetic KR5-size logs (0.05 deg / 0.5 mm sensor noise).
//
//   BM_ClosedForm/N      the baseline: motion pairs, screw checks and the Park-Martin
//                        closed form alone (what a closed-form tool computes)
//   BM_Calibrate/N       the whole calibrate_hand_eye: checks, closed form, robust Ceres
//                        fit on SE(3), outliers, covariance. Target: N = 50 in <= 20 ms.
//   BM_CalibrateOutliers/50   with 10% gross outliers (adds a refit)
//   BM_Stations/N        `binpick calibrate stations` on platform 1: N = 20 stations from a
//                        pool of 1,000 views (IK, collision checks, the optimal design,
//                        the tour and its planned motions). Target: <= 1 s.
//   BM_StationsRandom/N  the same with the stations drawn at random (the baseline: the
//                        pool and the tour without the design)
#include <benchmark/benchmark.h>

#include "binpick/calibration/hand_eye.h"
#include "binpick/calibration/synthetic_log.h"
#include "binpick/cell/cell.h"
#include "binpick/grasping/robot_bodies.h"
#include "binpick/planning/calibration_stations.h"
#include "calibration/motion_pairs.h"

namespace binpick {
namespace {

SyntheticLog make_log(int poses, double outliers) {
  SyntheticLogOptions o;
  o.poses = poses;
  o.seed = 2026;
  o.rotation_noise_deg = 0.05;
  o.translation_noise_mm = 0.5;
  o.outlier_fraction = outliers;
  return generate_synthetic_log(o);
}

void BM_ClosedForm(benchmark::State& state) {
  const SyntheticLog log = make_log(static_cast<int>(state.range(0)), 0.0);
  std::vector<Pose> a;
  std::vector<Pose> b;
  for (const PoseSample& s : log.samples) {
    a.push_back(s.base_from_flange);
    b.push_back(s.sensor_from_target);
  }
  calib::CongruenceTolerance tol;
  tol.angle_rad = 0.5 * M_PI / 180;
  tol.rotation_noise_rad = 0.05 * M_PI / 180;
  tol.translation_noise_m = 0.0005;
  for (auto _ : state) {
    const auto pairs = calib::make_motion_pairs(a, b, 5 * M_PI / 180, tol);
    Pose x;
    benchmark::DoNotOptimize(calib::closed_form_x(pairs, &x));
    benchmark::DoNotOptimize(x);
  }
}
BENCHMARK(BM_ClosedForm)->Arg(10)->Arg(20)->Arg(50)->Arg(100)->Unit(benchmark::kMillisecond);

void BM_Calibrate(benchmark::State& state) {
  const SyntheticLog log = make_log(static_cast<int>(state.range(0)), 0.0);
  for (auto _ : state) {
    const HandEyeResult r = calibrate_hand_eye(log.samples, SensorMount::Hand);
    if (r.status != HandEyeStatus::Solved) state.SkipWithError(r.message.c_str());
    benchmark::DoNotOptimize(r.sensor_pose);
  }
}
BENCHMARK(BM_Calibrate)->Arg(10)->Arg(20)->Arg(50)->Arg(100)->Unit(benchmark::kMillisecond);

void BM_CalibrateOutliers(benchmark::State& state) {
  const SyntheticLog log = make_log(static_cast<int>(state.range(0)), 0.1);
  HandEyeOptions opt;
  opt.refit_without_outliers = true;
  for (auto _ : state) {
    const HandEyeResult r = calibrate_hand_eye(log.samples, SensorMount::Hand, opt);
    if (r.status != HandEyeStatus::Solved) state.SkipWithError(r.message.c_str());
    benchmark::DoNotOptimize(r.sensor_pose);
  }
}
BENCHMARK(BM_CalibrateOutliers)->Arg(50)->Unit(benchmark::kMillisecond);

void stations(benchmark::State& state, StationSelection selection) {
  static const Cell cell = load_cell(std::string(BINPICK_SOURCE_DIR) + "/robots/platform1.cell.yaml");
  static const RobotBodies robot(cell);
  StationOptions o;
  o.count = static_cast<int>(state.range(0));
  o.pool = 1000;
  o.selection = selection;
  for (auto _ : state) {
    const StationPlan plan = plan_calibration_stations(cell, robot, o);
    benchmark::DoNotOptimize(plan.tour_motion_time_s);
  }
}
void BM_Stations(benchmark::State& state) { stations(state, StationSelection::kOptimal); }
void BM_StationsRandom(benchmark::State& state) { stations(state, StationSelection::kRandom); }
BENCHMARK(BM_Stations)->Arg(20)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_StationsRandom)->Arg(20)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace binpick

BENCHMARK_MAIN();
