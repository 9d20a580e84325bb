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
//   BM_RegisterBin       the bin registered in one 640 x 480 scan of a simulated platform-1
//                        pile (12 T parts) from the file's calibration, the sensor moved by
//                        3.7 mm / 0.8 deg (scene/scan_calibration.h). Target: <= 20 ms.
//   BM_RegisterBinUnthinned  the same fitting every point of the cloud near the bin (the
//                        baseline of the thinning and the cap on matched points)
//   BM_SolveFromScans/50 the mount from 50 registered scans (the 10 shipped 160 x 120 ones,
//                        each used five times): robust Ceres fit with the bin prior and covariance.
//                        Target: <= 100 ms; BM_Calibrate/50 is its pose-log counterpart.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <random>

#include "binpick/calibration/hand_eye.h"
#include "binpick/calibration/synthetic_log.h"
#include "binpick/cell/cell.h"
#include "binpick/grasping/robot_bodies.h"
#include "binpick/objects/object_model.h"
#include "binpick/planning/calibration_stations.h"
#include "binpick/scene/scan_calibration.h"
#include "binpick/sim/pile_simulator.h"
#include "binpick/sim/simulated_scanner.h"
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

const Cell& platform1() {
  static const Cell cell = load_cell(std::string(BINPICK_SOURCE_DIR) + "/robots/platform1.cell.yaml");
  return cell;
}

void stations(benchmark::State& state, StationSelection selection) {
  const Cell& cell = platform1();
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

const std::vector<Scan>& shipped_scans() {
  static const std::vector<Scan> scans = [] {
    std::vector<Scan> s;
    for (int k = 0; k < 10; ++k) {
      char dir[128];
      std::snprintf(dir, sizeof dir, "%s/benchmarks/data/platform1/binpick/%04d", BINPICK_SOURCE_DIR, k);
      s.push_back(load_scan(dir));
    }
    return s;
  }();
  return scans;
}

// A full-resolution scan of a simulated pile, the sensor moved by 3.7 mm / 0.8 deg.
const Scan& full_scan() {
  static const ObjectModel part = load_object_model(std::string(BINPICK_SOURCE_DIR) + "/objects/t_part/object.yaml");
  static const Scan scan = [] {
    PileOptions po;
    po.part_count = 12;
    PileSimulator pile(platform1(), {&part}, po, 3);
    pile.fill();
    ScannerOptions so;
    Pose move = Pose::Identity();
    move.linear() = Eigen::AngleAxisd(0.77 * M_PI / 180, Eigen::Vector3d(1, 1, 0.6).normalized()).toRotationMatrix();
    move.translation() = Eigen::Vector3d(0.003, -0.002, 0.001);
    so.true_flange_from_sensor = platform1().sensor.calibration.sensor_pose * move;
    std::mt19937_64 rng(3);
    return SimulatedScanner(platform1(), so).scan(pile, rng).scan;
  }();
  return scan;
}

void register_bin_bench(benchmark::State& state, bool thinned) {
  const Cell& cell = platform1();
  const Scan& scan = full_scan();
  BinRegistrationOptions o;
  if (!thinned) o.candidate_points = o.max_points = static_cast<int>(scan.cloud.points.size());
  const Pose start = scan.base_from_flange * cell.sensor.calibration.sensor_pose;
  for (auto _ : state) {
    const BinRegistration r = register_bin(scan.cloud, cell.bin, cell.static_geometry, start, o);
    if (!r.ok) state.SkipWithError(r.message.c_str());
    benchmark::DoNotOptimize(r.base_from_sensor);
  }
}
void BM_RegisterBin(benchmark::State& state) { register_bin_bench(state, true); }
void BM_RegisterBinUnthinned(benchmark::State& state) { register_bin_bench(state, false); }
BENCHMARK(BM_RegisterBin)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RegisterBinUnthinned)->Unit(benchmark::kMillisecond);

void BM_SolveFromScans(benchmark::State& state) {
  const Cell& cell = platform1();
  std::vector<TargetView> views;
  for (int k = 0; k < state.range(0); ++k) {
    const Scan& scan = shipped_scans()[static_cast<size_t>(k) % shipped_scans().size()];
    const BinRegistration r = register_bin(scan.cloud, cell.bin, cell.static_geometry,
                                           scan.base_from_flange * cell.sensor.calibration.sensor_pose);
    if (!r.ok) {
      state.SkipWithError(r.message.c_str());
      return;
    }
    views.push_back({"v" + std::to_string(k), scan.base_from_flange, r.sensor_from_bin, r.covariance});
  }
  TargetPrior prior;
  prior.base_from_target = cell.bin.base_from_bin;
  for (auto _ : state) {
    const HandEyeResult h = calibrate_from_target_views(views, prior);
    if (h.status != HandEyeStatus::Solved) state.SkipWithError(h.message.c_str());
    benchmark::DoNotOptimize(h.sensor_pose);
  }
}
BENCHMARK(BM_SolveFromScans)->Arg(50)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace binpick

BENCHMARK_MAIN();
