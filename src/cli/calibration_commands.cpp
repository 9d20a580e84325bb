// CLI commands of the calibration layer: `binpick calibrate`, `binpick calibrate
// stations` (planning/calibration_stations.h) and the hidden
// `binpick calibration-synthetic` that writes synthetic pose logs with a known answer
// (benchmarks/calibration/compare_opencv.py uses it). The logic lives in
// binpick/calibration/calibrate_command.h.
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <ostream>

#include "binpick/calibration/calibrate_command.h"
#include "binpick/core/error.h"
#include "binpick/grasping/robot_bodies.h"
#include "binpick/bench/scan_set.h"
#include "binpick/planning/calibration_stations.h"
#include "binpick/scene/scan_calibration.h"
#include "cli/cli.h"

namespace binpick::cli {
namespace {

SensorMount parse_mount(const std::string& s) { return s == "fixed" ? SensorMount::Fixed : SensorMount::Hand; }

struct CalibrateFlags {
  CalibrateCommandOptions opt;
  RobotFlags robot;
  std::string from_scans;
  std::string cell;
  std::string mapping;
  int max_scans = 0;
  double bin_translation_std_mm = 1.0;
  double bin_rotation_std_deg = 0.1;
  std::string mount = "hand";
  std::string loss = "cauchy";
  std::string rotation_noise = "0.05";
  std::string translation_noise = "0.5";
};

struct StationFlags {
  RobotFlags robot;
  StationOptions opt;
  std::string cell;
  std::string target;
  std::string out;
  bool json = false;
  bool random = false;
  std::string rotation_noise = "0.05";
  std::string translation_noise = "0.5";
};

nlohmann::json pose_json(const Pose& p) {
  const Eigen::Vector3d t = p.translation();
  const auto q = quat_wxyz(p);
  return {{"xyz", {t.x(), t.y(), t.z()}}, {"quat_wxyz", {q[0], q[1], q[2], q[3]}}};
}

nlohmann::json vec_json(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

std::string fmt3(const Eigen::Vector3d& v, const char* f) {
  char buf[128];
  std::snprintf(buf, sizeof buf, f, v.x(), v.y(), v.z());
  return buf;
}

int run_stations(const StationFlags& f, Context& ctx) {
  std::vector<std::string> warnings;
  const Cell cell = load_cell(f.cell, &warnings, f.robot.options());
  StationOptions o = f.opt;
  if (!f.target.empty()) o.base_from_target = parse_pose(f.target, "--target", &warnings);
  o.rotation_noise_deg = parse_axis_values(f.rotation_noise, "--rotation-noise-deg");
  o.translation_noise_mm = parse_axis_values(f.translation_noise, "--translation-noise-mm");
  o.selection = f.random ? StationSelection::kRandom : StationSelection::kOptimal;
  const RobotBodies robot(cell);
  const StationPlan plan = plan_calibration_stations(cell, robot, o);
  if (!f.out.empty()) write_station_template(plan, f.out);
  const HandEyePrediction& p = plan.predicted;
  if (f.json) {
    nlohmann::json stations = nlohmann::json::array();
    for (const Station& s : plan.stations) {
      std::vector<double> q(s.joints.data(), s.joints.data() + s.joints.size());
      stations.push_back({{"id", s.id}, {"q", q}, {"base_from_flange", pose_json(s.base_from_flange)},
                          {"view_angle_deg", s.view_angle_deg}});
    }
    nlohmann::json j{{"cell", f.cell},
                     {"selection", f.random ? "random" : "optimal"},
                     {"base_from_target", pose_json(plan.base_from_target)},
                     {"flange_from_sensor", pose_json(plan.flange_from_sensor)},
                     {"stations", stations},
                     {"predicted_std",
                      {{"rotation_deg", vec_json(p.rotation_std_deg)}, {"translation_mm", vec_json(p.translation_std_mm)}}},
                     {"observable", p.observable},
                     {"unobservable", p.unobservable},
                     {"tour_motion_time_s", plan.tour_motion_time_s},
                     {"pool",
                      {{"drawn", plan.pool},
                       {"usable", plan.usable},
                       {"out_of_view", plan.out_of_view},
                       {"unreachable", plan.unreachable},
                       {"in_collision", plan.in_collision},
                       {"dropped_for_transitions", plan.dropped_for_transitions}}},
                     {"warnings", warnings}};
    if (!f.out.empty()) j["written"] = f.out;
    ctx.out << j.dump(2) << "\n";
    return kOk;
  }
  char line[256];
  ctx.out << plan.stations.size() << " calibration stations for " << f.cell << " ("
          << (f.random ? "drawn at random" : "optimal design") << " from " << plan.usable << " usable of " << plan.pool
          << " views; " << plan.out_of_view << " out of view, " << plan.unreachable << " out of reach, "
          << plan.in_collision << " in collision)\n";
  std::snprintf(line, sizeof line, "  tour: %.1f s of motion from %s and back, every transition planned and checked\n",
                plan.tour_motion_time_s, cell.scan_poses.empty() ? "home" : cell.scan_poses.front().name.c_str());
  ctx.out << line;
  if (p.observable) {
    ctx.out << "  predicted std for the stated noise: rotation " << fmt3(p.rotation_std_deg, "%.4f %.4f %.4f")
            << " deg, translation " << fmt3(p.translation_std_mm, "%.3f %.3f %.3f") << " mm (about/along the flange axes)\n";
  } else {
    for (const std::string& u : p.unobservable) ctx.out << "  not observable: " << u << "\n";
  }
  for (const Station& s : plan.stations) {
    const Eigen::Vector3d t = s.base_from_flange.translation();
    std::snprintf(line, sizeof line, "  %s  flange at %.3f %.3f %.3f m, view %.0f deg, q", s.id.c_str(), t.x(), t.y(),
                  t.z(), s.view_angle_deg);
    ctx.out << line;
    for (long k = 0; k < s.joints.size(); ++k) {
      std::snprintf(line, sizeof line, " %.4f", s.joints[k]);
      ctx.out << line;
    }
    ctx.out << "\n";
  }
  for (const std::string& w : warnings) ctx.out << "  warning: " << w << "\n";
  if (!f.out.empty()) ctx.out << "  wrote " << f.out << " (the pose-log template: fill in sensor_target_* at each stop)\n";
  return kOk;
}

struct CheckFlags {
  RobotFlags robot;
  std::string from_scans;
  std::string cell;
  std::string mapping;
  std::string previous;
  int max_scans = 0;
  bool json = false;
  DriftWatchOptions opt;
};

// The scans of DIR (a binpick scan folder or dataset, or a BOP split), up to max_scans
// (0: all); unusable scans are skipped with their reason.
struct LoadedScans {
  std::vector<Scan> scans;
  std::vector<std::string> ids;
  std::vector<std::pair<std::string, std::string>> skipped;
};

LoadedScans load_scans(const std::string& dir, const Cell& cell, const std::string& mapping, int max_scans) {
  const ScanSet set = ScanSet::open(dir, cell, mapping);
  LoadedScans out;
  for (const SkippedScan& s : set.skipped()) out.skipped.push_back({s.name, s.reason});
  const size_t n = max_scans > 0 ? std::min(set.size(), static_cast<size_t>(max_scans)) : set.size();
  for (size_t i = 0; i < n; ++i) {
    try {
      out.scans.push_back(set.load(i));
      out.ids.push_back(set.name(i));
    } catch (const InputError& e) {
      out.skipped.push_back({set.name(i), e.what()});
    }
  }
  return out;
}

int run_calibrate_from_scans(const CalibrateFlags& f, const CalibrateCommandOptions& o, Context& ctx) {
  if (!o.poses_path.empty()) throw InputError("calibrate", "--from-scans", "give a pose log (--poses) or scans, not both");
  if (f.cell.empty()) throw InputError("calibrate", "--cell", "--from-scans needs the cell file (its bin is the target)");
  if (o.mount != SensorMount::Hand) throw InputError("calibrate", "--mount", "--from-scans calibrates a hand-mounted sensor");
  std::vector<std::string> warnings;
  const Cell cell = load_cell(f.cell, &warnings, f.robot.options());
  CalibrationReport report;
  report.source = f.from_scans;
  report.method = "bin-registration ceres-se3";
  report.warnings = warnings;
  const std::optional<SensorCalibration> previous = load_previous_calibration(o, &report.warnings);
  LoadedScans loaded = load_scans(f.from_scans, cell, f.mapping, f.max_scans);
  ScanCalibrationOptions so;
  so.solver = o.solver;
  so.bin_translation_std_mm = f.bin_translation_std_mm;
  so.bin_rotation_std_deg = f.bin_rotation_std_deg;
  const Pose start = previous ? previous->sensor_pose : cell.sensor.calibration.sensor_pose;
  const ScanCalibrationResult r =
      calibrate_from_scans(loaded.scans, loaded.ids, cell.bin, cell.static_geometry, start, so);
  report.counts = {{"scans", static_cast<double>(loaded.scans.size() + loaded.skipped.size())},
                   {"scans_used", static_cast<double>(r.scans_used)}};
  report.skipped = loaded.skipped;
  for (const SkippedScanView& s : r.skipped) report.skipped.push_back({s.id, s.reason});
  return report_calibration(r.calibration, report, previous, o, ctx.out, ctx.err);
}

int run_check(const CheckFlags& f, Context& ctx) {
  std::vector<std::string> warnings;
  const Cell cell = load_cell(f.cell, &warnings, f.robot.options());
  const SensorCalibration previous = load_sensor_calibration(f.previous, &warnings);
  if (previous.mount != SensorMount::Hand) {
    throw InputError(f.previous, "mount", "the drift check watches a hand-mounted sensor");
  }
  const LoadedScans loaded = load_scans(f.from_scans, cell, f.mapping, f.max_scans);
  const DriftCheck c = check_drift(loaded.scans, loaded.ids, cell.bin, cell.static_geometry, previous.sensor_pose, f.opt);
  if (f.json) {
    const Eigen::Vector3d t = c.flange_from_sensor.translation();
    const auto q = quat_wxyz(c.flange_from_sensor);
    nlohmann::json j{{"moved", c.moved},
                     {"checked", c.checked},
                     {"sentence", c.sentence},
                     {"translation_mm", c.delta.translation_mm},
                     {"rotation_deg", c.delta.rotation_deg},
                     {"mahalanobis", c.delta.mahalanobis},
                     {"threshold", f.opt.threshold},
                     {"scans", loaded.scans.size() + loaded.skipped.size()},
                     {"scans_used", c.scans_in_window},
                     {"previous", f.previous},
                     {"sensor_in_flange", {{"xyz", {t.x(), t.y(), t.z()}}, {"quat_wxyz", {q[0], q[1], q[2], q[3]}}}},
                     {"warnings", warnings}};
    ctx.out << j.dump(2) << "\n";
  } else {
    ctx.out << "drift check of " << f.previous << " on " << c.scans_in_window << " of "
            << loaded.scans.size() + loaded.skipped.size() << " scans in " << f.from_scans << ": " << c.sentence << "\n";
    for (const std::string& w : warnings) ctx.out << "  warning: " << w << "\n";
  }
  if (!c.checked) return kNegative;
  return c.moved ? kNegative : kOk;
}

struct SyntheticFlags {
  SyntheticCommandOptions opt;
  std::string mount = "hand";
  std::string motion = "general";
};

}  // namespace

void add_calibration_commands(CLI::App& app, Context& ctx, Runner& runner) {
  auto flags = std::make_shared<CalibrateFlags>();
  CLI::App* cal = app.add_subcommand(
      "calibrate",
      "Sensor-to-robot (hand-eye) calibration from a pose log: flange_from_sensor (--mount hand) or "
      "base_from_sensor (--mount fixed), with uncertainty, outliers and the change from --previous");
  cal->add_option("--poses", flags->opt.poses_path,
                  "Pose log CSV: id, base_flange_x..qz (flange in base), sensor_target_x..qz (target in sensor); m, "
                  "unit quaternions w x y z (required unless a subcommand is given)");
  cal->add_option("--mount", flags->mount, "hand: sensor on the tool (default); fixed: sensor on a stand, target on the flange")
      ->check(CLI::IsMember({"hand", "fixed"}));
  cal->add_option("--previous", flags->opt.previous_path, "The cell's current calibration file, to report the change");
  cal->add_option("--out", flags->opt.out_path, "Write the new calibration file (YAML, with provenance)");
  cal->add_flag("--json", flags->opt.json, "Print the result as JSON");
  cal->add_flag("--refit", flags->opt.solver.refit_without_outliers, "Remove flagged outliers and solve again");
  cal->add_option("--loss", flags->loss, "Robust loss: cauchy (default), huber or none")
      ->check(CLI::IsMember({"none", "huber", "cauchy"}));
  cal->add_option("--loss-scale", flags->opt.solver.loss_scale,
                  "Robust loss scale in units of the stated noise (default 5)")
      ->check(kPositive);
  cal->add_option("--rotation-noise-deg", flags->rotation_noise,
                  "Measurement noise of the target's rotation, deg: one value or x,y,z in the sensor frame (default 0.05)");
  cal->add_option("--translation-noise-mm", flags->translation_noise,
                  "Measurement noise of the target's position, mm: one value or x,y,z in the sensor frame (default 0.5)");
  cal->add_option("--outlier-threshold", flags->opt.solver.outlier_threshold,
                  "Flag poses whose normalised residual exceeds this (default 6)")
      ->check(kPositive);
  cal->add_option("--min-motion-rotation-deg", flags->opt.solver.min_motion_rotation_deg,
                  "Motions rotating less than this carry no rotation information (default 5)")
      ->check(kPositive);
  cal->add_option("--date", flags->opt.date, "Provenance date to record (default: now, UTC)");
  cal->add_option("--from-scans", flags->from_scans,
                  "Calibrate without a target from production scans (a scan folder or dataset, or a BOP split): the "
                  "bin of --cell registered in each");
  cal->add_option("--cell", flags->cell, "Cell file (with --from-scans: its bin, its calibration to start from)");
  cal->add_option("--mapping", flags->mapping, "BOP object mapping for --from-scans (default: found in the dataset)");
  cal->add_option("--max-scans", flags->max_scans, "Use at most this many scans (default: all)")->check(kPositive);
  cal->add_option("--bin-translation-std-mm", flags->bin_translation_std_mm,
                  "How well the cell file knows the bin's position (default 1 mm)")
      ->check(kPositive);
  cal->add_option("--bin-rotation-std-deg", flags->bin_rotation_std_deg,
                  "How well the cell file knows the bin's orientation (default 0.1 deg)")
      ->check(kPositive);
  add_robot_flags(cal, &flags->robot);
  cal->callback([cal, flags, &ctx, &runner] {
    if (!cal->get_subcommands().empty()) return;  // a subcommand set its own runner
    runner = [flags, &ctx] {
      CalibrateCommandOptions o = flags->opt;
      o.mount = parse_mount(flags->mount);
      o.solver.loss = parse_robust_loss(flags->loss, "--loss");
      o.solver.rotation_noise_deg = parse_axis_values(flags->rotation_noise, "--rotation-noise-deg");
      o.solver.translation_noise_mm = parse_axis_values(flags->translation_noise, "--translation-noise-mm");
      if (!flags->from_scans.empty()) return run_calibrate_from_scans(*flags, o, ctx);
      if (o.poses_path.empty()) {
        throw InputError("calibrate", "--poses",
                         "a pose log is required (--poses FILE.csv), or --from-scans DIR, or a subcommand (stations, "
                         "check)");
      }
      return run_calibrate(o, ctx.out, ctx.err);
    };
  });

  auto ck = std::make_shared<CheckFlags>();
  CLI::App* chk = cal->add_subcommand(
      "check", "Has the sensor moved? The mount the scans show (the bin registered in each) against --previous; exit 1 "
               "when it moved");
  chk->add_option("--from-scans", ck->from_scans, "Production scans (a scan folder or dataset, or a BOP split)")->required();
  chk->add_option("--cell", ck->cell, "Cell file (its bin)")->required();
  chk->add_option("--previous", ck->previous, "The calibration in use")->required();
  chk->add_option("--mapping", ck->mapping, "BOP object mapping (default: found in the dataset)");
  chk->add_option("--max-scans", ck->max_scans, "Use at most this many scans (default: all)")->check(kPositive);
  chk->add_option("--threshold", ck->opt.threshold,
                  "Mahalanobis distance (6-D) beyond which a change is significant (default 6)")
      ->check(kPositive);
  chk->add_option("--min-translation-mm", ck->opt.min_translation_mm, "Smallest move reported (default 0.3 mm)")
      ->check(kNonNegative);
  chk->add_option("--min-rotation-deg", ck->opt.min_rotation_deg, "Smallest turn reported (default 0.05 deg)")
      ->check(kNonNegative);
  chk->add_flag("--json", ck->json, "Print the result as JSON");
  add_robot_flags(chk, &ck->robot);
  chk->callback([ck, &ctx, &runner] { runner = [ck, &ctx] { return run_check(*ck, ctx); }; });

  auto st = std::make_shared<StationFlags>();
  CLI::App* sta = cal->add_subcommand(
      "stations",
      "Plan the robot stops of a calibration: views of the target chosen for the smallest predicted uncertainty, "
      "reachable and collision-free, as a planned tour; --out writes the pose-log template");
  sta->add_option("--cell", st->cell, "Cell file")->required();
  add_robot_flags(sta, &st->robot);
  sta->add_option("--target", st->target,
                  "Target pose base_from_target \"x y z qw qx qy qz\" (default: the bin's floor centre)");
  sta->add_option("--count", st->opt.count, "Number of stations (default 20)")->check(CLI::Range(3, 500));
  sta->add_option("--pool", st->opt.pool, "Candidate views drawn (default 1000)")->check(CLI::Range(3, 100000));
  sta->add_option("--seed", st->opt.seed, "Seed of the candidate pool (default 1)");
  sta->add_option("--max-tilt-deg", st->opt.max_tilt_deg, "Tilt of the views about sensor x and y (default 35)")
      ->check(CLI::Range(0.0, 60.0));
  sta->add_option("--max-yaw-deg", st->opt.max_yaw_deg, "Turn about the viewing axis (default 90)")
      ->check(CLI::Range(0.0, 180.0));
  sta->add_option("--rotation-noise-deg", st->rotation_noise,
                  "Stated measurement noise of the target's rotation, deg (default 0.05)");
  sta->add_option("--translation-noise-mm", st->translation_noise,
                  "Stated measurement noise of the target's position, mm (default 0.5)");
  sta->add_flag("--random", st->random, "Draw the stations at random from the usable views (a baseline)");
  sta->add_option("--out", st->out, "Write the pose-log template CSV (joints and flange poses; target poses to fill in)");
  sta->add_flag("--json", st->json, "Print the plan as JSON");
  sta->callback([st, &ctx, &runner] { runner = [st, &ctx] { return run_stations(*st, ctx); }; });

  auto synth = std::make_shared<SyntheticFlags>();
  CLI::App* gen = app.add_subcommand("calibration-synthetic", "Write a synthetic pose log with a known calibration");
  gen->group("");  // hidden: a tool for tests and benchmarks
  gen->add_option("--out", synth->opt.out_path, "Pose log CSV to write")->required();
  gen->add_option("--poses", synth->opt.log.poses, "Number of poses (default 20)")->check(CLI::Range(1, 100000));
  gen->add_option("--seed", synth->opt.log.seed, "Random seed (default 1)");
  gen->add_option("--mount", synth->mount, "hand or fixed")->check(CLI::IsMember({"hand", "fixed"}));
  gen->add_option("--motion", synth->motion, "general, translation or single-axis")
      ->check(CLI::IsMember({"general", "translation", "single-axis"}));
  gen->add_option("--rotation-noise-deg", synth->opt.log.rotation_noise_deg, "Sensor rotation noise, deg per axis")
      ->check(kNonNegative);
  gen->add_option("--translation-noise-mm", synth->opt.log.translation_noise_mm, "Sensor position noise, mm per axis")
      ->check(kNonNegative);
  gen->add_option("--robot-rotation-noise-deg", synth->opt.log.robot_rotation_noise_deg, "Flange rotation noise, deg")
      ->check(kNonNegative);
  gen->add_option("--robot-translation-noise-mm", synth->opt.log.robot_translation_noise_mm, "Flange position noise, mm")
      ->check(kNonNegative);
  gen->add_option("--outliers", synth->opt.log.outlier_fraction, "Share of poses with gross errors, 0..1")
      ->check(CLI::Range(0.0, 1.0));
  gen->add_option("--max-tilt-deg", synth->opt.log.max_tilt_deg, "Tilt about sensor x and y, deg (default 25)")
      ->check(kNonNegative);
  gen->add_flag("--json", synth->opt.json, "Print the truth as JSON");
  gen->callback([synth, &ctx, &runner] {
    runner = [synth, &ctx] {
      SyntheticCommandOptions o = synth->opt;
      o.log.mount = parse_mount(synth->mount);
      o.log.motion = parse_synthetic_motion(synth->motion, "--motion");
      return run_synthetic_log(o, ctx.out);
    };
  });
}

}  // namespace binpick::cli
