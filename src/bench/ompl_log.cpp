// The OMPL benchmark log (ompl::tools::Benchmark::saveResultsToStream's format, read by
// ompl_benchmark_statistics.py into the SQLite database Planner Arena shows):
//   OMPL version V / Experiment NAME / K experiment properties, "name TYPE = value" lines /
//   Running on HOST / Starting at DATE / <<<| setup |>>> / SEED is the random seed /
//   T seconds per run / M MB per run / R runs per planner / S seconds spent to collect the
//   data / E enum types, "name|value0|value1..." lines / P planners, then per planner: its
//   name, "0 common properties", "N properties for each run" and N "name TYPE" lines,
//   "X runs" and X lines of values each followed by "; ", and a "." line.
// One experiment per log: every (scan, run) pair is a run of each planner, so a planner's
// runs are the whole dataset; the scan and run indices are run properties.
#include <ompl/config.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "binpick/bench/bench.h"
#include "binpick/version.h"
#include "core/atomic_file.h"

namespace binpick {
namespace {

std::vector<std::string> status_names() {
  std::vector<std::string> names;
  for (int s = static_cast<int>(PlanStatus::kSolved); s <= static_cast<int>(PlanStatus::kCancelled); ++s) {
    names.push_back(to_string(static_cast<PlanStatus>(s)));
  }
  names.push_back("filtered");
  return names;
}

// No whitespace: the log's readers take the last whitespace-separated token of a line.
std::string token(std::string s) {
  for (char& c : s) {
    if (c == ' ' || c == '\t' || c == '\n' || c == '\r') c = '_';
  }
  return s.empty() ? "unnamed" : s;
}

std::string base_name(const std::string& path) {
  std::string p = path;
  while (p.size() > 1 && p.back() == '/') p.pop_back();
  const size_t slash = p.find_last_of('/');
  return slash == std::string::npos ? p : p.substr(slash + 1);
}

std::string real(double v) {
  if (!std::isfinite(v)) return "";
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

}  // namespace

std::string ompl_log_text(const BenchResult& r) {
  const std::vector<std::string> statuses = status_names();
  std::ostringstream o;
  o << "OMPL version " << OMPL_MAJOR_VERSION << '.' << OMPL_MINOR_VERSION << '.' << OMPL_PATCH_VERSION << "\n";
  o << "Experiment " << token("binpick_" + base_name(r.cell) + "_" + base_name(r.dataset)) << "\n";
  o << "4 experiment properties\n";
  o << "binpick_version STRING = " << token(kVersion) << "\n";
  o << "scans INTEGER = " << r.scans.size() << "\n";
  o << "scans_skipped INTEGER = " << r.skipped.size() << "\n";
  o << "dataset_format STRING = " << to_string(r.format) << "\n";
  o << "Running on " << token(r.host) << "\n";
  o << "Starting at " << r.started << "\n";
  o << "<<<|\n";
  o << "binpick bench: cell " << r.cell << ", scans " << r.dataset << " (" << to_string(r.format) << ")\n";
  o << "each run plans one pick (map, grasp filter, approach/retreat, transfer, independent validation);\n";
  o << "time is the whole pick, plan_time the motion planning part; budget " << r.options.budget_ms << " ms\n";
  o << "|>>>\n";
  o << r.options.seed << " is the random seed\n";
  o << real(r.options.budget_ms / 1000.0) << " seconds per run\n";
  o << "0 MB per run\n";
  o << r.scans.size() * static_cast<size_t>(r.options.runs) << " runs per planner\n";
  o << real(r.wall_s) << " seconds spent to collect the data\n";
  o << "1 enum types\n";
  o << "status";
  for (const std::string& s : statuses) o << '|' << s;
  o << "\n";
  o << r.planners.size() << " planners\n";
  const char* properties[] = {"time REAL",          "solved BOOLEAN",          "approximate solution BOOLEAN",
                              "correct solution BOOLEAN", "status ENUM",      "solution length REAL",
                              "motion time REAL",   "map time REAL",           "filter time REAL",
                              "plan time REAL",     "validate time REAL",      "feasible grasps INTEGER",
                              "grasps tried INTEGER", "direct transfer BOOLEAN", "scan INTEGER",
                              "run INTEGER"};
  const size_t n_props = sizeof properties / sizeof properties[0];
  for (size_t p = 0; p < r.planners.size(); ++p) {
    o << "geometric_" << token(r.planners[p]) << "\n";
    o << "0 common properties\n";
    o << n_props << " properties for each run\n";
    for (const char* prop : properties) o << prop << "\n";
    std::vector<const BenchRun*> runs;
    for (const BenchRun& x : r.runs) {
      if (x.planner == static_cast<int>(p)) runs.push_back(&x);
    }
    o << runs.size() << " runs\n";
    for (const BenchRun* x : runs) {
      const auto st = std::find(statuses.begin(), statuses.end(), x->status);
      const std::string values[] = {real(x->timings.total_ms / 1000.0),
                                    x->solved ? "1" : "0",
                                    "0",
                                    x->solved ? "1" : "0",
                                    std::to_string(st - statuses.begin()),
                                    x->solved && !r.options.filter_only ? real(x->path_length_rad) : "",
                                    x->solved && !r.options.filter_only ? real(x->motion_time_s) : "",
                                    real(x->timings.map_ms / 1000.0),
                                    real(x->timings.filter_ms / 1000.0),
                                    real(x->timings.plan_ms / 1000.0),
                                    real(x->timings.validate_ms / 1000.0),
                                    std::to_string(x->feasible_grasps),
                                    std::to_string(x->grasps_tried),
                                    x->direct ? "1" : "0",
                                    std::to_string(x->scan),
                                    std::to_string(x->run)};
      for (const std::string& v : values) o << v << "; ";
      o << "\n";
    }
    o << ".\n";
  }
  return o.str();
}

void write_ompl_log(const BenchResult& result, const std::string& path) {
  write_file_atomically(path, ompl_log_text(result));
}

}  // namespace binpick
