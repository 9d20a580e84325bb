// CLI commands of the experiment layer:
//   binpick experiment --cell CELL [--object OBJ] [--seed S] [--baseline-attempts N]
//       [--ab-attempts M] [--policy P] [--n-crit K] [--levels L] [--fallback F] [--paired N]
//       [--online P [--online-attempts N]] [--approach-ab N]
//       [--threads T] [--log LOG]
//       [--report report.html] [--json] [--quiet]
//       [--miscalibrate "dx_mm,dy_mm,dz_mm,rx_deg,ry_deg,rz_deg"]
//       [--run NAME] [--shard K/N | --shards N [--merge]] [--shard-wait S] [--migrate]
//   binpick demo [--out DIR] [--threads T] ...: platform 1's experiment at full size.
//   binpick maintenance --cell CELL --miscalibrate "dx_mm,dy_mm,dz_mm,rx_deg,ry_deg,rz_deg"
//       [--attempts K] [--stations N] [--out DIR] [--json] ...: the maintenance story.
#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <map>
#include <optional>
#include <ostream>
#include <set>
#include <sstream>
#include <thread>

#include "binpick/core/error.h"
#include "binpick/experiment/experiment.h"
#include "binpick/version.h"
#if __has_include("binpick/experiment/report.h")
#include "binpick/experiment/report.h"
#define BINPICK_HAS_REPORT 1
#endif
#include "cli/cli.h"
#include "learning/learning_programs.h"

namespace binpick::cli {
namespace {

struct ExperimentArgs {
  RobotFlags robot;
  std::string cell, object, objects, log, report;
  std::uint64_t seed = 1;
  int baseline_attempts = -1, ab_attempts = -1, threads = 1, levels = 0;
  std::string policy = "highest_priority";
  std::string object_order = "expected_success";
  std::string fallback = "level";
  int paired = -1;
  bool per_class = false;
  std::string online;
  int online_attempts = -1;
  int approach_ab = 0;
  double guard_margin = -1;  // thompson: < 0 unguarded
  double guard_confidence = 0;  // thompson: 0 off
  bool level_prior = false;  // thompson: priors follow the priority level's success
  int relearn_every = 0;     // relearn: attempts between its updates (0: the policy's default)
  double n_crit = 10;
  bool json = false, quiet = false;
  std::string miscalibrate;  // empty: the true mount is the cell's file
  // Sharded runs: --run NAME, --shard K/N, --shards N, --merge, --migrate, --shard-wait.
  std::string run, shard;
  int shards = 1;
  bool merge = false, migrate = false;
  double shard_wait_s = 3600;
  // The wall-clock planning bounds (0: experiment_plan_options()'s); the deterministic
  // state-check budgets decide a healthy run, these only stop a runaway one.
  double budget_ms = 0, grasp_budget_ms = 0;
};

// The maintenance run's own flags.
struct MaintenanceArgs {
  int attempts = 300, stations = 20;
  std::string method = "target";
  int scans = 50, watch_scans = 20;
  std::string out = "maintenance";
  double noise_mm = 0.3, noise_deg = 0.05, robot_noise_mm = 0.1, robot_noise_deg = 0.01, outliers = 0;
  std::string date;
};

// The progress text of an experiment: the phase and the success rates so far.
std::string progress_text(const ExperimentProgress& p) {
  auto rate = [](int s, int t) { return t > 0 ? double(s) / t : 0.0; };
  char buf[200];
  if (!p.other_label.empty()) {
    std::snprintf(buf, sizeof buf, "%s  baseline %.3f (%d)  %s %.3f (%d)", p.label.c_str(),
                  rate(p.baseline_successes, p.baseline_trials), p.baseline_trials, p.other_label.c_str(),
                  rate(p.updated_successes, p.updated_trials), p.updated_trials);
  } else if (!p.label.empty()) {
    std::snprintf(buf, sizeof buf, "%s  P-hat %.3f (%d)", p.label.c_str(), rate(p.baseline_successes, p.baseline_trials),
                  p.baseline_trials);
  } else {
    std::snprintf(buf, sizeof buf, "%s  baseline %.3f (%d)  updated %.3f (%d)",
                  p.phase == ExperimentPhase::kBaseline ? "step 2" : "step 4", rate(p.baseline_successes, p.baseline_trials),
                  p.baseline_trials, rate(p.updated_successes, p.updated_trials), p.updated_trials);
  }
  return buf;
}

nlohmann::json set_json(const ProportionSummary& s) {
  return {{"label", s.label},
          {"trials", s.trials},
          {"successes", s.successes},
          {"p_hat", s.p_hat},
          {"ci95", {s.ci95_normal.lo, s.ci95_normal.hi}},
          {"ci95_wilson", {s.ci95_wilson.lo, s.ci95_wilson.hi}}};
}

nlohmann::json sensor_move_json(const SensorMove& m) {
  return {{"shift_mm", {m.shift_mm.x(), m.shift_mm.y(), m.shift_mm.z()}},
          {"tilt_deg", {m.tilt_deg.x(), m.tilt_deg.y(), m.tilt_deg.z()}}};
}

nlohmann::json pose_json(const Pose& p) {
  const Eigen::Quaterniond q(p.rotation());
  return {{"xyz", {p.translation().x(), p.translation().y(), p.translation().z()}},
          {"quat_wxyz", {q.w(), q.x(), q.y(), q.z()}}};
}

nlohmann::json z_json(const ZTest& t) {
  return {{"z", t.z}, {"p_value", t.p_value}, {"p_value_two_sided", t.p_value_two_sided}};
}

// McNemar's test of two arms on the same picks, "only_<a>" and "only_<b>" naming them.
nlohmann::json paired_json(const PairedTest& t, const std::string& a, const std::string& b) {
  return {{"pairs", t.pairs},
          {"both", t.both},
          {"only_" + a, t.only_a},
          {"only_" + b, t.only_b},
          {"neither", t.neither},
          {"per_pick", {t.p_a, t.p_b}},
          {"z", t.z},
          {"p_value", t.p_value},
          {"p_value_two_sided", t.p_value_two_sided}};
}

nlohmann::json arm_json(const ArmSummary& a) {
  nlohmann::json j;
  j["per_attempt"] = set_json(a.per_attempt);
  j["per_pick"] = set_json(a.per_pick);
  j["per_executed_grasp"] = set_json(a.per_executed);
  j["attempts_per_pick"] = a.attempts_per_pick;
  j["cycle_s"] = a.cycle_s;
  j["picks_per_hour"] = {{"value", a.picks_per_hour.value},
                         {"ci95", {a.picks_per_hour.ci95.lo, a.picks_per_hour.ci95.hi}},
                         {"picks", a.picks_per_hour.n}};
  return j;
}

// The A/B comparison as a plant manager reads it: per attempt (Table I), per pick, per
// executed grasp, each with Eq. (4), the pick-clustered test, then the paired run.
void print_views(const ExperimentResult& r, std::ostream& out) {
  char buf[640];  // the online line is the longest
  out << "\n                         baseline                 " << r.updated.priority_set << "\n";
  auto row = [&](const char* name, const ProportionSummary& a, const ProportionSummary& b, const ZTest& z) {
    std::snprintf(buf, sizeof buf, "%-22s %5lld/%-5lld = %.3f      %5lld/%-5lld = %.3f      z = %6.2f  p = %.4f\n", name,
                  static_cast<long long>(a.successes), static_cast<long long>(a.trials), a.p_hat,
                  static_cast<long long>(b.successes), static_cast<long long>(b.trials), b.p_hat, z.z, z.p_value);
    out << buf;
  };
  row("per attempt (Eq. 1)", r.baseline_arm.per_attempt, r.updated_arm.per_attempt, r.z_test);
  row("per pick", r.baseline_arm.per_pick, r.updated_arm.per_pick, r.z_per_pick);
  row("per executed grasp", r.baseline_arm.per_executed, r.updated_arm.per_executed, r.z_per_executed);
  std::snprintf(buf, sizeof buf, "attempts per pick      %.2f                     %.2f\n", r.baseline_arm.attempts_per_pick,
                r.updated_arm.attempts_per_pick);
  out << buf;
  std::snprintf(buf, sizeof buf, "cycle time (s)         %.2f                     %.2f\n", r.baseline_arm.cycle_s,
                r.updated_arm.cycle_s);
  out << buf;
  auto pph = [](const RatioEstimate& e) {
    char b[64];
    std::snprintf(b, sizeof b, "%.0f [%.0f; %.0f]", e.value, e.ci95.lo, e.ci95.hi);
    return std::string(b);
  };
  std::snprintf(buf, sizeof buf, "picks per hour         %-24s %s\n", pph(r.baseline_arm.picks_per_hour).c_str(),
                pph(r.updated_arm.picks_per_hour).c_str());
  out << buf;
  std::snprintf(buf, sizeof buf,
                "per attempt, pick-clustered SE %.4f / %.4f (binomial %.4f / %.4f): z = %.2f, p = %.4f\n",
                r.clustered.se_a, r.clustered.se_b, r.clustered.binomial_se_a, r.clustered.binomial_se_b, r.clustered.z,
                r.clustered.p_value);
  out << buf;
  if (r.online.attempts > 0) {
    const OnlineEvaluation& e = r.online;
    const PairedTest& t = e.per_pick_paired;
    std::snprintf(buf, sizeof buf,
                  "learning in production (%s from scratch, %d attempts, against the frozen baseline on the same "
                  "piles): per attempt %.3f -> %.3f (p = %.4f), per pick %.3f -> %.3f (only baseline %lld, only %s "
                  "%lld: McNemar p = %.4f); per-pick gap so far worst %+.3f, last %+.3f, after the first third of the "
                  "attempts %+.3f (%d picks)\n",
                  e.policy.c_str(), e.attempts, e.frozen.per_attempt.p_hat, e.online.per_attempt.p_hat,
                  e.z_per_attempt.p_value, t.p_a, t.p_b, static_cast<long long>(t.only_a), e.policy.c_str(),
                  static_cast<long long>(t.only_b), t.p_value, e.worst_gap, e.final_gap, e.late_gap, e.late_picks);
    out << buf;
  }
  if (r.approach_ab.per_pick.pairs > 0) {
    const ApproachComparison& c = r.approach_ab;
    const PairedTest& t = c.per_pick;
    const auto blocked = [](const std::map<std::string, int>& f) {
      int n = 0;
      for (const char* k : {"approach_blocked", "retreat_blocked"}) {
        const auto it = f.find(k);
        n += it != f.end() ? it->second : 0;
      }
      return n;
    };
    std::snprintf(buf, sizeof buf,
                  "approach planning (same piles, baseline priorities): %lld picks, straight lines alone -> searched: "
                  "per pick %.3f -> %.3f (only straight %lld, only searched %lld: McNemar p = %.4f; Eq. 4 p = %.4f), "
                  "per attempt %.3f -> %.3f (p = %.4f), approach/retreat blocked %d -> %d, picks per hour %.0f -> "
                  "%.0f\n",
                  static_cast<long long>(t.pairs), t.p_a, t.p_b, static_cast<long long>(t.only_a),
                  static_cast<long long>(t.only_b), t.p_value, c.z_per_pick.p_value, c.straight.per_attempt.p_hat,
                  c.searched.per_attempt.p_hat, c.z_per_attempt.p_value, blocked(c.straight_failures),
                  blocked(c.searched_failures), c.straight.picks_per_hour.value, c.searched.picks_per_hour.value);
    out << buf;
  }
  if (r.paired.per_pick.pairs > 0) {
    const PairedTest& t = r.paired.per_pick;
    std::snprintf(buf, sizeof buf,
                  "paired picks (common random numbers): %lld pairs, per pick %.3f -> %.3f (only baseline %lld, only "
                  "%s %lld): McNemar z = %.2f, p = %.4f; per attempt %.3f -> %.3f\n",
                  static_cast<long long>(t.pairs), t.p_a, t.p_b, static_cast<long long>(t.only_a),
                  r.updated.priority_set.c_str(), static_cast<long long>(t.only_b), t.z, t.p_value,
                  r.paired.baseline.per_attempt.p_hat, r.paired.updated.per_attempt.p_hat);
    out << buf;
  }
}

void print_table(const ExperimentResult& r, std::ostream& out) {
  out << "\n";
  learning_cli::print_table_i(out, r.baseline_stats, r.updated_stats, r.z_test);
  print_views(r, out);
  char buf[256];
  std::snprintf(buf, sizeof buf, "autocorrelation of the A/B outcomes: Ljung-Box Q = %.3f over %d lags, p = %.4f%s\n",
                r.autocorrelation.q, r.autocorrelation.lags, r.autocorrelation.p_value,
                r.autocorrelation.p_value < 0.05 ? " (outcomes look correlated: treat the z-test with care)" : "");
  out << buf;
  std::snprintf(buf, sizeof buf, "learning batch (step 2): %lld attempts, P-hat %.3f; N_crit = %g, fallback %s\n",
                static_cast<long long>(r.learning_batch.trials), r.learning_batch.p_hat, r.n_crit, r.fallback.c_str());
  out << buf;
}

// The part to pick: --object, else the platform's own.
ObjectModel load_experiment_object(const ExperimentArgs& a, const Cell& cell, std::vector<std::string>* warnings) {
  std::string object_name = a.object;
  if (object_name.empty()) {
    if (paper_platform(cell) == 1) object_name = "t_part";
    else if (paper_platform(cell) == 2) object_name = "bent_sheet";
    else throw InputError("--object", "", "cell '" + cell.name + "' has no default part: name one with --object");
  }
  ObjectModel object = load_object_model(find_object_file(object_name, object_search_dirs(a.cell, a.objects)), warnings);
  check_grasp_tools(object.grasps, cell.tool.tcp_names(), object.grasps_path);
  return object;
}

// What the cell loaded from the files its cell file names (the URDF and its meshes, the
// SRDF, the calibration), by value, so that the run id follows their contents and not
// their paths: the chain's joints and limits, every collision shape (a mesh by its
// counts, bounds and vertex sum), the disabled pairs and the sensor's pose.
void model_key(std::ostream& key, const Cell& cell) {
  const auto pose = [&key](const Pose& p) {
    for (int i = 0; i < 12; ++i) key << " " << p.matrix()(i % 3, i / 3);
  };
  const auto shapes = [&](const std::vector<PlacedShape>& list) {
    for (const PlacedShape& s : list) {
      key << "|shape " << s.name << " " << s.shape.index();
      pose(s.parent_from_shape);
      if (const auto* b = std::get_if<Box>(&s.shape)) key << " " << b->size.transpose();
      if (const auto* c = std::get_if<Cylinder>(&s.shape)) key << " " << c->radius << " " << c->length;
      if (const auto* k = std::get_if<Capsule>(&s.shape)) key << " " << k->radius << " " << k->length;
      if (const auto* r = std::get_if<Sphere>(&s.shape)) key << " " << r->radius;
      if (const auto* m = std::get_if<Mesh>(&s.shape); m && m->mesh) {
        Eigen::AlignedBox3d box;
        Eigen::Vector3d sum = Eigen::Vector3d::Zero();
        for (const Eigen::Vector3d& v : m->mesh->vertices) {
          box.extend(v);
          sum += v;
        }
        key << " " << m->convex << " " << m->mesh->vertices.size() << " " << m->mesh->triangles.size() << " "
            << sum.transpose();
        if (!box.isEmpty()) key << " " << box.min().transpose() << " " << box.max().transpose();
      }
    }
  };
  const KinematicChain& chain = *cell.robot;
  for (size_t i = 0; i < chain.joints().size(); ++i) {
    const JointInfo& j = chain.joints()[i];
    const ChainJoint& c = chain.chain_joints()[i];
    key << "|joint " << j.name << " " << static_cast<int>(j.type) << " " << j.lower << " " << j.upper << " "
        << j.max_velocity << " " << j.max_acceleration << " " << c.axis.transpose();
    pose(c.prev_from_joint);
  }
  for (const LinkInfo& l : chain.links()) {
    key << "|link " << l.name << " " << l.moving << " " << l.frame_only;
    shapes(l.collision);
  }
  key << "|tool";
  shapes(cell.tool.collision);
  key << "|static";
  shapes(cell.static_geometry);
  if (cell.srdf) {
    for (const DisabledCollision& d : cell.srdf->disabled) key << "|disabled " << d.link1 << " " << d.link2;
  }
  key << "|sensor " << static_cast<int>(cell.sensor.calibration.mount);
  pose(cell.sensor.calibration.sensor_pose);
}

// The run id of an experiment: its name (--run, default "<cell>-<object>-s<seed>") and a
// hash of what decides its records (this binpick's version, the cell file and what it
// loaded from the files it names (model_key), the part's grasps, mass, symmetry and
// mesh bounds, the options, the shard count and the threads per shard), so that two
// different experiments, or two splits of one, never share an id even under one name,
// and every shard of one computes the same on any machine (nothing machine-specific,
// such as package paths, goes in).
std::string experiment_run_id(const ExperimentArgs& a, const Cell& cell, const ObjectModel& object, int shards) {
  std::ostringstream key;
  key.precision(17);
  std::error_code ec;
  if (std::filesystem::is_regular_file(a.cell, ec)) {
    std::ifstream in(a.cell, std::ios::binary);
    key << in.rdbuf();
  }
  model_key(key, cell);
  key << "|cell " << cell.name << "|object " << object.name << "|grasps " << format_grasp_database(object.grasps)
      << "|seed " << a.seed << "|attempts " << a.baseline_attempts << " " << a.ab_attempts << "|policy " << a.policy
      << "|order " << a.object_order << "|n_crit " << a.n_crit << "|levels " << a.levels << "|fallback " << a.fallback
      << "|per_class " << a.per_class << "|guard " << a.guard_margin << "|level_prior " << a.level_prior;
  if (a.guard_confidence != 0) key << "|guard_confidence " << a.guard_confidence;  // older run ids unchanged
  if (a.relearn_every != 0) key << "|relearn_every " << a.relearn_every;
  key << "|miscalibrate " << a.miscalibrate << "|collision " << a.robot.collision
      << "|missing_meshes " << a.robot.allow_missing_meshes << "|mass " << object.mass_kg << "|symmetry "
      << object.symmetry << "|mesh " << object.mesh_min().transpose() << " " << object.mesh_max().transpose()
      << "|version " << kVersion << "|shards " << shards << "|threads " << a.threads << "|budgets " << a.budget_ms
      << " " << a.grasp_budget_ms;
  const std::string name = a.run.empty() ? cell.name + "-" + object.name + "-s" + std::to_string(a.seed) : a.run;
  return name + "-" + derived_record_uid(key.str()).substr(0, 8);
}

// "K/N" of --shard: shard K (from 0) of N.
void parse_shard(const std::string& text, int* shard, int* shards) {
  char tail = 0;
  if (std::sscanf(text.c_str(), "%d/%d%c", shard, shards, &tail) != 2 || *shards < 1 || *shard < 0 ||
      *shard >= *shards || text != std::to_string(*shard) + "/" + std::to_string(*shards)) {
    throw InputError("--shard", "", "expected K/N with 0 <= K < N (shards are numbered from 0), got '" + text + "'");
  }
}

// The command line of one shard of a local pool: this one without the options that
// belong to the whole run, with --shard K/N.
std::vector<std::string> shard_command(const std::vector<std::string>& argv, int shard, int shards) {
  const std::set<std::string> with_value = {"--shards", "--report"}, flags = {"--json", "--quiet"};
  std::vector<std::string> out = {"/proc/self/exe"};
  for (size_t i = 1; i < argv.size(); ++i) {
    const std::string& t = argv[i];
    const std::string name = t.substr(0, t.find('='));
    if (flags.count(t)) continue;
    if (with_value.count(name)) {
      if (name == t) ++i;  // "--shards N": skip the value too
      continue;
    }
    out.push_back(t);
  }
  out.insert(out.end(), {"--shard", std::to_string(shard) + "/" + std::to_string(shards), "--quiet", "--json"});
  return out;
}

// Runs the N shards of a run as N local processes into the run's store, and waits for
// them; the progress line counts the run's attempts in the store. A failed shard stops
// the others (they would wait for its step 2) and its output is printed.
void run_shard_pool(const ExperimentArgs& a, Context& ctx, const ExperimentOptions& options, int total_attempts) {
  std::string dir_template = (std::filesystem::temp_directory_path() / "binpick-shards-XXXXXX").string();
  if (::mkdtemp(dir_template.data()) == nullptr) throw InputError("--shards", "", "cannot make a folder for the shards' output");
  const std::filesystem::path dir(dir_template);
  std::map<pid_t, int> running;  // pid -> shard
  auto stop_all = [&] {
    for (const auto& [pid, shard] : running) ::kill(pid, SIGTERM);
    for (const auto& [pid, shard] : running) ::waitpid(pid, nullptr, 0);
    std::filesystem::remove_all(dir);
  };
  for (int k = 0; k < options.shards; ++k) {
    const std::vector<std::string> cmd = shard_command(ctx.argv, k, options.shards);
    std::vector<char*> args;
    for (const std::string& c : cmd) args.push_back(const_cast<char*>(c.c_str()));
    args.push_back(nullptr);
    const std::string out_file = (dir / ("shard" + std::to_string(k) + ".out")).string();
    const pid_t parent = ::getpid();
    const pid_t pid = ::fork();
    if (pid < 0) {
      stop_all();
      throw InputError("--shards", "", "cannot start shard " + std::to_string(k) + ": fork failed");
    }
    if (pid == 0) {
      // A shard ends with the pool: killed, the pool leaves no shard behind.
      ::prctl(PR_SET_PDEATHSIG, SIGTERM);
      if (::getppid() != parent) ::_exit(127);
      const int fd = ::open(out_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      if (fd >= 0) {
        ::dup2(fd, STDOUT_FILENO);
        ::dup2(fd, STDERR_FILENO);
        ::close(fd);
      }
      ::execv(args[0], args.data());
      ::_exit(127);
    }
    running[pid] = k;
  }
  ProgressLine line(ctx.err, ::isatty(STDERR_FILENO) != 0, 50);
  std::optional<ExperienceLog> store;
  AttemptFilter of_run;
  of_run.run = options.run;
  const auto t0 = std::chrono::steady_clock::now();
  std::string failure;
  while (!running.empty()) {
    int status = 0;
    const pid_t pid = ::waitpid(-1, &status, WNOHANG);
    const auto it = running.find(pid);
    if (it != running.end()) {
      const int k = it->second;
      running.erase(it);
      if (!(WIFEXITED(status) && WEXITSTATUS(status) == 0) && failure.empty()) {
        std::ifstream in(dir / ("shard" + std::to_string(k) + ".out"));
        std::ostringstream text;
        text << in.rdbuf();
        failure = "shard " + std::to_string(k) + " of " + std::to_string(options.shards) + " failed (" +
                  (WIFEXITED(status) ? "exit code " + std::to_string(WEXITSTATUS(status))
                                     : "signal " + std::to_string(WTERMSIG(status))) +
                  "); its output:\n" + text.str();
        for (const auto& [other, _] : running) ::kill(other, SIGTERM);
      }
      continue;
    }
    if (!a.quiet) {
      try {
        if (!store) store.emplace(ExperienceLog::open(a.log, ExperienceLog::Mode::ReadOnly));
        const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        line.show(static_cast<int>(store->count(of_run)), total_attempts, elapsed,
                  std::to_string(running.size()) + " of " + std::to_string(options.shards) + " shards running");
      } catch (const InputError&) {
        store.reset();  // not made yet by the first shard, or the server is away: try again
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
  }
  if (!a.quiet) line.finish();
  std::filesystem::remove_all(dir);
  if (!failure.empty()) throw InputError(printable_location(a.log), "run '" + options.run + "'", failure);
}

int run_experiment_command(const ExperimentArgs& a, Context& ctx) {
  std::vector<std::string> warnings;
  const Cell cell = load_cell(a.cell, &warnings, a.robot.options());
  const ObjectModel object = load_experiment_object(a, cell, &warnings);

  ExperimentOptions options;
  options.seed = a.seed;
  options.baseline_attempts = a.baseline_attempts;
  options.ab_attempts = a.ab_attempts;
  options.policy = a.policy;
  options.planner.object_order = object_order_from_string(a.object_order);
  options.n_crit = a.n_crit;
  options.levels = a.levels;
  options.fallback = parse_eq3_fallback(a.fallback);
  options.paired_picks = a.paired;
  options.per_class = a.per_class;
  options.online_policy = a.online;
  options.online_attempts = a.online_attempts;
  options.approach_ab_picks = a.approach_ab;
  if ((a.guard_margin >= 0 || a.level_prior) && a.policy != "thompson" && a.online != "thompson") {
    throw InputError(a.level_prior ? "--level-prior" : "--guard-margin", "",
                     "is an option of the thompson policy: give --policy thompson or --online thompson");
  }
  const auto guardable = [](const std::string& p) { return p == "thompson" || p == "relearn"; };
  if (a.guard_confidence != 0 && !guardable(a.policy) && !guardable(a.online)) {
    throw InputError("--guard-confidence", "",
                     "is an option of the thompson and relearn policies: give --policy or --online thompson or relearn");
  }
  if (!(a.guard_confidence == 0 || (a.guard_confidence >= 0.5 && a.guard_confidence < 1))) {
    std::ostringstream got;
    got << a.guard_confidence;
    throw InputError("--guard-confidence", "", "must be 0 (off) or in [0.5, 1), got " + got.str());
  }
  if (a.relearn_every != 0 && a.policy != "relearn" && a.online != "relearn") {
    throw InputError("--relearn-every", "", "is an option of the relearn policy: give --policy relearn or --online relearn");
  }
  if (a.relearn_every != 0) options.planner.policy_options.relearn_every = a.relearn_every;
  options.planner.policy_options.guard_margin = a.guard_margin;
  options.planner.policy_options.guard_confidence = a.guard_confidence;
  options.planner.policy_options.level_prior = a.level_prior;
  options.threads = a.threads;
  if (a.budget_ms > 0) options.plan.budget_ms = a.budget_ms;
  if (a.grasp_budget_ms > 0) options.plan.grasp_budget_ms = a.grasp_budget_ms;
  options.scanner.downsample = 2;  // 320 x 240: a quarter of the rays, ample for a 5 mm map
  if (!a.miscalibrate.empty()) options.sensor_move = parse_sensor_move(a.miscalibrate, "--miscalibrate");
  ProgressLine line(ctx.err, ::isatty(STDERR_FILENO) != 0, 50);
  if (!a.quiet) {
    options.progress = [&line](const ExperimentProgress& p) { line.show(p.done, p.total, p.elapsed_s, progress_text(p)); };
  }

  // One process, one shard of a run (--shard K/N), the merge of a run's shards (--merge)
  // or a local pool of its shards and their merge (--shards N alone).
  int shard = 0, shards = a.shards;
  if (!a.shard.empty()) {
    parse_shard(a.shard, &shard, &shards);
    if (a.shards != 1 && a.shards != shards) {
      throw InputError("--shards", "", "says " + std::to_string(a.shards) + " shards, --shard " + a.shard);
    }
    if (a.merge) throw InputError("--merge", "", "merges the run's shards: give it --shards N, not --shard K/N");
  }
  const bool sharded = shards > 1 || a.merge;
  if (sharded && a.log.empty()) throw InputError("--log", "", "a sharded run needs the store its shards share");
  options.shard = shard;
  options.shards = shards;
  options.shard_wait_s = a.shard_wait_s;
  if (sharded && a.paired < 0) options.paired_picks = 0;  // not logged: no part of a sharded run
  if (!a.log.empty()) options.run = experiment_run_id(a, cell, object, shards);
  const bool pool = shards > 1 && a.shard.empty() && !a.merge;
  if (!a.shard.empty() && shards > 1 && !a.report.empty()) {
    throw InputError("--report", "", "the report is the whole run's: give it to the merge, not to a shard");
  }

  ExperimentResult r;
  if (pool || a.merge) {
    const auto t0 = std::chrono::steady_clock::now();
    options.validate();
    if (pool) {
      // The store made (or migrated) once, before the shards open it together.
      LogOpenOptions open_options;
      open_options.migrate = a.migrate;
      { ExperienceLog::open(a.log, ExperienceLog::Mode::OpenOrCreate, open_options); }
      ExperimentOptions sized = options;
      apply_paper_defaults(cell, &sized);
      run_shard_pool(a, ctx, options, sized.baseline_attempts + sized.ab_attempts);
    }
    const ExperienceLog log = ExperienceLog::open(a.log, ExperienceLog::Mode::ReadOnly);
    r = merge_experiment(cell, object, options, log);
    // The pool's wall time is the run's: its shards and the merge.
    if (pool) r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  } else {
    std::optional<ExperienceLog> log;
    if (!a.log.empty()) {
      LogOpenOptions open_options;
      open_options.migrate = a.migrate;
      // A shard shares its run's store; an unsharded run starts its own.
      log.emplace(ExperienceLog::open(a.log, shards > 1 ? ExperienceLog::Mode::OpenOrCreate : ExperienceLog::Mode::Create,
                                      open_options));
    }
    r = run_experiment(cell, object, options, log ? &*log : nullptr);
    if (shards > 1) {
      if (!a.quiet) line.finish();
      std::int64_t step2 = 0, step4 = 0;
      for (const ExperimentAttempt& x : r.attempts) (x.phase == ExperimentPhase::kBaseline ? step2 : step4) += 1;
      if (a.json) {
        ctx.out << nlohmann::json{{"run", r.run},       {"shard", shard},         {"shards", shards},
                                  {"attempts", r.attempts.size()}, {"step2_attempts", step2}, {"step4_attempts", step4},
                                  {"picks", r.picks},   {"wall_s", r.wall_s},     {"log", printable_location(a.log)}}
                       .dump(2)
                << "\n";
      } else {
        ctx.out << "shard " << shard << "/" << shards << " of run " << r.run << ": " << r.attempts.size()
                << " attempts (step 2: " << step2 << ", step 4: " << step4 << ") in " << r.picks << " picks, "
                << static_cast<int>(r.wall_s) << " s, into " << printable_location(a.log)
                << "\nthe whole run's results: the same command with --merge --shards " << shards
                << " instead of --shard\n";
      }
      return kOk;
    }
  }
  if (!a.quiet) line.finish();
#ifdef BINPICK_HAS_REPORT
  if (!a.report.empty()) write_experiment_report(r, object, a.report);
#else
  if (!a.report.empty()) throw InputError("--report", "", "this build has no report writer");
#endif

  nlohmann::json timings;
  const std::pair<const char*, const std::vector<double>*> stages[] = {
      {"pile", &r.timings.pile_ms},     {"scan", &r.timings.scan_ms},         {"estimate", &r.timings.estimate_ms},
      {"map", &r.timings.map_ms},       {"filter", &r.timings.filter_ms},     {"plan", &r.timings.plan_ms},
      {"validate", &r.timings.validate_ms}, {"outcome", &r.timings.outcome_ms}, {"total", &r.timings.total_ms}};
  for (const auto& [name, v] : stages) timings[name] = {{"median_ms", percentile(*v, 0.5)}, {"p95_ms", percentile(*v, 0.95)}};
  const nlohmann::json checks = {{"median", percentile(r.timings.state_checks, 0.5)},
                                 {"p95", percentile(r.timings.state_checks, 0.95)},
                                 {"max", percentile(r.timings.state_checks, 1.0)},
                                 {"pick_budget", options.plan.check_budget},
                                 {"grasp_budget", options.plan.grasp_check_budget}};
  if (a.json) {
    nlohmann::json j;
    j["cell"] = r.cell;
    j["object"] = r.object;
    j["policy"] = r.policy;
    j["object_order"] = a.object_order;
    j["seed"] = r.seed;
    j["n_crit"] = r.n_crit;
    j["baseline"] = set_json(r.baseline_stats);
    j["updated"] = set_json(r.updated_stats);
    j["learning_batch"] = set_json(r.learning_batch);
    j["z"] = r.z_test.z;
    j["p_value"] = r.z_test.p_value;
    j["fallback"] = r.fallback;
    j["per_class"] = a.per_class;
    j["views"] = {{"baseline", arm_json(r.baseline_arm)},
                  {"updated", arm_json(r.updated_arm)},
                  {"z_per_pick", z_json(r.z_per_pick)},
                  {"z_per_executed_grasp", z_json(r.z_per_executed)},
                  {"clustered", {{"z", r.clustered.z},
                                 {"p_value", r.clustered.p_value},
                                 {"se", {r.clustered.se_a, r.clustered.se_b}},
                                 {"binomial_se", {r.clustered.binomial_se_a, r.clustered.binomial_se_b}}}}};
    if (r.paired.per_pick.pairs > 0) {
      nlohmann::json& p = j["paired"] = paired_json(r.paired.per_pick, "baseline", "updated");
      p["baseline"] = arm_json(r.paired.baseline);
      p["updated"] = arm_json(r.paired.updated);
    }
    if (r.approach_ab.per_pick.pairs > 0) {
      const ApproachComparison& c = r.approach_ab;
      nlohmann::json& p = j["approach_ab"] = paired_json(c.per_pick, "straight", "searched");
      p["z_per_pick"] = z_json(c.z_per_pick);
      p["z_per_attempt"] = z_json(c.z_per_attempt);
      p["straight"] = arm_json(c.straight);
      p["searched"] = arm_json(c.searched);
      p["straight_failures"] = c.straight_failures;
      p["searched_failures"] = c.searched_failures;
    }
    if (!r.merged) j["state_checks_per_pick"] = checks;
    if (r.online.attempts > 0) {
      nlohmann::json gap = nlohmann::json::array();
      for (const auto& [k, g] : r.online.gap) gap.push_back({k, g});
      j["online"] = {{"policy", r.online.policy},
                     {"attempts", r.online.attempts},
                     {"frozen", arm_json(r.online.frozen)},
                     {"online", arm_json(r.online.online)},
                     {"z_per_attempt", z_json(r.online.z_per_attempt)},
                     {"z_per_pick", z_json(r.online.z_per_pick)},
                     {"paired", paired_json(r.online.per_pick_paired, "baseline", "online")},
                     {"worst_gap", r.online.worst_gap},
                     {"late_gap", r.online.late_gap},
                     {"late_picks", r.online.late_picks},
                     {"final_gap", r.online.final_gap},
                     {"gap", gap}};
    }
    j["autocorrelation_p"] = r.autocorrelation.p_value;
    j["autocorrelation_q"] = r.autocorrelation.q;
    j["failure_reasons"] = r.failure_reasons;
    if (!r.merged) j["timings"] = timings;
    j["attempts"] = r.attempts.size();
    j["picks"] = r.picks;
    if (!r.run.empty()) j["run"] = r.run;
    if (sharded) {
      j["shards"] = r.shards;
      j["merged"] = r.merged;
    }
    j["wall_s"] = r.wall_s;
    if (!a.miscalibrate.empty()) j["sensor_move"] = sensor_move_json(options.sensor_move);
    j["warnings"] = warnings;
    if (!a.log.empty()) j["log"] = printable_location(a.log);
    if (!a.report.empty()) j["report"] = a.report;
    ctx.out << j.dump(2) << "\n";
    return kOk;
  }
  for (const auto& w : warnings) ctx.out << "warning: " << w << "\n";
  if (!a.miscalibrate.empty()) {
    ctx.out << "miscalibrated: the sensor sits at the cell's file moved by " << a.miscalibrate
            << " (mm, mm, mm, deg, deg, deg); the cell plans with its file\n";
  }
  ctx.out << "experiment: " << r.cell << ", " << r.object << ", policy " << r.policy << ", object order " << a.object_order
          << ", seed " << r.seed << ", "
          << r.attempts.size() << " attempts in " << r.picks << " picks, " << static_cast<int>(r.wall_s) << " s\n";
  if (sharded) {
    ctx.out << "merged from the store: run " << r.run << ", " << r.shards << " shards of " << a.threads
            << " workers (stage times are the shards' own)\n";
  }
  print_table(r, ctx.out);
  ctx.out << "\nfailure reasons:";
  for (const auto& [reason, n] : r.failure_reasons) ctx.out << " " << reason << " " << n;
  if (r.merged) {
    ctx.out << "\nper-stage times and state checks: each shard's own output (not kept in the store)\n";
  } else {
    ctx.out << "\nper pick (median / p95 ms):";
    for (const auto& [name, v] : stages) {
      char buf[64];
      std::snprintf(buf, sizeof buf, " %s %.1f/%.1f", name, percentile(*v, 0.5), percentile(*v, 0.95));
      ctx.out << buf;
    }
    ctx.out << "\n";
    char buf[200];
    std::snprintf(buf, sizeof buf,
                  "state checks per pick: median %.0f, p95 %.0f, max %.0f (budget %zu per pick, %zu per grasp)\n",
                  percentile(r.timings.state_checks, 0.5), percentile(r.timings.state_checks, 0.95),
                  percentile(r.timings.state_checks, 1.0), options.plan.check_budget, options.plan.grasp_check_budget);
    ctx.out << buf;
  }
  if (!a.log.empty()) ctx.out << "experience log: " << printable_location(a.log) << " (run " << r.run << ")\n";
  if (!a.report.empty()) ctx.out << "report: " << a.report << "\n";
  return kOk;
}

int run_maintenance_command(const ExperimentArgs& a, const MaintenanceArgs& m, Context& ctx) {
  std::vector<std::string> warnings;
  const Cell cell = load_cell(a.cell, &warnings, a.robot.options());
  const ObjectModel object = load_experiment_object(a, cell, &warnings);

  ExperimentOptions options;
  options.seed = a.seed;
  options.policy = a.policy;
  options.threads = a.threads;
  options.scanner.downsample = 2;  // as `binpick experiment`
  MaintenanceOptions mo;
  mo.attempts = m.attempts;
  if (a.miscalibrate.empty()) throw InputError("--miscalibrate", "", "a maintenance run needs the sensor's move");
  mo.sensor_move = parse_sensor_move(a.miscalibrate, "--miscalibrate");
  mo.routine.stations = m.stations;
  mo.routine.seed = a.seed;
  mo.routine.translation_noise_mm = m.noise_mm;
  mo.routine.rotation_noise_deg = m.noise_deg;
  mo.routine.robot_translation_noise_mm = m.robot_noise_mm;
  mo.routine.robot_rotation_noise_deg = m.robot_noise_deg;
  mo.routine.outlier_fraction = m.outliers;
  mo.method = recalibration_method_from_string(m.method);
  mo.scans = m.scans;
  mo.watch_scans = m.watch_scans;
  mo.date = m.date;
  if (m.out.empty()) throw InputError("--out", "", "must name a folder");
  std::filesystem::create_directories(m.out);
  mo.poses_path = (std::filesystem::path(m.out) / "calibration_poses.csv").string();
  mo.calibration_path = (std::filesystem::path(m.out) / (cell.name + ".calib.yaml")).string();
  ProgressLine line(ctx.err, ::isatty(STDERR_FILENO) != 0, 50);
  if (!a.quiet) {
    options.progress = [&line](const ExperimentProgress& p) { line.show(p.done, p.total, p.elapsed_s, progress_text(p)); };
  }

  const MaintenanceResult r = run_maintenance(cell, object, options, mo);
  if (!a.quiet) line.finish();
  const bool solved = r.calibration.status == HandEyeStatus::Solved;
  const MaintenancePhase* phases[] = {&r.before, &r.moved, &r.recalibrated, &r.exact};

  if (a.json) {
    nlohmann::json j;
    j["cell"] = r.cell;
    j["object"] = r.object;
    j["policy"] = r.policy;
    j["seed"] = r.seed;
    j["attempts_per_phase"] = m.attempts;
    j["sensor_move"] = sensor_move_json(mo.sensor_move);
    j["file_error"] = {{"translation_mm", r.moved_translation_mm}, {"rotation_deg", r.moved_rotation_deg}};
    nlohmann::json reasons;
    for (const MaintenancePhase* p : phases) {
      if (p->stats.trials > 0) j[p->name] = set_json(p->stats);
      else j[p->name] = nullptr;
      reasons[p->name] = p->failure_reasons;
    }
    j["failure_reasons"] = reasons;
    nlohmann::json c;
    c["status"] = to_string(r.calibration.status);
    c["message"] = r.calibration.message;
    c["method"] = r.method;
    if (mo.method == RecalibrationMethod::kScans) {
      c["scans"] = r.scans;
      c["scans_used"] = r.scans_used;
      j["drift_watch"] = {{"quiet_scans", r.watch_quiet_scans},
                          {"false_alarms", r.watch_false_alarms},
                          {"flagged_after_scans", r.watch_flagged_after},
                          {"sentence", r.watch_sentence}};
    } else {
      c["stations"] = r.stations;
      c["candidates"] = r.candidates;
      c["outliers_given"] = r.routine_outlier_ids;
    }
    c["outliers_flagged"] = r.calibration.outlier_ids;
    c["true_flange_from_sensor"] = pose_json(r.true_flange_from_sensor);
    if (solved) {
      c["flange_from_sensor"] = pose_json(r.recalibrated_flange_from_sensor);
      c["error"] = {{"translation_mm", r.error_translation_mm}, {"rotation_deg", r.error_rotation_deg}};
      const auto& rs = r.calibration.rotation_std_deg;
      const auto& ts = r.calibration.translation_std_mm;
      c["rotation_std_deg"] = {rs.x(), rs.y(), rs.z()};
      c["translation_std_mm"] = {ts.x(), ts.y(), ts.z()};
      c["residual_rms_translation_mm"] = r.calibration.stats.rms_translation_mm;
      c["residual_rms_rotation_deg"] = r.calibration.stats.rms_rotation_deg;
    }
    c["warnings"] = r.calibration.warnings;
    j["calibration"] = c;
    j["drop"] = z_json(r.drop);
    j["recovery"] = z_json(r.recovery);
    j["residual"] = z_json(r.residual);
    j["gap"] = z_json(r.gap);
    if (mo.method == RecalibrationMethod::kTarget) j["poses"] = mo.poses_path;
    if (solved) j["calibration_file"] = mo.calibration_path;
    j["timings"] = {{"before_s", r.before.wall_s}, {"moved_s", r.moved.wall_s}, {"routine_s", r.routine_s},
                    {"recalibrated_s", r.recalibrated.wall_s}, {"exact_s", r.exact.wall_s}};
    j["wall_s"] = r.wall_s;
    j["warnings"] = warnings;
    ctx.out << j.dump(2) << "\n";
    return solved ? kOk : 1;
  }
  for (const auto& w : warnings) ctx.out << "warning: " << w << "\n";
  char buf[320];
  ctx.out << "maintenance: " << r.cell << ", " << r.object << ", policy " << r.policy << ", seed " << r.seed << ", "
          << m.attempts << " attempts per phase, " << static_cast<int>(r.wall_s) << " s\n";
  std::snprintf(buf, sizeof buf, "sensor moved by %s (mm, mm, mm, deg, deg, deg): the cell's file is off by %.2f mm / %.3f deg\n\n",
                a.miscalibrate.c_str(), r.moved_translation_mm, r.moved_rotation_deg);
  ctx.out << buf;
  ctx.out << "phase          attempts  successes  P-hat   95% CI\n";
  for (const MaintenancePhase* p : phases) {
    if (p->stats.trials == 0) {
      std::snprintf(buf, sizeof buf, "%-13s  not run (no calibration)\n", p->name.c_str());
    } else {
      std::snprintf(buf, sizeof buf, "%-13s  %8lld  %9lld  %.3f  [%.3f, %.3f]\n", p->name.c_str(),
                    static_cast<long long>(p->stats.trials), static_cast<long long>(p->stats.successes), p->stats.p_hat,
                    p->stats.ci95_normal.lo, p->stats.ci95_normal.hi);
    }
    ctx.out << buf;
  }
  std::snprintf(buf, sizeof buf, "\ndrop (moved vs before): z = %.2f, p = %.2g; recovery (recalibrated vs moved): z = %.2f, p = %.2g; "
                "before vs recalibrated: two-sided p = %.2g\n",
                r.drop.z, r.drop.p_value, r.recovery.z, r.recovery.p_value, r.residual.p_value_two_sided);
  ctx.out << buf;
  std::snprintf(buf, sizeof buf,
                "recalibrated vs exact (the moved sensor with its true mount in the file): %+.1f points, two-sided p = %.2g\n",
                100 * (r.recalibrated.stats.p_hat - r.exact.stats.p_hat), r.gap.p_value_two_sided);
  ctx.out << buf;
  if (mo.method == RecalibrationMethod::kScans) {
    std::snprintf(buf, sizeof buf,
                  "drift watch: %d false alarms in %d scans of the unmoved sensor; the move flagged after %d scans: %s\n",
                  r.watch_false_alarms, r.watch_quiet_scans, r.watch_flagged_after,
                  r.watch_flagged_after > 0 ? r.watch_sentence.c_str() : "not flagged");
    ctx.out << buf;
    std::snprintf(buf, sizeof buf, "recalibration from production scans: %d of %d scans registered; %s", r.scans_used,
                  r.scans, to_string(r.calibration.status));
  } else {
    std::snprintf(buf, sizeof buf, "calibration routine: %d stations (%d candidates), %zu given a gross error; %s",
                  r.stations, r.candidates, r.routine_outlier_ids.size(), to_string(r.calibration.status));
  }
  ctx.out << buf;
  if (solved) {
    std::snprintf(buf, sizeof buf, ": error vs the true mount %.3f mm / %.4f deg (residual rms %.3f mm / %.4f deg, %zu flagged)\n",
                  r.error_translation_mm, r.error_rotation_deg, r.calibration.stats.rms_translation_mm,
                  r.calibration.stats.rms_rotation_deg, r.calibration.outlier_ids.size());
    ctx.out << buf;
  } else {
    ctx.out << ": " << r.calibration.message << "\n";
  }
  for (const auto& w : r.calibration.warnings) ctx.out << "calibration warning: " << w << "\n";
  for (const MaintenancePhase* p : phases) {
    if (p->failure_reasons.empty()) continue;
    ctx.out << "failure reasons, " << p->name << ":";
    for (const auto& [reason, n] : p->failure_reasons) ctx.out << " " << reason << " " << n;
    ctx.out << "\n";
  }
  if (mo.method == RecalibrationMethod::kTarget) {
    ctx.out << "pose log: " << mo.poses_path << " (binpick calibrate --poses " << mo.poses_path << " solves it again)\n";
  }
  if (solved) ctx.out << "new calibration: " << mo.calibration_path << "\n";
  return solved ? kOk : 1;
}

void add_experiment_options(CLI::App* c, ExperimentArgs* a) {
  c->add_option("--object", a->object, "Part to pick (default: the platform's part)");
  c->add_option("--objects", a->objects, "Folder of object definitions");
  c->add_option("--seed", a->seed, "Seed of the whole run");
  c->add_option("--baseline-attempts", a->baseline_attempts, "Attempts of step 2 (default: the paper's)");
  c->add_option("--ab-attempts", a->ab_attempts, "Attempts of step 4 (default: the paper's)");
  c->add_option("--policy", a->policy, "Selection policy (highest_priority, weighted_random, explore, thompson, relearn, cycle_time)");
  c->add_option("--object-order", a->object_order, kObjectOrderHelp);
  c->add_option("--n-crit", a->n_crit, "N_crit of Eq. (3)")->check(kPositive);
  c->add_option("--levels", a->levels, "Priority levels of the update (0: full ranking)")->check(kNonNegative);
  c->add_option("--fallback", a->fallback, "Eq. (3) fallback of rarely tried grasps: pooled, level or prior")
      ->check(CLI::IsMember({"pooled", "level", "prior"}))
      ->capture_default_str();
  c->add_flag("--per-class", a->per_class, "Step 3 also learns per pose class (the side of the part that is up)");
  c->add_option("--threads", a->threads, "Independent piles run in parallel")->check(CLI::Range(1, 64));
  c->add_option("--budget-ms", a->budget_ms,
                "Wall-clock bound of a pick's planning, ms (default 10000; the state-check budget decides first)")
      ->check(kPositive);
  c->add_option("--grasp-budget-ms", a->grasp_budget_ms, "Wall-clock bound of a grasp's planning, ms (default 2500)")
      ->check(kPositive);
  c->add_flag("--json", a->json, "Print JSON");
  c->add_flag("--quiet", a->quiet, "No progress bar");
}

}  // namespace

void add_experiment_commands(CLI::App& app, Context& ctx, Runner& runner) {
  auto args = std::make_shared<ExperimentArgs>();
  CLI::App* e = app.add_subcommand("experiment", "Run the paper's four-step experiment on the simulated cell");
  e->add_option("--cell", args->cell, "Cell file")->required();
  add_robot_flags(e, &args->robot);
  e->add_option("--log", args->log,
                "New experience log to record every attempt in: an SQLite file, or an empty database on a server "
                "(postgresql://user@host:port/database)");
  e->add_option("--report", args->report, "Write a self-contained HTML report here");
  e->add_option("--paired", args->paired,
                "Picks of the paired evaluation after step 4, each with both priority sets on the same pile (0: none; "
                "-1: min(400, half the step-4 attempts))")
      ->check(CLI::Range(-1, 1000000))
      ->capture_default_str();
  e->add_option("--online", args->online,
                "Then let this policy learn in production on fresh piles, each pick also planned with the frozen "
                "baseline on the same pile and draws "
                "(thompson, relearn, explore, weighted_random, cycle_time)");
  e->add_option("--online-attempts", args->online_attempts, "Attempts of the online run (default: as many as step 2)")
      ->check(kPositive);
  e->add_option("--approach-ab", args->approach_ab,
                "Then this many picks on fresh piles with the baseline priorities, each planned with the straight "
                "approach and retreat lines alone and with the approach search, on the same pile and draws (0: none)")
      ->check(CLI::Range(0, 1000000))
      ->capture_default_str();
  e->add_option("--guard-margin", args->guard_margin,
                "thompson (as --policy or --online): try first only grasps whose success estimate is within this "
                "of the best one's (0: the best estimate only; negative: no guard)")
      ->capture_default_str();
  e->add_option("--guard-confidence", args->guard_confidence,
                "thompson or relearn (as --policy or --online): keep the baseline's first choice (highest_priority) unless a "
                "grasp is better with a probability above this, in [0.5, 1) (0: off)")
      ->capture_default_str();
  e->add_option("--relearn-every", args->relearn_every,
                "relearn (as --policy or --online): re-rank the grasps by Eq. (3), with --n-crit, --levels and "
                "--fallback, after every this many attempts (default 50)")
      ->check(CLI::Range(1, 1000000));
  e->add_flag("--level-prior", args->level_prior,
              "thompson (as --policy or --online): a grasp's prior is its priority level's success so far, not "
              "the fixed mapping of its priority");
  e->add_option("--miscalibrate", args->miscalibrate,
                "The true sensor mount is the cell's file moved by \"dx_mm,dy_mm,dz_mm,rx_deg,ry_deg,rz_deg\" "
                "(in the sensor frame; rotation Rz Ry Rx); the cell plans with its file");
  e->add_option("--run", args->run,
                "Name of the run in the log's records (default: CELL-OBJECT-sSEED); a hash of the options is added");
  e->add_option("--shard", args->shard,
                "Run shard K of N (K/N, from 0) of the run into the shared --log; the shards of a run share the "
                "options and --threads");
  e->add_option("--shards", args->shards,
                "With --merge: the run's shard count. Alone: run the N shards as local processes, then merge")
      ->check(CLI::Range(1, 100000));
  e->add_flag("--merge", args->merge, "Compute the whole run's results from its shards' records in --log");
  e->add_option("--shard-wait", args->shard_wait_s, "Seconds a shard waits for the other shards' step 2")
      ->check(kNonNegative);
  e->add_flag("--migrate", args->migrate, "Migrate a server's store of an older schema version first");
  add_experiment_options(e, args.get());
  e->callback([&runner, &ctx, args] { runner = [&ctx, args] { return run_experiment_command(*args, ctx); }; });

  auto margs = std::make_shared<ExperimentArgs>();
  auto mflags = std::make_shared<MaintenanceArgs>();
  CLI::App* m = app.add_subcommand(
      "maintenance", "The maintenance story: success with the correct calibration, with the sensor moved, and after "
                     "the simulated calibration routine and recalibration");
  m->add_option("--cell", margs->cell, "Cell file")->required();
  add_robot_flags(m, &margs->robot);
  m->add_option("--miscalibrate", margs->miscalibrate,
                "How maintenance moved the sensor: \"dx_mm,dy_mm,dz_mm,rx_deg,ry_deg,rz_deg\" in the sensor frame")
      ->required();
  m->add_option("--attempts", mflags->attempts, "Attempts of each phase (before, moved, recalibrated, exact)")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000000));
  m->add_option("--method", mflags->method,
                "How to recalibrate: target (the calibration routine) or scans (production scans, no target)")
      ->capture_default_str()
      ->check(CLI::IsMember({"target", "scans"}));
  m->add_option("--stations", mflags->stations, "Stations of the calibration routine")
      ->capture_default_str()->check(CLI::Range(3, 1000));
  m->add_option("--scans", mflags->scans, "--method scans: production scans of the moved sensor to solve from")
      ->capture_default_str()->check(CLI::Range(1, 100000));
  m->add_option("--watch-scans", mflags->watch_scans,
                "--method scans: scans of the unmoved sensor the drift watch sees before the move")
      ->capture_default_str()->check(CLI::Range(0, 1000000));
  m->add_option("--out", mflags->out, "Folder for the routine's pose log and the new calibration file")
      ->capture_default_str();
  m->add_option("--noise-mm", mflags->noise_mm, "Target position noise of the sensor (mm, per axis)")
      ->capture_default_str();
  m->add_option("--noise-deg", mflags->noise_deg, "Target rotation noise of the sensor (deg, per axis)")
      ->capture_default_str();
  m->add_option("--robot-noise-mm", mflags->robot_noise_mm, "Flange position noise of the controller (mm, per axis)")
      ->capture_default_str();
  m->add_option("--robot-noise-deg", mflags->robot_noise_deg, "Flange rotation noise of the controller (deg, per axis)")
      ->capture_default_str();
  m->add_option("--outliers", mflags->outliers, "Share of routine candidates with a gross target error, in [0, 0.5]")
      ->capture_default_str();
  m->add_option("--date", mflags->date, "Provenance date of the new calibration file (default: now, UTC)");
  m->add_option("--object", margs->object, "Part to pick (default: the platform's part)");
  m->add_option("--objects", margs->objects, "Folder of object definitions");
  m->add_option("--seed", margs->seed, "Seed of the whole run (piles, scans, routine)");
  m->add_option("--policy", margs->policy, "Selection policy, as for experiment");
  m->add_option("--threads", margs->threads, "Independent piles run in parallel")->check(CLI::Range(1, 64));
  m->add_flag("--json", margs->json, "Print JSON");
  m->add_flag("--quiet", margs->quiet, "No progress bar");
  m->callback([&runner, &ctx, margs, mflags] {
    runner = [&ctx, margs, mflags] { return run_maintenance_command(*margs, *mflags, ctx); };
  });

  auto demo = std::make_shared<ExperimentArgs>();
  demo->threads = 2;  // the two cores of the reference machine; results depend on it
  auto out_dir = std::make_shared<std::string>("demo");
  CLI::App* d = app.add_subcommand("demo", "The main job: platform 1's experiment at full size, with a report");
  d->add_option("--out", *out_dir, "Folder for the run's log and report (a new subfolder per run)");
  d->add_option("--cell", demo->cell, "Cell file (default: robots/platform1.cell.yaml)");
  add_experiment_options(d, demo.get());
  d->callback([&runner, &ctx, demo, out_dir] {
    runner = [&ctx, demo, out_dir] {
      ExperimentArgs a = *demo;
      if (a.cell.empty()) a.cell = "robots/platform1.cell.yaml";
      char stamp[32];
      const std::time_t now = std::time(nullptr);
      std::strftime(stamp, sizeof stamp, "run-%Y%m%d-%H%M%S", std::gmtime(&now));
      const std::filesystem::path dir = std::filesystem::path(*out_dir) / stamp;
      std::filesystem::create_directories(dir);
      a.log = (dir / "experience.sqlite").string();
      a.report = (dir / "report.html").string();
      return run_experiment_command(a, ctx);
    };
  });
}

}  // namespace binpick::cli
