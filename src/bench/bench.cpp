#include "binpick/bench/bench.h"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <ctime>
#include <exception>
#include <mutex>
#include <nlohmann/json.hpp>
#include <set>
#include <thread>

#include "binpick/core/error.h"
#include "binpick/grasping/pick_scene.h"

namespace binpick {
namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

// splitmix64: one well-mixed seed from (seed, scan, run).
std::uint64_t mix(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

std::string utc_now() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%d %H:%M:%S", &tm);
  return buf;
}

std::string host_name() {
  char buf[256] = {0};
  if (gethostname(buf, sizeof buf - 1) != 0) return "unknown";
  return buf;
}

// Distance from the chosen estimate to the nearest ground truth of the same object.
double pose_error_mm(const Scan& scan, const ObjectPose& estimate, const Pose& base_from_sensor) {
  double best = -1;
  const Pose e = estimate.base_from_object(base_from_sensor);
  for (const ObjectPose& g : scan.ground_truth) {
    if (g.object != estimate.object) continue;
    const double d = translation_distance(e, g.base_from_object(base_from_sensor)) * 1000.0;
    if (best < 0 || d < best) best = d;
  }
  return best;
}

// Map and filter only: the scene and the object ranking plan() would start from, with
// every estimate filtered.
void filter_only(const PickPlanner& planner, const BenchOptions& o, const Scan& scan, BenchRun& r) {
  const Clock::time_point t0 = Clock::now();
  const PickScene scene =
      o.map ? make_pick_scene(planner.cell(), scan, *o.map) : make_pick_scene(planner.cell(), scan, o.planner.map);
  r.timings.map_ms = scene.map_ms;
  const std::vector<PickCandidate> candidates = planner.rank(scene, scan.estimates);
  r.timings.filter_ms = ms_since(t0) - scene.map_ms;
  r.timings.total_ms = ms_since(t0);
  if (candidates.empty()) {
    r.status = "no_object";
    r.message = scan.estimates.empty() ? "no pose estimates" : "no estimate of a known object";
    return;
  }
  const PickCandidate* first = &candidates.front();
  for (const PickCandidate& c : candidates) {
    if (c.rank == 0) first = &c;
  }
  r.object = first->object;
  r.feasible_grasps = first->feasible_grasps;
  r.solved = first->feasible_grasps > 0;
  r.status = r.solved ? "filtered" : "no_feasible_grasp";
  r.message = r.solved ? "estimate " + std::to_string(first->estimate_index) + " ranked first"
                       : "no feasible grasp for any of " + std::to_string(candidates.size()) + " estimates";
  r.pose_error_mm = pose_error_mm(scan, scan.estimates[static_cast<size_t>(first->estimate_index)], scene.base_from_sensor);
}

void plan_one(const PickPlanner& planner, const Scan& scan, const BenchOptions& o, BenchRun& r) {
  PlanOptions po;
  po.motion.planner = o.planners[static_cast<size_t>(r.planner)];
  po.motion.seed = r.seed;
  po.motion.direct_first = o.direct_first;
  po.motion.ways_from_above = o.direct_first;
  po.place_via_kept_way = o.direct_first;
  po.use_roadmap = o.direct_first;
  po.budget_ms = o.budget_ms;
  po.grasp_budget_ms = std::min(o.grasp_budget_ms, o.budget_ms);
  po.map = o.map;
  const PickPlan p = planner.plan(scan, scan.estimates, po);
  r.status = to_string(p.status);
  r.solved = p.status == PlanStatus::kSolved;
  r.message = p.message;
  r.object = p.object;
  r.grasp = p.grasp_id;
  r.feasible_grasps = p.feasible_grasps;
  r.grasps_tried = static_cast<int>(p.tried.size());
  r.direct = p.direct;
  r.transfer_from_above = p.transfer_from_above;
  r.place_direct = p.place_direct;
  r.place_via = p.place_via;
  r.place_up = p.place_up;
  r.transfer_roadmap = p.transfer_roadmap;
  r.place_roadmap = p.place_roadmap;
  r.segments_replanned = p.segments_replanned;
  r.return_kept = p.return_kept;
  r.timings = p.timings;
  if (r.solved) {
    r.path_length_rad = p.path_length_rad;
    r.motion_time_s = p.motion_time_s;
  }
  if (p.estimate_index >= 0) {
    const SensorCalibration& cal = planner.cell().sensor.calibration;
    const Pose base_from_sensor = cal.mount == SensorMount::Hand ? scan.base_from_sensor(cal.sensor_pose) : cal.sensor_pose;
    r.pose_error_mm = pose_error_mm(scan, scan.estimates[static_cast<size_t>(p.estimate_index)], base_from_sensor);
  }
}

PlannerSummary summarise(const BenchResult& res, int planner) {
  PlannerSummary s;
  s.planner = res.planners[static_cast<size_t>(planner)];
  std::map<std::string, std::vector<double>> stages;
  std::vector<double> length, motion, picked, cycle;
  for (const BenchRun& r : res.runs) {
    if (r.planner != planner) continue;
    ++s.runs;
    if (!res.options.filter_only) {
      picked.push_back(r.solved ? 1.0 : 0.0);
      cycle.push_back(res.cycle.scan_s + r.timings.total_ms / 1000.0 +
                      (r.solved ? r.motion_time_s + res.cycle.overhead_s : 0.0));
    }
    s.statuses[r.status]++;
    stages["map"].push_back(r.timings.map_ms);
    stages["filter"].push_back(r.timings.filter_ms);
    if (!res.options.filter_only) {
      stages["plan"].push_back(r.timings.plan_ms);
      stages["validate"].push_back(r.timings.validate_ms);
    }
    stages["total"].push_back(r.timings.total_ms);
    if (!r.solved) continue;
    ++s.solved;
    if (r.direct) ++s.direct;
    const bool place = res.has_place;
    s.transfers += place ? 3 : 1;
    s.direct_transfers += (r.direct ? 1 : 0) + (place && r.place_direct ? 1 : 0);
    s.transfers_from_above += r.transfer_from_above ? 1 : 0;
    s.returns_kept += place && r.return_kept ? 1 : 0;
    s.places_via += place && r.place_via ? 1 : 0;
    s.places_up += place && r.place_up ? 1 : 0;
    s.roadmap_legs += (r.transfer_roadmap ? 1 : 0) + (place && r.place_roadmap ? 1 : 0);
    s.segments_replanned += r.segments_replanned;
    if (!res.options.filter_only) {
      length.push_back(r.path_length_rad);
      motion.push_back(r.motion_time_s);
    }
  }
  if (s.runs > 0) s.success = summarize_proportion(s.runs, s.solved, s.planner);
  for (const auto& [name, v] : stages) s.stages[name] = stage_stats(v);
  s.path_length_rad = stage_stats(length);
  s.motion_time_s = stage_stats(motion);
  if (!cycle.empty()) {
    double sum = 0;
    for (double c : cycle) sum += c;
    s.cycle_s = sum / static_cast<double>(cycle.size());
    s.picks_per_hour = ratio_estimate(picked, cycle, 3600.0);
  }
  return s;
}

}  // namespace

void BenchOptions::validate() const {
  if (planners.empty()) throw InputError("bench options", "planners", "name at least one planner");
  const auto known = planner_names();
  for (const std::string& p : planners) {
    if (std::find(known.begin(), known.end(), p) == known.end()) {
      std::string list;
      for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
      throw InputError("bench options", "planners", "unknown planner '" + p + "'; known: " + list);
    }
  }
  if (std::set<std::string>(planners.begin(), planners.end()).size() != planners.size()) {
    throw InputError("bench options", "planners", "a planner is named twice");
  }
  if (runs < 1 || runs > 100000) throw InputError("bench options", "runs", "must be in [1, 100000]");
  if (!(budget_ms >= 0 && budget_ms <= 600000)) throw InputError("bench options", "budget_ms", "must be in [0, 600000]");
  if (!(grasp_budget_ms >= 0 && grasp_budget_ms <= 600000)) {
    throw InputError("bench options", "grasp_budget_ms", "must be in [0, 600000]");
  }
  if (threads < 0 || threads > 256) throw InputError("bench options", "threads", "must be in [0, 256] (0: all cores)");
}

std::uint64_t bench_seed(std::uint64_t seed, size_t scan, int run) {
  return mix(mix(seed) ^ mix(static_cast<std::uint64_t>(scan) * 0x100000001b3ULL + static_cast<std::uint64_t>(run)));
}

StageStats stage_stats(const std::vector<double>& v) {
  StageStats s;
  s.count = static_cast<int>(v.size());
  if (v.empty()) return s;
  double sum = 0;
  for (double x : v) sum += x;
  s.mean = sum / static_cast<double>(v.size());
  s.p50 = percentile(v, 0.5);
  s.p90 = percentile(v, 0.9);
  s.p95 = percentile(v, 0.95);
  s.p99 = percentile(v, 0.99);
  s.max = *std::max_element(v.begin(), v.end());
  return s;
}

BenchResult run_bench(const Cell& cell, const std::vector<ObjectModel>& objects, const ScanSet& set,
                      const BenchOptions& options) {
  options.validate();
  for (const std::string& name : set.object_names()) {
    if (std::none_of(objects.begin(), objects.end(), [&](const ObjectModel& m) { return m.name == name; })) {
      throw InputError(set.dir(), "", "the scans name object '" + name + "', which is not loaded");
    }
  }
  const Clock::time_point t0 = Clock::now();
  BenchResult res;
  res.cell = cell.source;
  res.cycle = cell.cycle;
  res.has_place = cell.place.has_value();
  res.dataset = set.dir();
  res.format = set.format();
  res.mapping_file = set.mapping_file();
  res.options = options;
  res.options.progress = nullptr;
  res.planners = options.filter_only ? std::vector<std::string>{"filter"} : options.planners;
  res.started = utc_now();
  res.host = host_name();
  res.skipped = set.skipped();

  PickPlannerOptions po = options.planner;
  po.recorder = nullptr;
  const PickPlanner planner(cell, objects, po);

  const size_t n_scans = set.size();
  const int n_planners = static_cast<int>(res.planners.size());
  const int per_scan = n_planners * options.runs;
  std::vector<std::vector<BenchRun>> per(n_scans);
  std::vector<BenchScan> scan_info(n_scans);
  std::vector<std::string> load_error(n_scans);
  std::atomic<size_t> next{0};
  std::atomic<int> done{0}, solved{0};
  std::mutex progress_mutex;
  const int total = static_cast<int>(n_scans) * per_scan;

  // An unexpected exception in a worker stops the run and is rethrown here, never
  // std::terminate.
  std::exception_ptr failure;
  std::mutex failure_mutex;
  auto work = [&] {
    for (size_t i = next++; i < n_scans; i = next++) {
      Scan scan;
      try {
        scan = set.load(i);
      } catch (const InputError& e) {
        load_error[i] = e.what();
        done += per_scan;
        continue;
      }
      scan_info[i] = {set.name(i), static_cast<int>(scan.estimates.size()), !scan.ground_truth.empty()};
      for (int p = 0; p < n_planners; ++p) {
        for (int run = 0; run < options.runs; ++run) {
          BenchRun r;
          r.planner = p;
          r.run = run;
          r.seed = bench_seed(options.seed, i, run);
          if (options.filter_only) {
            filter_only(planner, options, scan, r);
          } else {
            plan_one(planner, scan, options, r);
          }
          if (r.solved) ++solved;
          per[i].push_back(std::move(r));
          ++done;
          if (options.progress) {
            std::lock_guard<std::mutex> lock(progress_mutex);
            options.progress({done.load(), total, solved.load(), ms_since(t0) / 1000.0});
          }
        }
      }
    }
  };
  auto worker = [&] {
    try {
      work();
    } catch (...) {
      std::lock_guard<std::mutex> lock(failure_mutex);
      if (!failure) failure = std::current_exception();
      next = n_scans;  // the other workers stop after their current scan
    }
  };
  int threads = options.threads == 0 ? static_cast<int>(std::max(1u, std::thread::hardware_concurrency())) : options.threads;
  threads = std::max(1, std::min<int>(threads, static_cast<int>(n_scans)));
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
  for (std::thread& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);

  for (size_t i = 0; i < n_scans; ++i) {
    if (!load_error[i].empty()) {
      res.skipped.push_back({set.name(i), load_error[i]});
      continue;
    }
    const int index = static_cast<int>(res.scans.size());
    res.scans.push_back(scan_info[i]);
    for (BenchRun& r : per[i]) {
      r.scan = index;
      res.runs.push_back(std::move(r));
    }
  }
  if (res.scans.empty()) {
    throw InputError(set.dir(), "", "no scan could be read; first problem: " + res.skipped.front().reason);
  }
  for (int p = 0; p < n_planners; ++p) res.summaries.push_back(summarise(res, p));
  res.wall_s = ms_since(t0) / 1000.0;
  return res;
}

// ---------------------------------------------------------------------------------------
// JSON

namespace {

nlohmann::json stats_json(const StageStats& s) {
  return {{"count", s.count}, {"mean", s.mean}, {"p50", s.p50}, {"p90", s.p90},
          {"p95", s.p95},     {"p99", s.p99},   {"max", s.max}};
}

}  // namespace

std::string bench_json(const BenchResult& r, bool include_runs) {
  using nlohmann::json;
  json j;
  j["cell"] = r.cell;
  j["dataset"] = r.dataset;
  j["format"] = to_string(r.format);
  if (!r.mapping_file.empty()) j["mapping"] = r.mapping_file;
  j["options"] = {{"planners", r.options.planners}, {"runs", r.options.runs},   {"budget_ms", r.options.budget_ms},
                  {"grasp_budget_ms", r.options.grasp_budget_ms},
                  {"seed", r.options.seed},         {"threads", r.options.threads}, {"filter_only", r.options.filter_only},
                  {"direct_first", r.options.direct_first}};
  j["started"] = r.started;
  j["wall_s"] = r.wall_s;
  j["scans_used"] = r.scans.size();
  j["scans_skipped"] = r.skipped.size();
  json summary = json::object();
  for (const PlannerSummary& s : r.summaries) {
    json p;
    p["runs"] = s.runs;
    p["solved"] = s.solved;
    p["success_rate"] = s.success.p_hat;
    p["ci95_wilson"] = {s.success.ci95_wilson.lo, s.success.ci95_wilson.hi};
    p["statuses"] = s.statuses;
    p["direct"] = s.direct;
    p["transfers"] = {{"planned", s.transfers}, {"direct", s.direct_transfers},
                      {"from_above", s.transfers_from_above}, {"returns_kept", s.returns_kept},
                      {"places_via_kept_way", s.places_via}, {"places_up_out_of_the_bin", s.places_up},
                      {"roadmap", s.roadmap_legs}, {"segments_replanned", s.segments_replanned}};
    json stages = json::object();
    for (const auto& [name, st] : s.stages) stages[name] = stats_json(st);
    p["timings_ms"] = stages;
    p["path_length_rad"] = stats_json(s.path_length_rad);
    p["motion_time_s"] = stats_json(s.motion_time_s);
    if (!r.options.filter_only) {
      p["cycle_s"] = s.cycle_s;
      p["picks_per_hour"] = {{"value", s.picks_per_hour.value},
                             {"ci95", {s.picks_per_hour.ci95.lo, s.picks_per_hour.ci95.hi}}};
    }
    summary[s.planner] = p;
  }
  j["summary"] = summary;
  json scans = json::array();
  for (size_t i = 0; i < r.scans.size(); ++i) {
    json per_planner = json::object();
    for (size_t p = 0; p < r.planners.size(); ++p) {
      int runs = 0, solved = 0;
      std::map<std::string, int> statuses;
      std::vector<double> total, plan, length;
      for (const BenchRun& run : r.runs) {
        if (run.scan != static_cast<int>(i) || run.planner != static_cast<int>(p)) continue;
        ++runs;
        statuses[run.status]++;
        total.push_back(run.timings.total_ms);
        plan.push_back(run.timings.plan_ms);
        if (run.solved) {
          ++solved;
          length.push_back(run.path_length_rad);
        }
      }
      json e = {{"runs", runs}, {"solved", solved}, {"statuses", statuses}, {"total_ms_p50", percentile(total, 0.5)},
                {"plan_ms_p50", percentile(plan, 0.5)}};
      if (!length.empty()) e["path_length_rad_p50"] = percentile(length, 0.5);
      per_planner[r.planners[p]] = e;
    }
    scans.push_back({{"name", r.scans[i].name}, {"estimates", r.scans[i].estimates},
                     {"ground_truth", r.scans[i].ground_truth}, {"planners", per_planner}});
  }
  j["scans"] = scans;
  json skipped = json::array();
  for (const SkippedScan& s : r.skipped) skipped.push_back({{"name", s.name}, {"reason", s.reason}});
  j["skipped"] = skipped;
  if (include_runs) {
    json runs = json::array();
    for (const BenchRun& x : r.runs) {
      json e = {{"scan", r.scans[static_cast<size_t>(x.scan)].name},
                {"planner", r.planners[static_cast<size_t>(x.planner)]},
                {"run", x.run},
                {"seed", x.seed},
                {"status", x.status},
                {"solved", x.solved},
                {"message", x.message},
                {"object", x.object},
                {"grasp", x.grasp},
                {"feasible_grasps", x.feasible_grasps},
                {"grasps_tried", x.grasps_tried},
                {"direct", x.direct},
                {"transfer_from_above", x.transfer_from_above},
                {"direct_place", x.place_direct},
                {"return_kept", x.return_kept},
                {"place_via_kept_way", x.place_via},
                {"place_up_out_of_the_bin", x.place_up},
                {"transfer_roadmap", x.transfer_roadmap},
                {"place_roadmap", x.place_roadmap},
                {"segments_replanned", x.segments_replanned},
                {"timings_ms",
                 {{"map", x.timings.map_ms}, {"filter", x.timings.filter_ms}, {"plan", x.timings.plan_ms},
                  {"validate", x.timings.validate_ms}, {"total", x.timings.total_ms}}},
                {"path_length_rad", x.path_length_rad},
                {"motion_time_s", x.motion_time_s}};
      if (x.pose_error_mm >= 0) e["pose_error_mm"] = x.pose_error_mm;
      runs.push_back(e);
    }
    j["runs"] = runs;
  }
  return j.dump(2) + "\n";
}

}  // namespace binpick
