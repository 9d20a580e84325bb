// Pick planning on seeded bin scenes (bin_scenes.h), one thread:
//  - binpick: PickPlanner::plan on the prebuilt scene (filter + approach/retreat + the
//    direct line, the way in from above or BiTRRT + shortcutting + time law + independent
//    check);
//  - the same with the straight approach and retreat lines only (no step halving, no
//    approach search): what the planner did before both, for their cost and gain;
//  - the out-of-the-box OMPL baseline on the same scenes, objects and filter results:
//    SimpleSetup with its automatic planner choice and default motion validation
//    (1% of the extent), the same state validity (arm and tool against the world and
//    itself), goals = the collision-free pre-grasps of each grasp in priority order,
//    SimpleSetup::simplifySolution; each path it returns is then run through binpick's
//    independent dense check. For this joint space SimpleSetup chooses LBKPIECE1, which
//    is known to struggle on 6-axis arms (ros-industrial/kuka_experimental#62,
//    moveit/moveit_robots#41: integrators switch to RRTConnect); so the same baseline is
//    also run with RRTConnect, OMPL's defaults otherwise, which is what such a user has.
// Goals: median <= 10 ms, p95 <= 50 ms per pick for binpick.
//
//   bench_planning [--scenes=N]   (default 60)
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <map>
#include <string>

#include "binpick/planning/pick_planner.h"
#include "planning/bin_scenes.h"
#include "planning/motion_checker.h"
#include "planning/ompl_planning.h"

namespace binpick {
namespace {

using Clock = std::chrono::steady_clock;

int g_scene_count = 60;

// This thread's CPU time: on a shared machine wall-clock times include waiting for a
// core, so both are reported.
double thread_cpu_ms() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return t.tv_sec * 1e3 + t.tv_nsec * 1e-6;
}

struct Figures {
  std::vector<double> ms, cpu_ms;
  std::map<std::string, int> statuses;
  int solved = 0, picks = 0, in_collision = 0, direct = 0, planned = 0;
  int from_above = 0;  // of the planned: the transfer came in from above (no planner)
  int blocked = 0;  // grasps tried whose approach or retreat was blocked
  double median() const { return quantile(0.5); }
  double p95() const { return quantile(0.95); }
  double cpu_median() const { return quantile(0.5, cpu_ms); }
  double cpu_p95() const { return quantile(0.95, cpu_ms); }
  double quantile(double q) const { return bench::quantile(ms, q); }
  static double quantile(double q, const std::vector<double>& v) { return bench::quantile(v, q); }
};
Figures g_binpick, g_straight, g_baseline, g_baseline_rrtconnect;

struct Data {
  Cell cell = load_cell(std::string(BINPICK_SOURCE_DIR) + "/robots/platform1.cell.yaml");
  ObjectModel part = load_object_model(std::string(BINPICK_SOURCE_DIR) + "/objects/t_part/object.yaml");
  std::vector<bench::BinScene> scenes;
  std::unique_ptr<PickPlanner> planner;
  Data() {
    for (int s = 1; s <= g_scene_count; ++s) scenes.push_back(bench::make_bin_scene(cell, part, static_cast<std::uint64_t>(s)));
    planner = std::make_unique<PickPlanner>(cell, std::vector<ObjectModel>{part});
  }
};
Data& data() {
  static Data d;
  return d;
}

PlanOptions plan_options(std::uint64_t seed) {
  PlanOptions o;
  o.start = data().cell.scan_poses.front().joints;
  o.budget_ms = 1000;
  o.grasp_budget_ms = 250;
  o.motion.seed = seed;
  return o;
}

void run_binpick(benchmark::State& state, Figures* figures, bool straight_lines_only) {
  Data& d = data();
  for (auto _ : state) {
    *figures = Figures{};
    for (const bench::BinScene& s : d.scenes) {
      PlanOptions o = plan_options(s.seed);
      if (straight_lines_only) o.motion = o.motion.straight_lines_only();
      const double c0 = thread_cpu_ms();
      const PickPlan p = d.planner->plan(s.scene, s.estimates, o);
      figures->cpu_ms.push_back(thread_cpu_ms() - c0);
      ++figures->picks;
      figures->ms.push_back(p.timings.total_ms);
      ++figures->statuses[to_string(p.status)];
      for (const GraspTry& t : p.tried) {
        if (t.status == PlanStatus::kApproachBlocked || t.status == PlanStatus::kRetreatBlocked) ++figures->blocked;
      }
      if (p.status == PlanStatus::kSolved) {
        ++figures->solved;
        (p.direct ? figures->direct : figures->planned)++;
        figures->from_above += p.transfer_from_above ? 1 : 0;
      }
    }
  }
  state.counters["cpu_median_ms"] = figures->cpu_median();
  state.counters["cpu_p95_ms"] = figures->cpu_p95();
  state.counters["median_ms"] = figures->median();
  state.counters["p95_ms"] = figures->p95();
  state.counters["success"] = static_cast<double>(figures->solved) / figures->picks;
  state.counters["grasps_blocked"] = figures->blocked;
}

void BM_PickPlanning_binpick(benchmark::State& state) { run_binpick(state, &g_binpick, false); }
// The approach and retreat as the planner made them before step halving and the
// search: every jump over max_joint_jump_rad and every blocked straight line fails.
void BM_PickPlanning_straight_lines_only(benchmark::State& state) { run_binpick(state, &g_straight, true); }

// `planner` empty: SimpleSetup's choice.
void run_ompl_default(benchmark::State& state, Figures* figures, const std::string& planner) {
  Figures& g_baseline = *figures;
  Data& d = data();
  const RobotBodies& robot = d.planner->robot();
  const GraspPlanner& checker_planner = d.planner->grasp_planner();
  for (auto _ : state) {
    g_baseline = Figures{};
    for (const bench::BinScene& s : d.scenes) {
      const Clock::time_point t0 = Clock::now();
      const double c0 = thread_cpu_ms();
      const PlanOptions o = plan_options(s.seed);
      // The same object choice and filter as binpick.
      size_t best = 0;
      for (size_t i = 1; i < s.estimates.size(); ++i) {
        if (s.estimates[i].score > s.estimates[best].score) best = i;
      }
      const Pose pose = s.estimates[best].pose;
      const CollisionWorld world = make_pick_world(s.scene.world, d.part, pose, 0.003);
      RobotScratch scratch(robot, world);
      GraspFilterOptions fo;
      fo.reference = o.start;
      const GraspFilterResult r = GraspFilter(robot, fo).filter(d.part, pose, scratch);
      planning_internal::MotionChecker checker(scratch, *d.cell.robot, checker_planner.joint_radii(), 0.005);
      const Clock::time_point pick_deadline = t0 + std::chrono::milliseconds(1000);
      bool solved = false;
      std::vector<JointVector> path;
      for (const FeasibleGrasp& f : r.feasible) {
        if (Clock::now() >= pick_deadline) break;
        std::vector<JointVector> goals;
        for (const auto& pair : f.pairs) {
          if (checker.valid(pair.first)) goals.push_back(pair.first);
        }
        if (goals.empty()) continue;
        const auto deadline = std::min(pick_deadline, Clock::now() + std::chrono::milliseconds(250));
        const planning_internal::Budget budget(deadline, checker, 0);
        const planning_internal::OmplResult res = planning_internal::plan_ompl_default(checker, o.start, goals, s.seed, budget, planner);
        if (res.outcome == planning_internal::OmplOutcome::kExact) {
          solved = true;
          path = res.path;
          break;
        }
      }
      ++g_baseline.picks;
      g_baseline.ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
      g_baseline.cpu_ms.push_back(thread_cpu_ms() - c0);
      ++g_baseline.statuses[r.feasible.empty() ? "no_feasible_grasp" : solved ? "solved" : "not_solved"];
      if (solved) {
        ++g_baseline.solved;
        Trajectory t;
        for (const JointVector& q : path) append_waypoint(&t, q, TrajectoryStage::kTransfer);
        time_parameterize(&t, d.cell.max_velocity, d.cell.max_acceleration);
        if (!checker_planner.check(t, o.start, scratch, 0.005).ok) ++g_baseline.in_collision;
        (t.segments() == 1 ? g_baseline.direct : g_baseline.planned)++;
      }
    }
  }
  state.counters["cpu_median_ms"] = g_baseline.cpu_median();
  state.counters["cpu_p95_ms"] = g_baseline.cpu_p95();
  state.counters["median_ms"] = g_baseline.median();
  state.counters["p95_ms"] = g_baseline.p95();
  state.counters["success"] = static_cast<double>(g_baseline.solved) / g_baseline.picks;
  state.counters["in_collision"] = g_baseline.in_collision;
}

void BM_PickPlanning_ompl_default(benchmark::State& state) { run_ompl_default(state, &g_baseline, ""); }
void BM_PickPlanning_ompl_rrtconnect(benchmark::State& state) {
  run_ompl_default(state, &g_baseline_rrtconnect, "RRTConnect");
}

BENCHMARK(BM_PickPlanning_binpick)->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PickPlanning_straight_lines_only)->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PickPlanning_ompl_default)->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PickPlanning_ompl_rrtconnect)->Iterations(1)->Unit(benchmark::kMillisecond);

void print_summary() {
  auto line = [](const char* name, const Figures& f) {
    std::printf("%-22s picks %3d  solved %3d (%5.1f%%)  median %7.2f ms  p95 %7.2f ms  direct %3d  planned %3d (from "
                "above %d)  in collision %d  grasps blocked %d\n",
                name, f.picks, f.solved, 100.0 * f.solved / std::max(1, f.picks), f.median(), f.p95(), f.direct, f.planned,
                f.from_above, f.in_collision, f.blocked);
    std::printf("%-22s cpu median %7.2f ms  cpu p95 %7.2f ms  statuses:", "", f.cpu_median(), f.cpu_p95());
    for (const auto& [name, n] : f.statuses) std::printf(" %s %d", name.c_str(), n);
    std::printf("\n");
  };
  std::printf("\n");
  line("binpick", g_binpick);
  line("straight lines only", g_straight);
  line("ompl out of the box", g_baseline);
  line("ompl with RRTConnect", g_baseline_rrtconnect);
  if (g_straight.median() > 0 && g_straight.p95() > 0) {
    std::printf("ratio binpick/straight lines only: median %.2f, p95 %.2f, cpu median %.2f\n",
                g_binpick.median() / g_straight.median(), g_binpick.p95() / g_straight.p95(),
                g_binpick.cpu_median() / std::max(1e-9, g_straight.cpu_median()));
  }
  if (g_binpick.median() > 0 && g_binpick.p95() > 0) {
    std::printf("ratio baseline/binpick: median %.2f, p95 %.2f\n", g_baseline.median() / g_binpick.median(),
                g_baseline.p95() / g_binpick.p95());
  }
  std::printf("goals (wall): median <= 10 ms %s, p95 <= 50 ms %s; (cpu): %s, %s\n", g_binpick.median() <= 10 ? "met" : "MISSED",
              g_binpick.p95() <= 50 ? "met" : "MISSED", g_binpick.cpu_median() <= 10 ? "met" : "MISSED",
              g_binpick.cpu_p95() <= 50 ? "met" : "MISSED");
}

}  // namespace
}  // namespace binpick

int main(int argc, char** argv) {
  return binpick::bench::run_scene_benchmarks(argc, argv, &binpick::g_scene_count, binpick::print_summary);
}
