// Pick planning in the cluttered cells (robots/platform{1,2}_cluttered.cell.yaml) on
// seeded bin scenes (bin_scenes.h), whole cycles: transfer, approach, retreat, the part
// carried to the conveyor behind the guard fence, and back to the scan pose. One thread.
//  - binpick as it ships: the default planner (BiTRRT), 1 s per pick, 250 ms per grasp, the carried leg
//    joining the cell's kept way where it is free; every solved cycle is checked again,
//    densely at half the planner's resolution, with the part;
//  - the same without the cell's roadmap (PlanOptions::use_roadmap): what it gains;
//  - what is solvable: the picks binpick leaves unsolved are solvable when the run
//    without the roadmap solved them, else planned again with RRT* and 10 s per grasp;
//  - the best motion: RRT*, BIT* and PRM* with 1 s per grasp, each carrying the part on
//    its own (no kept way); per pick both solved, the shortest motion time against
//    binpick's;
//  - OMPL out of the box on the motion that needs a planner here, the part carried from
//    binpick's lift to the place: SimpleSetup with its automatic planner choice
//    (LBKPIECE1 for this space) and default motion validation, then the same dense check
//    with the part; and the same with RRTConnect, what integrators switch to;
//  - the way back to the scan pose: checking the kept path against the map (what every
//    pick does; in full as well)
//    against planning it afresh (the default planner, shortcut) in the same pick's world.
// Goals (issue figures): >= 95% of the solvable picks solved, p95 pick planning <= 50 ms,
// 0 colliding cycles, motion time within 10% of the best planner given 1 s.
//
//   bench_cluttered [--scenes=N]   (default 20 per cell)
#include <benchmark/benchmark.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <map>
#include <string>

#include "binpick/planning/pick_planner.h"
#include "planning/bin_scenes.h"
#include "planning/leg_planning.h"
#include "planning/motion_checker.h"
#include "planning/ompl_planning.h"
#include "planning/sweep_bounds.h"

namespace binpick {
namespace {

using Clock = std::chrono::steady_clock;

int g_scene_count = 20;

using bench::quantile;

double ms_since(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

struct CellData {
  std::string name;
  Cell cell;
  ObjectModel part;
  std::vector<bench::BinScene> scenes;
  std::unique_ptr<PickPlanner> planner;
  double planner_ms = 0;          // its construction: the kept ways and the cell's roadmap
  std::vector<PickPlan> shipped;  // binpick's plan of every scene (BM_Cluttered_binpick)
  std::vector<bool> solved_without_roadmap;  // per scene (BM_Cluttered_without_roadmap)
  CellData(const std::string& cell_file, const std::string& object_file)
      : cell(load_cell(std::string(BINPICK_SOURCE_DIR) + "/robots/" + cell_file)),
        part(load_object_model(std::string(BINPICK_SOURCE_DIR) + "/objects/" + object_file)) {
    name = cell.name;
    for (int s = 1; s <= g_scene_count; ++s) scenes.push_back(bench::make_bin_scene(cell, part, static_cast<std::uint64_t>(s)));
    const Clock::time_point t0 = Clock::now();
    planner = std::make_unique<PickPlanner>(cell, std::vector<ObjectModel>{part});
    planner_ms = ms_since(t0);
  }
};

CellData& cell_data(int platform) {
  static CellData p1("platform1_cluttered.cell.yaml", "t_part/object.yaml");
  static CellData p2("platform2_cluttered.cell.yaml", "bent_sheet/object.yaml");
  return platform == 1 ? p1 : p2;
}

PlanOptions plan_options(const CellData& d, std::uint64_t seed, const std::string& planner, double grasp_ms,
                         double pick_ms) {
  PlanOptions o;
  o.start = d.cell.scan_poses.front().joints;
  o.budget_ms = pick_ms;
  o.grasp_budget_ms = grasp_ms;
  o.motion.planner = planner;
  o.motion.seed = seed;
  return o;
}

// The part as held in a solved plan, and the pick's world.

struct Figures {
  int picks = 0, solved = 0, colliding = 0, solvable_extra = 0, motions = 0, direct_motions = 0, from_above = 0, places_via = 0,
      places_up = 0, mended = 0, roadmap_legs = 0;
  std::vector<double> ms, motion_s;
  // The same picks without the cell's roadmap (PlanOptions::use_roadmap), in the same run.
  int solved_without = 0;
  std::vector<double> ms_without;
  std::map<std::string, int> statuses;
  // Best-of-planners comparison: per pick solved by both, binpick's motion / the best.
  std::vector<double> motion_ratio;
  std::vector<std::string> slower;  // the picks more than 10% slower than the best: scene, ratio, how
  int within_10 = 0;
  // OMPL out of the box on the carried part's motion: [0] SimpleSetup's choice, [1] RRTConnect.
  struct Baseline {
    int tried = 0, solved = 0, colliding = 0;
    std::vector<double> ms;
    std::string planner;  // what SimpleSetup planned with
  };
  std::array<Baseline, 2> baseline;
  std::vector<double> shipped_place_ms;
  // The way back: kept and checked against planned afresh.
  std::vector<double> kept_ms, kept_full_ms, fresh_ms;  // the kept way checked against the map, in full; planned
};
std::map<int, Figures> g_figures;

void BM_Cluttered_binpick(benchmark::State& state) {
  const int platform = static_cast<int>(state.range(0));
  CellData& d = cell_data(platform);
  Figures& f = g_figures[platform];
  for (auto _ : state) {
    f.picks = f.solved = f.colliding = f.motions = f.direct_motions = f.from_above = f.places_via = f.places_up = f.mended =
        f.roadmap_legs = 0;
    f.ms.clear();
    f.motion_s.clear();
    f.statuses.clear();
    d.shipped.clear();
    for (const bench::BinScene& s : d.scenes) {
      const PickPlan p = d.planner->plan(s.scene, s.estimates, plan_options(d, s.seed, MotionOptions{}.planner, 250, 1000));
      ++f.picks;
      f.ms.push_back(p.timings.total_ms);
      ++f.statuses[to_string(p.status)];
      d.shipped.push_back(p);
      if (p.status != PlanStatus::kSolved) continue;
      ++f.solved;
      f.motion_s.push_back(p.motion_time_s);
      f.motions += 3;
      f.direct_motions += (p.direct ? 1 : 0) + (p.place_direct ? 1 : 0);
      f.from_above += p.transfer_from_above ? 1 : 0;
      f.places_via += p.place_via ? 1 : 0;
      f.places_up += p.place_up ? 1 : 0;
      f.roadmap_legs += (p.transfer_roadmap ? 1 : 0) + (p.place_roadmap ? 1 : 0);
      f.mended += p.segments_replanned;
    }
  }
  // The dense re-check, outside the timing.
  for (size_t i = 0; i < d.scenes.size(); ++i) {
    const PickPlan& p = d.shipped[i];
    if (p.status != PlanStatus::kSolved) continue;
    const ObjectModel& part = d.part;
    const CollisionWorld world = make_pick_world(d.scenes[i].scene.world, part, p.base_from_object, 0.003);
    RobotScratch scratch(d.planner->robot(), world);
    const CarriedPart held = d.planner->carried_part(p);
    const TrajectoryCheck c = d.planner->grasp_planner().check(p.trajectory, d.cell.scan_poses.front().joints, scratch,
                                                                0.0025, &held);
    if (!c.ok) {
      ++f.colliding;
      std::printf("colliding: %s scene %llu: %s (%s)\n", d.name.c_str(), static_cast<unsigned long long>(d.scenes[i].seed),
                  c.problem.c_str(), p.message.c_str());
      // Against the map, or the fixtures and the robot itself.
      const TrajectoryCheck m = d.planner->grasp_planner().check(p.trajectory, d.cell.scan_poses.front().joints, scratch,
                                                                0.0025, &held, GraspPlanner::CheckScope::kMapOnly);
      std::printf("  %s\n", m.ok ? "the map alone is free: a fixture, the bin or the robot itself" : "the map");
    }
  }
  state.counters["success"] = static_cast<double>(f.solved) / std::max(1, f.picks);
  state.counters["median_ms"] = quantile(f.ms, 0.5);
  state.counters["p95_ms"] = quantile(f.ms, 0.95);
  state.counters["colliding"] = f.colliding;
}

void BM_Cluttered_solvable_rrtstar_10s(benchmark::State& state) {
  const int platform = static_cast<int>(state.range(0));
  CellData& d = cell_data(platform);
  Figures& f = g_figures[platform];
  for (auto _ : state) {
    f.solvable_extra = 0;
    for (size_t i = 0; i < d.scenes.size(); ++i) {
      if (d.shipped.size() != d.scenes.size() || d.shipped[i].status == PlanStatus::kSolved) continue;
      // Solved without the roadmap: solvable, and a pick the roadmap lost.
      if (d.solved_without_roadmap.size() == d.scenes.size() && d.solved_without_roadmap[i]) {
        ++f.solvable_extra;
        continue;
      }
      const bench::BinScene& s = d.scenes[i];
      const PickPlan p = d.planner->plan(s.scene, s.estimates, plan_options(d, s.seed, "RRTstar", 10000, 60000));
      if (p.status == PlanStatus::kSolved) ++f.solvable_extra;
    }
  }
  state.counters["solvable_extra"] = f.solvable_extra;
}

void BM_Cluttered_best_of_three_1s(benchmark::State& state) {
  const int platform = static_cast<int>(state.range(0));
  CellData& d = cell_data(platform);
  Figures& f = g_figures[platform];
  for (auto _ : state) {
    f.motion_ratio.clear();
    f.slower.clear();
    f.within_10 = 0;
    for (size_t i = 0; i < d.scenes.size(); ++i) {
      if (d.shipped.size() != d.scenes.size() || d.shipped[i].status != PlanStatus::kSolved) continue;
      const bench::BinScene& s = d.scenes[i];
      double best = 0;
      for (const char* planner : {"RRTstar", "BITstar", "PRMstar"}) {
        PlanOptions po = plan_options(d, s.seed, planner, 1000, 3000);
        po.place_via_kept_way = false;  // the carried leg the reference planner's own
        po.use_roadmap = false;
        const PickPlan p = d.planner->plan(s.scene, s.estimates, po);
        if (p.status == PlanStatus::kSolved && (best == 0 || p.motion_time_s < best)) best = p.motion_time_s;
      }
      if (best <= 0) continue;
      const double ratio = d.shipped[i].motion_time_s / best;
      f.motion_ratio.push_back(ratio);
      if (ratio <= 1.10) {
        ++f.within_10;
      } else {
        char buf[64];
        std::snprintf(buf, sizeof buf, "scene %llu %.3f: ", static_cast<unsigned long long>(s.seed), ratio);
        f.slower.push_back(buf + d.shipped[i].message);
      }
    }
  }
  state.counters["motion_ratio_median"] = quantile(f.motion_ratio, 0.5);
}

void BM_Cluttered_place_ompl_default(benchmark::State& state) {
  const int platform = static_cast<int>(state.range(0));
  CellData& d = cell_data(platform);
  Figures& f = g_figures[platform];
  const GraspPlanner& gp = d.planner->grasp_planner();
  const auto bounds = planning_internal::compute_sweep_bounds(d.planner->robot());
  for (auto _ : state) {
    f.baseline = {};
    f.shipped_place_ms.clear();
    for (size_t i = 0; i < d.scenes.size(); ++i) {
      if (d.shipped.size() != d.scenes.size() || d.shipped[i].status != PlanStatus::kSolved) continue;
      const PickPlan& p = d.shipped[i];
      const Trajectory& t = p.trajectory;
      const JointVector lift = t.waypoints[static_cast<size_t>(t.stage_begin(TrajectoryStage::kPlace))];
      const CollisionWorld world = make_pick_world(d.scenes[i].scene.world, d.part, p.base_from_object, 0.003);
      RobotScratch scratch(d.planner->robot(), world);
      const CarriedPart held = d.planner->carried_part(p);
      // binpick's own place leg alone, for the same-run ratio: the straight line, the
      // ways the planner keeps to the place, then the default planner.
      {
        planning_internal::MotionChecker checker(scratch, *d.cell.robot, gp.joint_radii(), 0.005);
        checker.hold(true, &held, planning_internal::carried_radius(bounds, held));
        const auto kept = d.planner->place_ways(d.part.name, t.waypoints.front());
        std::vector<const std::vector<JointVector>*> ways;
        for (const auto& w : kept) ways.push_back(w.get());
        const Clock::time_point t0 = Clock::now();
        const planning_internal::Budget budget(t0 + std::chrono::milliseconds(250), checker, 0);
        benchmark::DoNotOptimize(planning_internal::plan_leg(checker, lift, {d.cell.place->joints}, ways, MotionOptions{}.planner,
                                                             d.scenes[i].seed, true, true, budget)
                                     .outcome);
        f.shipped_place_ms.push_back(ms_since(t0));
      }
      for (size_t v = 0; v < f.baseline.size(); ++v) {
        Figures::Baseline& b = f.baseline[v];
        planning_internal::MotionChecker checker(scratch, *d.cell.robot, gp.joint_radii(), 0.005);
        checker.hold(true, &held);  // the part checked at states, motion steps OMPL's own
        ++b.tried;
        const Clock::time_point t0 = Clock::now();
        const planning_internal::Budget budget(t0 + std::chrono::milliseconds(250), checker, 0);
        const planning_internal::OmplResult r = planning_internal::plan_ompl_default(
            checker, lift, {d.cell.place->joints}, d.scenes[i].seed, budget, v == 0 ? "" : "RRTConnect");
        b.ms.push_back(ms_since(t0));
        b.planner = r.planner;
        checker.hold(false);
        if (r.outcome != planning_internal::OmplOutcome::kExact) continue;
        ++b.solved;
        // The carried leg on its own, densely with the part: the start is the lift.
        Trajectory leg;
        for (const JointVector& q : r.path) append_waypoint(&leg, q, TrajectoryStage::kPlace);
        time_parameterize(&leg, d.cell.max_velocity, d.cell.max_acceleration);
        if (!gp.check(leg, lift, scratch, 0.0025, &held).ok) ++b.colliding;
      }
    }
  }
  state.counters["baseline_solved"] = f.baseline[0].solved;
  state.counters["baseline_colliding"] = f.baseline[0].colliding;
  state.counters["rrtconnect_solved"] = f.baseline[1].solved;
  state.counters["rrtconnect_colliding"] = f.baseline[1].colliding;
}

void BM_Cluttered_return_kept_vs_planned(benchmark::State& state) {
  const int platform = static_cast<int>(state.range(0));
  CellData& d = cell_data(platform);
  Figures& f = g_figures[platform];
  const GraspPlanner& gp = d.planner->grasp_planner();
  const JointVector start = d.cell.scan_poses.front().joints;
  for (auto _ : state) {
    f.kept_ms.clear();
    f.kept_full_ms.clear();
    f.fresh_ms.clear();
    for (size_t i = 0; i < d.scenes.size(); ++i) {
      if (d.shipped.size() != d.scenes.size() || d.shipped[i].status != PlanStatus::kSolved) continue;
      const PickPlan& p = d.shipped[i];
      const Trajectory& t = p.trajectory;
      Trajectory back;
      for (size_t k = static_cast<size_t>(t.stage_begin(TrajectoryStage::kReturn)); k < t.waypoints.size(); ++k) {
        append_waypoint(&back, t.waypoints[k], TrajectoryStage::kReturn);
      }
      time_parameterize(&back, d.cell.max_velocity, d.cell.max_acceleration);
      const CollisionWorld world = make_pick_world(d.scenes[i].scene.world, d.part, p.base_from_object, 0.003);
      RobotScratch scratch(d.planner->robot(), world);
      Clock::time_point t0 = Clock::now();
      benchmark::DoNotOptimize(gp.check(back, d.cell.place->joints, scratch, 0.005).ok);
      f.kept_full_ms.push_back(ms_since(t0));
      t0 = Clock::now();  // as a pick checks it: the map alone (its world has the cell's fixed geometry)
      benchmark::DoNotOptimize(
          gp.check(back, d.cell.place->joints, scratch, 0.005, nullptr, GraspPlanner::CheckScope::kMapOnly).ok);
      f.kept_ms.push_back(ms_since(t0));
      MotionOptions o;
      o.seed = d.scenes[i].seed;
      t0 = Clock::now();
      benchmark::DoNotOptimize(gp.plan_motion(d.cell.place->joints, start, scratch, o, 250).status);
      f.fresh_ms.push_back(ms_since(t0));
    }
  }
  state.counters["kept_median_ms"] = quantile(f.kept_ms, 0.5);
  state.counters["fresh_median_ms"] = quantile(f.fresh_ms, 0.5);
}

// The same picks as binpick ships them but without the cell's roadmap: what the roadmap gains.
void BM_Cluttered_without_roadmap(benchmark::State& state) {
  const int platform = static_cast<int>(state.range(0));
  CellData& d = cell_data(platform);
  Figures& f = g_figures[platform];
  for (auto _ : state) {
    f.solved_without = 0;
    f.ms_without.clear();
    d.solved_without_roadmap.clear();
    for (const bench::BinScene& s : d.scenes) {
      PlanOptions po = plan_options(d, s.seed, MotionOptions{}.planner, 250, 1000);
      po.use_roadmap = false;
      const PickPlan p = d.planner->plan(s.scene, s.estimates, po);
      f.ms_without.push_back(p.timings.total_ms);
      f.solved_without += p.status == PlanStatus::kSolved ? 1 : 0;
      d.solved_without_roadmap.push_back(p.status == PlanStatus::kSolved);
    }
  }
  state.counters["median_ms"] = quantile(f.ms_without, 0.5);
  state.counters["p95_ms"] = quantile(f.ms_without, 0.95);
}

BENCHMARK(BM_Cluttered_binpick)->Arg(1)->Arg(2)->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Cluttered_without_roadmap)->Arg(1)->Arg(2)->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Cluttered_solvable_rrtstar_10s)->Arg(1)->Arg(2)->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Cluttered_best_of_three_1s)->Arg(1)->Arg(2)->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Cluttered_place_ompl_default)->Arg(1)->Arg(2)->Iterations(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Cluttered_return_kept_vs_planned)->Arg(1)->Arg(2)->Iterations(1)->Unit(benchmark::kMillisecond);

void print_summary() {
  for (const auto& [platform, f] : g_figures) {
    const CellData& d = cell_data(platform);
    const int solvable = f.solved + f.solvable_extra;
    std::printf("\n%s: %d scenes; the planner built in %.0f ms (the kept ways and the cell's roadmap)\n", d.name.c_str(),
                f.picks, d.planner_ms);
    std::printf("  binpick: solved %d (%d of %d motions direct, %d transfers in from above, %d place legs along the kept "
                "way, %d straight up out of the bin, %d legs through the roadmap; %d refused stretches planned again), "
                "solvable (without the roadmap or RRT* 10 s) %d: %.1f%% of the solvable; pick median %.2f ms, p95 %.2f ms; motion median %.2f s; "
                "colliding cycles %d\n",
                f.solved, f.direct_motions, f.motions, f.from_above, f.places_via, f.places_up, f.roadmap_legs, f.mended,
                solvable, 100.0 * f.solved / std::max(1, solvable), quantile(f.ms, 0.5), quantile(f.ms, 0.95),
                quantile(f.motion_s, 0.5), f.colliding);
    if (!f.ms_without.empty()) {
      std::string lost;  // solved without the roadmap only
      for (size_t i = 0; i < d.scenes.size() && i < d.solved_without_roadmap.size() && i < d.shipped.size(); ++i) {
        if (d.solved_without_roadmap[i] && d.shipped[i].status != PlanStatus::kSolved) {
          lost += " " + std::to_string(d.scenes[i].seed);
        }
      }
      std::printf("  solved without the roadmap only: scenes%s\n", lost.empty() ? " none" : lost.c_str());
      std::printf("  without the roadmap: solved %d; pick median %.2f ms (ratio %.2f), p95 %.2f ms (ratio %.2f)\n",
                  f.solved_without, quantile(f.ms_without, 0.5), quantile(f.ms, 0.5) / std::max(1e-9, quantile(f.ms_without, 0.5)),
                  quantile(f.ms_without, 0.95), quantile(f.ms, 0.95) / std::max(1e-9, quantile(f.ms_without, 0.95)));
    }
    // What sets p95: the slowest picks, with what their grasps became.
    std::vector<size_t> order(d.shipped.size());
    for (size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::stable_sort(order.begin(), order.end(),
                     [&d](size_t a, size_t b) { return d.shipped[a].timings.total_ms > d.shipped[b].timings.total_ms; });
    // The slowest 5% and three more: the one that sets p95 is among them.
    const size_t shown = std::max<size_t>(6, order.size() / 20 + 3);
    std::printf("  slowest picks:\n");
    for (size_t r = 0; r < order.size() && r < shown; ++r) {
      const PickPlan& p = d.shipped[order[r]];
      std::printf("    scene %llu %.1f ms%s\n", static_cast<unsigned long long>(d.scenes[order[r]].seed), p.timings.total_ms,
                  p.tried.empty() ? (std::string(": ") + to_string(p.status)).c_str() : "");
      for (const GraspTry& g : p.tried) {
        std::printf("      %s %s %.1f ms %zu checks: %s\n", g.grasp_id.c_str(), to_string(g.status), g.plan_ms,
                    g.state_checks, g.message.c_str());
      }
    }
    std::printf("  statuses:");
    for (const auto& [name, n] : f.statuses) std::printf(" %s %d", name.c_str(), n);
    std::printf("\n  motion time / best of RRT*, BIT*, PRM* at 1 s: median %.3f, max %.3f; within 10%%: %d of %zu\n",
                quantile(f.motion_ratio, 0.5), quantile(f.motion_ratio, 1.0), f.within_10, f.motion_ratio.size());
    for (const std::string& line : f.slower) std::printf("    %s\n", line.c_str());
    std::printf("  the carried part's leg (250 ms): binpick median %.2f ms\n", quantile(f.shipped_place_ms, 0.5));
    for (size_t v = 0; v < f.baseline.size(); ++v) {
      const Figures::Baseline& b = f.baseline[v];
      std::printf("    OMPL %s (%s) solved %d of %d, median %.2f ms (ratio %.2f), colliding under the dense check %d\n",
                  v == 0 ? "out of the box" : "with RRTConnect", b.planner.c_str(), b.solved, b.tried,
                  quantile(b.ms, 0.5), quantile(b.ms, 0.5) / std::max(1e-9, quantile(f.shipped_place_ms, 0.5)),
                  b.colliding);
    }
    std::printf("  the way back: kept and checked against the map median %.2f ms (in full %.2f ms), planned afresh "
                "%.2f ms (ratio %.2f)\n",
                quantile(f.kept_ms, 0.5), quantile(f.kept_full_ms, 0.5), quantile(f.fresh_ms, 0.5),
                quantile(f.fresh_ms, 0.5) / std::max(1e-9, quantile(f.kept_ms, 0.5)));
  }
}

}  // namespace
}  // namespace binpick

int main(int argc, char** argv) {
  return binpick::bench::run_scene_benchmarks(argc, argv, &binpick::g_scene_count, binpick::print_summary);
}
