// The planner's stages, grasp by grasp, on the seeded bin scenes of bench_planning
// (bin_scenes.h, platform 1, one thread). Every feasible grasp of each scene's
// best-scored estimate is planned three ways in the same run:
//  - "straight lines": the approach and lift as straight Cartesian lines only
//    (MotionOptions::approach_search off), the baseline;
//  - "Cartesian search": the nearer pre-grasp and the tilted approaches and lifts when
//    the lines are blocked (plan_approach off);
//  - "binpick": the default, with the transfer planned to the approach's straight part
//    when the search finds no Cartesian way either.
// Per way: grasps solved, and the medians of the approach stage (the lines and the
// search, GraspPlanTimings::approach_ms), of the transfer (the direct line or OMPL with
// shortcutting, plan_ms + simplify_ms) and of the whole grasp, over every grasp and over
// the grasps whose straight lines were blocked; then the ratios to the baseline.
// A second set makes the search matter: per scene, the first feasible grasp (pre-grasp
// 0.10 m out) with a bar 40 mm above its flange at the grasp, over the tool plate's
// edge, which leaves the grasp and the pre-grasp free and blocks the straight approach.
//
//   bench_approach [--scenes=N]   (default 60)
#include <benchmark/benchmark.h>

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "binpick/planning/pick_planner.h"
#include "planning/bin_scenes.h"

namespace binpick {
namespace {

int g_scene_count = 60;

struct Way {
  const char* name;
  bool search, plan_approach;
};
constexpr Way kWays[] = {{"straight lines", false, false}, {"Cartesian search", true, false}, {"binpick", true, true}};
constexpr int kWayCount = 3;

// One grasp's plan, one way.
struct GraspRun {
  bool solved = false, planned = false;
  double approach_ms = 0, transfer_ms = 0, total_ms = 0;
};

struct Data {
  Cell cell = load_cell(std::string(BINPICK_SOURCE_DIR) + "/robots/platform1.cell.yaml");
  ObjectModel part = load_object_model(std::string(BINPICK_SOURCE_DIR) + "/objects/t_part/object.yaml");
  std::unique_ptr<PickPlanner> planner;
  // Per scene: its pick world and the feasible grasps of its best-scored estimate.
  ObjectModel far_part = part;  // every pre-grasp 0.10 m out
  struct Scene {
    std::uint64_t seed = 0;
    std::unique_ptr<CollisionWorld> world;
    GraspFilterResult filtered;
  };
  std::vector<Scene> scenes, barred;
  Data() {
    planner = std::make_unique<PickPlanner>(cell, std::vector<ObjectModel>{part});
    for (Grasp& g : far_part.grasps.grasps) g.pregrasp_distance = 0.10;
    for (int s = 1; s <= g_scene_count; ++s) {
      const bench::BinScene b = bench::make_bin_scene(cell, part, static_cast<std::uint64_t>(s));
      size_t best = 0;
      for (size_t i = 1; i < b.estimates.size(); ++i) {
        if (b.estimates[i].score > b.estimates[best].score) best = i;
      }
      const Pose& pose = b.estimates[best].pose;
      Scene sc = filtered(b.seed, make_pick_world(b.scene.world, part, pose, 0.003), part, pose);
      scenes.push_back(std::move(sc));
      // The barred set: the far part's first feasible grasp, with the bar over it.
      const Scene open = filtered(b.seed, make_pick_world(b.scene.world, far_part, pose, 0.003), far_part, pose);
      if (open.filtered.feasible.empty()) continue;
      const FeasibleGrasp& f = open.filtered.feasible.front();
      const Grasp& g = far_part.grasps.grasps[static_cast<size_t>(f.grasp_index)];
      Pose bar = cell.flange_target(f.base_from_tcp, cell.tool.tcp(g.tool));
      bar.translation() = bar * Eigen::Vector3d(0, 0.063, -0.040);
      std::vector<PlacedShape> statics = cell.static_geometry;
      statics.insert(statics.end(), b.obstacles.begin(), b.obstacles.end());
      statics.push_back({"bar", Box{Eigen::Vector3d(0.02, 0.008, 0.008)}, bar});
      const CollisionWorld world(cell.bin, statics, b.scene.map);
      Scene withbar = filtered(b.seed, make_pick_world(world, far_part, pose, 0.003), far_part, pose);
      // Only the grasp the bar was placed for, if the filter still accepts it.
      std::vector<FeasibleGrasp> keep;
      for (const FeasibleGrasp& k : withbar.filtered.feasible) {
        if (k.grasp_index == f.grasp_index && k.variant == f.variant) keep.push_back(k);
      }
      withbar.filtered.feasible = keep;
      if (!keep.empty()) barred.push_back(std::move(withbar));
    }
  }
  Scene filtered(std::uint64_t seed, CollisionWorld world, const ObjectModel& object, const Pose& pose) const {
    Scene sc;
    sc.seed = seed;
    sc.world = std::make_unique<CollisionWorld>(std::move(world));
    RobotScratch scratch(planner->robot(), *sc.world);
    GraspFilterOptions fo;
    fo.reference = cell.scan_poses.front().joints;
    sc.filtered = GraspFilter(planner->robot(), fo).filter(object, pose, scratch);
    return sc;
  }
};
Data& data() {
  static Data d;
  return d;
}

// [set][way]: set 0 the scenes as they are, set 1 the barred grasps.
std::vector<GraspRun> g_runs[2][kWayCount];

void BM_GraspStages(benchmark::State& state) {
  const int w = static_cast<int>(state.range(0)), set = static_cast<int>(state.range(1));
  Data& d = data();
  const JointVector start = d.cell.scan_poses.front().joints;
  const ObjectModel& object = set == 0 ? d.part : d.far_part;
  std::vector<GraspRun>& runs = g_runs[set][w];
  for (auto _ : state) {
    runs.clear();
    for (const Data::Scene& s : set == 0 ? d.scenes : d.barred) {
      RobotScratch scratch(d.planner->robot(), *s.world);
      for (const FeasibleGrasp& f : s.filtered.feasible) {
        MotionOptions o;
        o.seed = s.seed;
        o.approach_search = kWays[w].search;
        o.plan_approach = kWays[w].plan_approach;
        const Grasp& g = object.grasps.grasps[static_cast<size_t>(f.grasp_index)];
        const GraspPlan p = d.planner->grasp_planner().plan(g, f, start, scratch, o, 250.0);
        GraspRun r;
        r.solved = p.status == PlanStatus::kSolved;
        r.planned = p.approach_planned || p.retreat_planned;
        r.approach_ms = p.timings.approach_ms;
        r.transfer_ms = p.timings.plan_ms + p.timings.simplify_ms;
        r.total_ms = p.timings.total_ms;
        runs.push_back(r);
      }
    }
  }
  int solved = 0;
  for (const GraspRun& r : runs) solved += r.solved ? 1 : 0;
  state.counters["grasps"] = static_cast<double>(runs.size());
  state.counters["solved"] = solved;
}
BENCHMARK(BM_GraspStages)
    ->ArgsProduct({{0, 1, 2}, {0, 1}})
    ->ArgNames({"way", "barred"})
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond);

// The median of `field` over the runs of way w of `set` that `keep` selects.
template <typename Keep>
double median_of(int set, int w, double GraspRun::*field, Keep keep) {
  std::vector<double> v;
  for (size_t i = 0; i < g_runs[set][w].size(); ++i) {
    if (keep(i)) v.push_back(g_runs[set][w][i].*field);
  }
  return bench::quantile(v, 0.5);
}

void print_set(int set, const char* title) {
  if (g_runs[set][0].empty() || g_runs[set][0].size() != g_runs[set][kWayCount - 1].size()) return;
  const size_t n = g_runs[set][0].size();
  // Blocked: the baseline's straight lines did not give a plan.
  auto all = [](size_t) { return true; };
  auto blocked = [set](size_t i) { return !g_runs[set][0][i].solved; };
  std::printf("\n%s: %zu grasps, 250 ms each; medians in ms (all grasps | grasps the straight lines did not solve)\n",
              title, n);
  double first[3] = {0, 0, 0}, before[3] = {0, 0, 0};
  auto ratio = [](double a, double b) {
    char buf[32] = "-";
    if (b > 0) std::snprintf(buf, sizeof buf, "%.2f", a / b);
    return std::string(buf);
  };
  for (int w = 0; w < kWayCount; ++w) {
    int solved = 0, planned = 0;
    for (const GraspRun& r : g_runs[set][w]) {
      solved += r.solved ? 1 : 0;
      planned += r.planned ? 1 : 0;
    }
    const double m[3] = {median_of(set, w, &GraspRun::approach_ms, all), median_of(set, w, &GraspRun::transfer_ms, all),
                         median_of(set, w, &GraspRun::total_ms, all)};
    std::printf("%-17s solved %4d  planned legs %3d  approach %6.2f | %6.2f  transfer %6.2f | %6.2f  grasp %6.2f | %6.2f\n",
                kWays[w].name, solved, planned, m[0], median_of(set, w, &GraspRun::approach_ms, blocked), m[1],
                median_of(set, w, &GraspRun::transfer_ms, blocked), m[2], median_of(set, w, &GraspRun::total_ms, blocked));
    if (w == 0) {
      for (int i = 0; i < 3; ++i) first[i] = m[i];
    } else {
      std::printf("%-17s ratios (all grasps) to straight lines: approach %s transfer %s grasp %s", "",
                  ratio(m[0], first[0]).c_str(), ratio(m[1], first[1]).c_str(), ratio(m[2], first[2]).c_str());
      if (w > 1) {
        std::printf("; to %s: approach %s transfer %s grasp %s", kWays[w - 1].name, ratio(m[0], before[0]).c_str(),
                    ratio(m[1], before[1]).c_str(), ratio(m[2], before[2]).c_str());
      }
      std::printf("\n");
    }
    for (int i = 0; i < 3; ++i) before[i] = m[i];
  }
}

void print_summary() {
  char title[64];
  std::snprintf(title, sizeof title, "the %d scenes", g_scene_count);
  print_set(0, title);
  print_set(1, "a bar over each scene's first grasp");
}

}  // namespace
}  // namespace binpick

int main(int argc, char** argv) {
  return binpick::bench::run_scene_benchmarks(argc, argv, &binpick::g_scene_count, binpick::print_summary);
}
