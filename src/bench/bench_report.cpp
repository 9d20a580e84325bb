// The benchmark report: one self-contained HTML file (inline CSS and SVG, no scripts, no
// network) with the run's facts, the per-planner summary, per-stage timing percentiles,
// distribution plots per planner, the statuses of failed plans, the per-scan table and
// the skipped scans with their reasons. All text from the inputs is HTML-escaped.
#include <algorithm>
#include <cmath>
#include <sstream>

#include "binpick/bench/bench.h"
#include "core/atomic_file.h"
#include "core/html_svg.h"

namespace binpick {
namespace {

using html::escape;
using html::fixed;
using html::PlotArea;
using html::Svg;

const char* const kPalette[] = {"#1f5fbf", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#17becf", "#8c564b", "#e377c2"};
std::string colour(size_t i) { return kPalette[i % (sizeof kPalette / sizeof kPalette[0])]; }

const char* const kStyle = R"(
.box { fill-opacity: 0.25; stroke-width: 1.4; }
.whisker { stroke-width: 1.2; }
.median { stroke-width: 2.5; }
.dot { fill-opacity: 0.55; }
td.fail { color: #b2182b; }
)";

std::string fact(const std::string& k, const std::string& v) {
  return "<div><dt>" + escape(k) + "</dt><dd>" + escape(v) + "</dd></div>";
}

std::string section_header(const BenchResult& r) {
  std::ostringstream o;
  o << "<h1>binpick planning benchmark</h1>\n<p class=\"sub\">" << escape(r.dataset) << " (" << to_string(r.format)
    << " format) on " << escape(r.cell) << ", started " << escape(r.started) << " UTC on " << escape(r.host) << "</p>\n";
  std::string planners;
  for (const auto& p : r.options.planners) planners += (planners.empty() ? "" : ", ") + p;
  o << "<dl class=\"facts\">" << fact("planners", r.options.filter_only ? "filter only" : planners)
    << fact("scans used", std::to_string(r.scans.size())) << fact("scans skipped", std::to_string(r.skipped.size()))
    << fact("runs per scan", std::to_string(r.options.runs)) << fact("budget per pick", fixed(r.options.budget_ms, 0) + " ms")
    << fact("seed", std::to_string(r.options.seed)) << fact("threads", std::to_string(r.options.threads))
    << fact("wall time", fixed(r.wall_s, 1) + " s") << "</dl>\n";
  return o.str();
}

std::string section_summary(const BenchResult& r) {
  std::ostringstream o;
  o << "<h2>Summary per planner</h2>\n<table><thead><tr><th>planner</th><th>plans</th><th>solved</th><th>success</th>"
       "<th>95% CI (Wilson)</th><th>direct</th><th>total p50 ms</th><th>total p95 ms</th><th>path p50 rad</th>"
       "<th>motion p50 s</th><th>cycle s</th><th>planned picks/h (95% CI)</th></tr></thead><tbody>\n";
  for (const PlannerSummary& s : r.summaries) {
    const StageStats& total = s.stages.at("total");
    o << "<tr><th>" << escape(s.planner) << "</th><td>" << s.runs << "</td><td>" << s.solved << "</td><td>"
      << fixed(s.success.p_hat, 3) << "</td><td>[" << fixed(s.success.ci95_wilson.lo, 3) << "; "
      << fixed(s.success.ci95_wilson.hi, 3) << "]</td><td>" << s.direct << "</td><td>" << fixed(total.p50, 1)
      << "</td><td>" << fixed(total.p95, 1) << "</td><td>"
      << (s.path_length_rad.count ? fixed(s.path_length_rad.p50, 2) : "-") << "</td><td>"
      << (s.motion_time_s.count ? fixed(s.motion_time_s.p50, 2) : "-") << "</td><td>"
      << (r.options.filter_only ? "-" : fixed(s.cycle_s, 2)) << "</td><td>"
      << (r.options.filter_only ? std::string("-")
                                : fixed(s.picks_per_hour.value, 0) + " [" + fixed(s.picks_per_hour.ci95.lo, 0) + "; " +
                                      fixed(s.picks_per_hour.ci95.hi, 0) + "]")
      << "</td></tr>\n";
  }
  o << "</tbody></table>\n<p class=\"note\">A plan is solved when a grasp was found feasible, planned and passed the "
       "independent dense collision check. \"direct\": solved by the straight joint-space transfer, without the "
       "planner. The cycle adds the cell's scan time, the planning time and, for a solved plan, its motion and the "
       "cell's gripper and place overhead; planned picks per hour count every solved plan as a pick (no outcome is "
       "simulated here: the experiment reports picks that held).</p>\n";
  return o.str();
}

std::string section_stages(const BenchResult& r) {
  std::ostringstream o;
  o << "<h2>Time per stage (ms)</h2>\n<table><thead><tr><th>planner</th><th>stage</th><th>mean</th><th>p50</th>"
       "<th>p90</th><th>p95</th><th>p99</th><th>max</th></tr></thead><tbody>\n";
  for (const PlannerSummary& s : r.summaries) {
    for (const char* stage : {"map", "filter", "plan", "validate", "total"}) {
      const auto it = s.stages.find(stage);
      if (it == s.stages.end()) continue;
      const StageStats& st = it->second;
      o << "<tr" << (std::string(stage) == "total" ? " class=\"total\"" : "") << "><th>" << escape(s.planner)
        << "</th><td>" << stage << "</td><td>" << fixed(st.mean, 2) << "</td><td>" << fixed(st.p50, 2) << "</td><td>"
        << fixed(st.p90, 2) << "</td><td>" << fixed(st.p95, 2) << "</td><td>" << fixed(st.p99, 2) << "</td><td>"
        << fixed(st.max, 2) << "</td></tr>\n";
    }
  }
  o << "</tbody></table>\n";
  return o.str();
}

// One row per planner: the values as dots (spread vertically by a fixed pattern), the
// box from the 25th to the 75th percentile, the median, whiskers to the 5th and 95th.
std::string distribution_plot(const BenchResult& r, const std::string& title, const std::string& unit,
                              double (*value)(const BenchRun&), bool solved_only) {
  std::vector<std::vector<double>> values(r.planners.size());
  double hi = 0;
  for (const BenchRun& x : r.runs) {
    if (solved_only && !x.solved) continue;
    const double v = value(x);
    if (!std::isfinite(v)) continue;
    values[static_cast<size_t>(x.planner)].push_back(v);
    hi = std::max(hi, v);
  }
  if (hi <= 0) return "";
  const double row_h = 46;
  const int height = static_cast<int>(70 + row_h * static_cast<double>(r.planners.size()));
  Svg svg(900, height, title, "plot");
  const PlotArea area(130, 20, 740, row_h * static_cast<double>(r.planners.size()), 0, hi * 1.05, 0, 1);
  // x axis only: the y axis holds the planners.
  double step = 1;
  const auto ticks = html::nice_ticks(0, hi * 1.05, 8, &step);
  for (double t : ticks) {
    const double px = area.x(t);
    svg.line(px, area.top, px, area.bottom(), "class=\"grid\"");
    svg.text(px, area.bottom() + 18, fixed(t, html::digits_for_step(step)), "class=\"tick\" text-anchor=\"middle\"");
  }
  svg.line(area.left, area.bottom(), area.right(), area.bottom(), "class=\"axis\"");
  svg.text(area.left + area.width / 2, area.bottom() + 36, title + " (" + unit + ")", "class=\"label\" text-anchor=\"middle\"");
  for (size_t p = 0; p < r.planners.size(); ++p) {
    const double y0 = area.top + row_h * static_cast<double>(p), mid = y0 + row_h / 2;
    const std::string c = colour(p);
    svg.text(area.left - 8, mid + 4, r.planners[p] + " (" + std::to_string(values[p].size()) + ")",
             "class=\"label\" text-anchor=\"end\"");
    const std::vector<double>& v = values[p];
    if (v.empty()) continue;
    for (size_t i = 0; i < v.size(); ++i) {
      const double jitter = (static_cast<double>((i * 37) % 17) / 16.0 - 0.5) * (row_h * 0.6);
      svg.circle(area.x(v[i]), mid + jitter, 2.2, "class=\"dot\" fill=\"" + c + "\"");
    }
    const double q05 = percentile(v, 0.05), q25 = percentile(v, 0.25), q50 = percentile(v, 0.5),
                 q75 = percentile(v, 0.75), q95 = percentile(v, 0.95);
    const std::string stroke = "stroke=\"" + c + "\"";
    svg.line(area.x(q05), mid, area.x(q25), mid, "class=\"whisker\" " + stroke);
    svg.line(area.x(q75), mid, area.x(q95), mid, "class=\"whisker\" " + stroke);
    svg.rect(area.x(q25), mid - row_h * 0.3, area.x(q75) - area.x(q25), row_h * 0.6,
             "class=\"box\" fill=\"" + c + "\" " + stroke);
    svg.line(area.x(q50), mid - row_h * 0.3, area.x(q50), mid + row_h * 0.3, "class=\"median\" " + stroke);
  }
  return svg.finish();
}

std::string section_distributions(const BenchResult& r) {
  std::ostringstream o;
  o << "<h2>Distributions per planner</h2>\n<p class=\"note\">Dots are single plans; the box spans the 25th to "
       "75th percentile with the median as a bar, the whiskers reach the 5th and 95th percentile. The count of "
       "plans is in brackets.</p>\n";
  o << distribution_plot(r, "Whole pick time", "ms", [](const BenchRun& x) { return x.timings.total_ms; }, false);
  if (!r.options.filter_only) {
    o << distribution_plot(r, "Motion planning time", "ms", [](const BenchRun& x) { return x.timings.plan_ms; }, false);
    o << distribution_plot(r, "Path length, solved plans", "rad", [](const BenchRun& x) { return x.path_length_rad; }, true);
    o << distribution_plot(r, "Estimated motion time, solved plans", "s", [](const BenchRun& x) { return x.motion_time_s; },
                           true);
  } else {
    o << distribution_plot(r, "Map time", "ms", [](const BenchRun& x) { return x.timings.map_ms; }, false);
    o << distribution_plot(r, "Filter time", "ms", [](const BenchRun& x) { return x.timings.filter_ms; }, false);
  }
  return o.str();
}

std::string section_statuses(const BenchResult& r) {
  std::vector<std::string> names;
  for (const PlannerSummary& s : r.summaries) {
    for (const auto& [status, n] : s.statuses) {
      (void)n;
      if (std::find(names.begin(), names.end(), status) == names.end()) names.push_back(status);
    }
  }
  std::sort(names.begin(), names.end());
  std::ostringstream o;
  o << "<h2>Outcome of the plans</h2>\n<table><thead><tr><th>status</th>";
  for (const PlannerSummary& s : r.summaries) o << "<th>" << escape(s.planner) << "</th>";
  o << "</tr></thead><tbody>\n";
  for (const std::string& n : names) {
    o << "<tr><th>" << escape(n) << "</th>";
    for (const PlannerSummary& s : r.summaries) {
      const auto it = s.statuses.find(n);
      o << "<td>" << (it == s.statuses.end() ? 0 : it->second) << "</td>";
    }
    o << "</tr>\n";
  }
  o << "</tbody></table>\n";
  return o.str();
}

std::string section_scans(const BenchResult& r) {
  std::ostringstream o;
  o << "<h2>Scans</h2>\n<table><thead><tr><th>scan</th><th>estimates</th>";
  for (const std::string& p : r.planners) o << "<th>" << escape(p) << " solved</th>";
  o << "<th>first failure</th></tr></thead><tbody>\n";
  for (size_t i = 0; i < r.scans.size(); ++i) {
    std::vector<int> solved(r.planners.size(), 0), runs(r.planners.size(), 0);
    std::string first_failure;
    for (const BenchRun& x : r.runs) {
      if (x.scan != static_cast<int>(i)) continue;
      runs[static_cast<size_t>(x.planner)]++;
      if (x.solved) {
        solved[static_cast<size_t>(x.planner)]++;
      } else if (first_failure.empty()) {
        first_failure = x.status + (x.message.empty() ? "" : ": " + x.message);
      }
    }
    o << "<tr><th>" << escape(r.scans[i].name) << "</th><td>" << r.scans[i].estimates << "</td>";
    for (size_t p = 0; p < r.planners.size(); ++p) {
      o << "<td" << (solved[p] < runs[p] ? " class=\"fail\"" : "") << ">" << solved[p] << " / " << runs[p] << "</td>";
    }
    o << "<td style=\"text-align:left\">" << escape(first_failure) << "</td></tr>\n";
  }
  o << "</tbody></table>\n";
  if (!r.skipped.empty()) {
    o << "<h2>Skipped scans</h2>\n<table><thead><tr><th>scan</th><th style=\"text-align:left\">reason</th></tr></thead>"
         "<tbody>\n";
    for (const SkippedScan& s : r.skipped) {
      o << "<tr><th>" << escape(s.name) << "</th><td style=\"text-align:left\">" << escape(s.reason) << "</td></tr>\n";
    }
    o << "</tbody></table>\n";
  }
  return o.str();
}

}  // namespace

std::string render_bench_report(const BenchResult& r) {
  std::ostringstream o;
  o << html::document_head("binpick bench: " + r.dataset, kStyle) << section_header(r) << section_summary(r)
    << section_stages(r) << section_distributions(r) << section_statuses(r) << section_scans(r) << html::document_tail();
  return o.str();
}

void write_bench_report(const BenchResult& result, const std::string& path) {
  write_file_atomically(path, render_bench_report(result));
}

}  // namespace binpick
