#include "binpick/experiment/report.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>
#include <string_view>
#include <utility>
#include <vector>

#include "core/atomic_file.h"
#include "core/html_svg.h"

namespace binpick {
namespace {

using html::digits_for_step;
using html::draw_axes;
using html::escape;
using html::fixed;
using html::legend_entry;
using html::nice_ticks;
using html::PlotArea;
using html::Point;
using html::Scale;
using html::Svg;

// ---------------------------------------------------------------------------------------
// Text helpers

// p-values span many decades: fixed down to 0.0001, then scientific.
std::string p_text(double p) {
  if (!std::isfinite(p)) return "n/a";
  if (p >= 1e-4) return fixed(p, 4);
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1e", p);
  return buf;
}

std::string interval_text(const Interval& ci) { return "[" + fixed(ci.lo, 3) + "; " + fixed(ci.hi, 3) + "]"; }

const char* const kBaselineColour = "#1f5fbf";
const char* const kUpdatedColour = "#d62728";
const char* const kLearningColour = "#8da9cf";

// ---------------------------------------------------------------------------------------
// Statistics helpers

bool is_baseline_set(const ExperimentResult& r, const ExperimentAttempt& a) {
  return a.priority_set == r.baseline.priority_set;
}

// ---------------------------------------------------------------------------------------
// 1. Header

std::string section_header(const ExperimentResult& r) {
  int step2 = 0, step4 = 0;
  for (const auto& a : r.attempts) (a.phase == ExperimentPhase::kBaseline ? step2 : step4)++;
  std::ostringstream o;
  o << "<header>\n<h1>Bin-picking experiment: " << escape(r.object) << " in " << escape(r.cell) << "</h1>\n"
    << "<p class=\"sub\">The four-step protocol of Ellekilde et al., Section V: baseline priorities, "
       "a learning batch, the Eq. (3) update, then interleaved attempts with both priority sets.</p>\n"
    << "<dl class=\"facts\">\n";
  auto fact = [&o](const std::string& k, const std::string& v_escaped) {
    o << "<div><dt>" << k << "</dt><dd>" << v_escaped << "</dd></div>\n";
  };
  fact("Cell", escape(r.cell));
  fact("Object", escape(r.object));
  fact("Policy", escape(r.policy));
  fact("Seed", std::to_string(r.seed));
  fact("N<sub>crit</sub>", fixed(r.n_crit, r.n_crit == std::floor(r.n_crit) ? 0 : 2));
  fact("Attempts", std::to_string(r.attempts.size()) + " (step 2: " + std::to_string(step2) +
                       ", step 4: " + std::to_string(step4) + ")");
  fact("Priority sets", escape(r.baseline.priority_set) + " / " + escape(r.updated.priority_set));
  if (r.merged) {
    fact("Run", escape(r.run) + ", merged from " + std::to_string(r.shards) + " shards");
    fact("Wall time", fixed(r.wall_s, 1) + " s (this process: the merge, or a local pool's shards and merge)");
  } else {
    fact("Wall time", fixed(r.wall_s, 1) + " s");
  }
  o << "</dl>\n</header>\n";
  return o.str();
}

// ---------------------------------------------------------------------------------------
// 2. Table I: the comparison of both priority sets in step 4.

std::string proportion_row(const std::string& name, const ProportionSummary& s) {
  std::ostringstream o;
  o << "<tr><th scope=\"row\">" << name << "</th><td>" << s.trials << "</td><td>" << s.successes << "</td><td>"
    << (s.trials - s.successes) << "</td><td>" << fixed(s.p_hat, 3) << "</td><td>" << interval_text(s.ci95_normal)
    << "</td><td>" << interval_text(s.ci95_wilson) << "</td></tr>\n";
  return o.str();
}

// "successes / trials = p-hat", or a dash when there was no trial.
std::string share_text(const ProportionSummary& p) {
  return p.trials > 0 ? std::to_string(p.successes) + " / " + std::to_string(p.trials) + " = " + fixed(p.p_hat, 3)
                      : std::string("&#8212;");
}

// What a plant manager measures, beside the paper's per-attempt table: per pick, per
// executed grasp, attempts per pick, the pick-clustered test and the paired run.
std::string section_views(const ExperimentResult& r) {
  std::ostringstream o;
  auto row = [&](const char* name, const ProportionSummary& a, const ProportionSummary& b, const std::string& z,
                 const std::string& p) {
    o << "<tr><th scope=\"row\">" << name << "</th><td>" << share_text(a) << "</td><td>" << share_text(b) << "</td><td>" << z
      << "</td><td>" << p << "</td></tr>\n";
  };
  o << "<h3>Per attempt, per pick, per executed grasp</h3>\n<table class=\"views\">\n<thead><tr><th></th><th>Baseline</th>"
    << "<th>" << escape(r.updated.priority_set) << "</th><th>z</th><th>p, one-sided</th></tr></thead>\n<tbody>\n";
  row("Per attempt (Eq. 1, Table I)", r.baseline_arm.per_attempt, r.updated_arm.per_attempt, fixed(r.z_test.z, 3),
      p_text(r.z_test.p_value));
  row("Per attempt, pick-clustered SE", r.baseline_arm.per_attempt, r.updated_arm.per_attempt, fixed(r.clustered.z, 3),
      p_text(r.clustered.p_value));
  row("Per pick", r.baseline_arm.per_pick, r.updated_arm.per_pick, fixed(r.z_per_pick.z, 3), p_text(r.z_per_pick.p_value));
  row("Per executed grasp", r.baseline_arm.per_executed, r.updated_arm.per_executed, fixed(r.z_per_executed.z, 3),
      p_text(r.z_per_executed.p_value));
  o << "<tr><th scope=\"row\">Attempts per pick</th><td>" << fixed(r.baseline_arm.attempts_per_pick, 2) << "</td><td>"
    << fixed(r.updated_arm.attempts_per_pick, 2) << "</td><td></td><td></td></tr>\n";
  o << "<tr><th scope=\"row\">Cycle time, mean (s)</th><td>" << fixed(r.baseline_arm.cycle_s, 2) << "</td><td>"
    << fixed(r.updated_arm.cycle_s, 2) << "</td><td></td><td></td></tr>\n";
  auto pph = [](const RatioEstimate& e) {
    return fixed(e.value, 0) + " [" + fixed(e.ci95.lo, 0) + "; " + fixed(e.ci95.hi, 0) + "]";
  };
  o << "<tr class=\"pph\"><th scope=\"row\">Picks per hour (95% CI)</th><td>" << pph(r.baseline_arm.picks_per_hour)
    << "</td><td>" << pph(r.updated_arm.picks_per_hour) << "</td><td></td><td></td></tr>\n";
  if (r.paired.per_pick.pairs > 0) {
    const PairedTest& t = r.paired.per_pick;
    o << "<tr class=\"paired\"><th scope=\"row\">Paired picks (" << t.pairs << " pairs)</th><td>" << fixed(t.p_a, 3)
      << " (alone " << t.only_a << ")</td><td>" << fixed(t.p_b, 3) << " (alone " << t.only_b << ")</td><td>"
      << fixed(t.z, 3) << "</td><td>" << p_text(t.p_value) << "</td></tr>\n";
  }
  o << "</tbody>\n</table>\n"
    << "<p class=\"note\">A pick is one scan: it succeeds when its executed grasp holds the part; its "
       "planning failures are attempts too, and a pick with no feasible grasp for any part is a failed pick. The "
       "cycle time adds the cell's scan time, the planning time, the planned motion and the cell's gripper and place "
       "overhead of an executed pick; picks per hour are successful picks per hour of cycles. Attempts of one pick share the pile, so the clustered standard errors ("
    << fixed(r.clustered.se_a, 4) << " / " << fixed(r.clustered.se_b, 4) << " against binomial "
    << fixed(r.clustered.binomial_se_a, 4) << " / " << fixed(r.clustered.binomial_se_b, 4)
    << ") are the honest ones. Paired picks plan the same scan with both sets and decide both on the same true pile "
       "and outcome draws (McNemar's test on the picks only one set got right).</p>\n";
  return o.str();
}

std::string section_table(const ExperimentResult& r) {
  const ZTest& t = r.z_test;
  const LjungBox& lb = r.autocorrelation;
  std::ostringstream o;
  o << "<section id=\"table\">\n<h2>Comparison of the priority sets (Table I)</h2>\n"
    << "<table class=\"table1\">\n<thead><tr><th></th><th>Total</th><th>Success</th><th>Failure</th>"
       "<th>P&#770;</th><th>Confidence Interval (95%)</th><th>Wilson interval (95%)</th></tr></thead>\n<tbody>\n"
    << proportion_row("Baseline priorities", r.baseline_stats) << proportion_row("Updated priorities", r.updated_stats)
    << "</tbody>\n</table>\n"
    << "<table class=\"tests\">\n<thead><tr><th>z (Eq. 4)</th><th>p, one-sided</th><th>p, two-sided</th>"
       "<th>Pooled P&#770;</th><th>Ljung-Box Q</th><th>Lags</th><th>p (Ljung-Box)</th></tr></thead>\n<tbody><tr>"
    << "<td>" << fixed(t.z, 3) << "</td><td>" << p_text(t.p_value) << "</td><td>" << p_text(t.p_value_two_sided)
    << "</td><td>" << fixed(t.pooled, 3) << "</td><td>" << fixed(lb.q, 2) << "</td><td>" << lb.lags << "</td><td>"
    << p_text(lb.p_value) << "</td></tr></tbody>\n</table>\n";

  // The one-sided test of Eq. (4): H0 "the updated set is no better than the baseline".
  const bool significant = t.p_value < 0.05;
  const bool independent = lb.p_value >= 0.05;
  o << "<p class=\"verdict " << (significant ? "yes" : "no") << "\">";
  if (significant) {
    o << "The updated priorities succeed more often than the baseline priorities, significant at the 5% level "
         "(one-sided p = "
      << p_text(t.p_value) << ").";
  } else {
    o << "The difference is not significant at the 5% level (one-sided p = " << p_text(t.p_value)
      << "): these attempts do not show that the updated priorities are better.";
  }
  if (lb.lags < 1) {
    o << " The outcomes were not checked for autocorrelation, so the Bernoulli assumption "
         "behind the intervals is untested.";
  } else {
    o << " The Ljung-Box check over " << lb.lags << " lags gives p = " << p_text(lb.p_value) << ", so "
      << (independent ? "there is no evidence of autocorrelation and the Bernoulli assumption behind the intervals holds."
                      : "the outcomes are autocorrelated and the Bernoulli assumption behind the intervals is doubtful.");
  }
  o << "</p>\n";
  const ProportionSummary& lbatch = r.learning_batch;
  o << "<p class=\"note\">Learning batch (step 2, baseline priorities): " << lbatch.trials << " attempts, "
    << lbatch.successes << " successes, P&#770; = " << fixed(lbatch.p_hat, 3) << " "
    << interval_text(lbatch.ci95_normal) << ". The 95% intervals are the normal approximation "
       "P&#770; &#177; 1.96 &#8730;(P&#770;(1 &#8722; P&#770;)/N) used by the paper; the Wilson score interval "
       "is shown alongside.</p>\n";
  o << section_views(r) << "</section>\n";
  return o.str();
}

// ---------------------------------------------------------------------------------------
// 3. Grasp priority maps (Fig. 3)

// Green (priority 1, best) through yellow to red (the worst level), linear in rank.
std::string priority_colour(int priority, int levels) {
  const double t = levels > 1 ? std::clamp((priority - 1.0) / (levels - 1.0), 0.0, 1.0) : 0.0;
  static const std::array<std::array<double, 3>, 3> stops{{{26, 152, 80}, {240, 200, 0}, {215, 48, 39}}};
  const double s = t * 2.0;
  const int i = std::min(1, static_cast<int>(s));
  const double f = s - i;
  char buf[16];
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x",
                static_cast<int>(std::lround(stops[i][0] + f * (stops[i + 1][0] - stops[i][0]))),
                static_cast<int>(std::lround(stops[i][1] + f * (stops[i + 1][1] - stops[i][1]))),
                static_cast<int>(std::lround(stops[i][2] + f * (stops[i + 1][2] - stops[i][2]))));
  return buf;
}

// A view of the object frame: which coordinates go right and up on the page.
struct View {
  const char* key;   // "xy" or "xz"
  const char* title;
  int right, up;     // coordinate indices
  const char* right_name;
  const char* up_name;
};
const View kViews[] = {{"xy", "Top view (x-y)", 0, 1, "x", "y"}, {"xz", "Side view (x-z)", 0, 2, "x", "z"}};

// Where the tool comes from: the marker sits this far back from the TCP along the
// approach, so grasps sharing a TCP point but approaching differently stay apart.
double marker_offset(const ObjectModel& object) {
  const Eigen::Vector3d extent = object.mesh ? (object.mesh_max() - object.mesh_min()).eval() : Eigen::Vector3d(0.1, 0.1, 0.1);
  return 0.3 * extent.maxCoeff();
}

struct MarkerGeometry {
  Eigen::Vector3d tcp, marker;
};

MarkerGeometry marker_geometry(const Grasp& g, double offset) {
  const Eigen::Vector3d approach_in_object = g.object_from_tcp.linear() * g.approach_in_tcp;
  const Eigen::Vector3d tcp = g.object_from_tcp.translation();
  return {tcp, tcp - offset * approach_in_object};
}

// Attempts and successes per grasp id over the whole run (for the markers' tooltips).
std::map<std::string, std::pair<int, int>> attempts_per_grasp(const ExperimentResult& r) {
  std::map<std::string, std::pair<int, int>> counts;
  for (const auto& a : r.attempts) {
    if (a.grasp_id.empty()) continue;
    auto& c = counts[a.grasp_id];
    ++c.first;
    if (a.success) ++c.second;
  }
  return counts;
}

void priority_legend(Svg& svg, double x, double y, int levels) {
  svg.text(x, y, "Priority:", "class=\"legend\"");
  x += 62;
  if (levels <= 6) {
    for (int p = 1; p <= levels; ++p) {
      svg.circle(x + 5, y - 4, 5, "fill=\"" + priority_colour(p, levels) + "\" stroke=\"#333\" stroke-width=\"0.6\"");
      svg.text(x + 14, y, std::to_string(p) + (p == 1 ? " (best)" : ""), "class=\"legend\"");
      x += p == 1 ? 68 : 30;
    }
    return;
  }
  // A ranking of n grasps: a stepped green-yellow-red bar.
  svg.text(x, y, "1 (best)", "class=\"legend\"");
  x += 56;
  const int steps = 40;
  for (int i = 0; i < steps; ++i) {
    const int p = 1 + static_cast<int>(std::lround(i * (levels - 1.0) / (steps - 1)));
    svg.rect(x + i * 4, y - 10, 4.2, 11, "fill=\"" + priority_colour(p, levels) + "\"");
  }
  svg.text(x + steps * 4 + 6, y, std::to_string(levels), "class=\"legend\"");
}

// The colour level of each grasp: its priority, or, for a ranking drawn beside a
// database of fewer levels (`levels_of`), the level it would have with the same number
// of grasps per level (the best k_1 ranks green as the engineer's k_1 level-1 grasps,
// and so on), so that both maps read on one scale.
std::map<std::string, int> colour_levels(const GraspDatabase& db, const GraspDatabase* levels_of, int* levels) {
  std::map<std::string, int> out;
  *levels = db.priority_levels;
  if (levels_of == nullptr || levels_of->priority_levels >= db.priority_levels) {
    for (const Grasp& g : db.grasps) out[g.id] = g.priority;
    return out;
  }
  std::vector<size_t> quota(static_cast<size_t>(levels_of->priority_levels) + 1, 0);
  for (const Grasp& g : levels_of->grasps) ++quota[static_cast<size_t>(std::clamp(g.priority, 1, levels_of->priority_levels))];
  std::vector<size_t> rank(db.grasps.size());
  for (size_t i = 0; i < rank.size(); ++i) rank[i] = i;
  std::stable_sort(rank.begin(), rank.end(), [&](size_t a, size_t b) {
    const Grasp& ga = db.grasps[a];
    const Grasp& gb = db.grasps[b];
    if (ga.priority != gb.priority) return ga.priority < gb.priority;
    return ga.success_estimate.value_or(-1) > gb.success_estimate.value_or(-1);
  });
  size_t level = 1, used = 0;
  for (size_t i : rank) {
    while (level < quota.size() - 1 && used >= quota[level]) {
      used = 0;
      ++level;
    }
    out[db.grasps[i].id] = static_cast<int>(level);
    ++used;
  }
  *levels = levels_of->priority_levels;
  return out;
}

std::string priority_map_panel(const std::string& title, const std::string& panel_key, const GraspDatabase& db,
                               const ObjectModel& object, const ExperimentResult& r,
                               const GraspDatabase* levels_of = nullptr) {
  const int width = 1040, height = 400;
  const double view_w = 480, view_h = 320, top = 40;
  const double offset = marker_offset(object);
  const auto counts = attempts_per_grasp(r);
  int colour_scale = 0;
  const std::map<std::string, int> colour_level = colour_levels(db, levels_of, &colour_scale);
  // The best few grasps carry their id as a label, readable without hovering.
  std::vector<size_t> best(db.grasps.size());
  for (size_t i = 0; i < best.size(); ++i) best[i] = i;
  std::stable_sort(best.begin(), best.end(), [&](size_t a, size_t b) {
    if (db.grasps[a].priority != db.grasps[b].priority) return db.grasps[a].priority < db.grasps[b].priority;
    return db.grasps[a].success_estimate.value_or(-1) > db.grasps[b].success_estimate.value_or(-1);
  });
  best.resize(std::min<size_t>(best.size(), 6));

  // Draw the worst priorities first so the best ones stay visible where markers overlap.
  std::vector<size_t> order(db.grasps.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t a, size_t b) { return db.grasps[a].priority > db.grasps[b].priority; });

  Svg svg(width, height, title, "priority-map");
  svg.raw("<g data-panel=\"" + panel_key + "\">\n");
  svg.text(20, 22, title, "class=\"panel-title\"");
  for (size_t v = 0; v < 2; ++v) {
    const View& view = kViews[v];
    const double left = 20 + v * (view_w + 40);
    // One scale for both axes (true shape), fitted to the mesh and every marker.
    double lo_r = 1e9, hi_r = -1e9, lo_u = 1e9, hi_u = -1e9;
    auto extend = [&](const Eigen::Vector3d& p) {
      lo_r = std::min(lo_r, p[view.right]);
      hi_r = std::max(hi_r, p[view.right]);
      lo_u = std::min(lo_u, p[view.up]);
      hi_u = std::max(hi_u, p[view.up]);
    };
    if (object.mesh) {
      for (const auto& p : object.mesh->vertices) extend(p);
    }
    for (const auto& g : db.grasps) {
      const auto m = marker_geometry(g, offset);
      extend(m.tcp);
      extend(m.marker);
    }
    if (lo_r > hi_r) lo_r = -0.05, hi_r = 0.05, lo_u = -0.05, hi_u = 0.05;
    const double margin = 14;
    const double s = std::min((view_w - 2 * margin) / std::max(1e-6, hi_r - lo_r),
                              (view_h - 2 * margin) / std::max(1e-6, hi_u - lo_u));
    const double cx = left + view_w / 2, cy = top + view_h / 2;
    const double mid_r = (lo_r + hi_r) / 2, mid_u = (lo_u + hi_u) / 2;
    auto to_px = [&](const Eigen::Vector3d& p) {
      return Point{cx + (p[view.right] - mid_r) * s, cy - (p[view.up] - mid_u) * s};
    };

    svg.rect(left, top, view_w, view_h, "class=\"view-frame\"");
    svg.text(left + 8, top + 18, view.title, "class=\"view-title\"");
    // The part's silhouette: every projected triangle filled (edge-on ones skipped).
    if (object.mesh) {
      svg.raw("<g class=\"silhouette\">\n");
      for (const auto& tri : object.mesh->triangles) {
        const Point a = to_px(object.mesh->vertices[tri[0]]), b = to_px(object.mesh->vertices[tri[1]]),
                    c = to_px(object.mesh->vertices[tri[2]]);
        const double area2 = std::abs((b.x - a.x) * (c.y - a.y) - (c.x - a.x) * (b.y - a.y));
        if (area2 < 0.5) continue;
        svg.polygon({a, b, c}, "");
      }
      svg.raw("</g>\n");
    }
    for (size_t i : order) {
      const Grasp& g = db.grasps[i];
      const auto m = marker_geometry(g, offset);
      const Point tcp = to_px(m.tcp), mk = to_px(m.marker);
      const std::string colour = priority_colour(colour_level.at(g.id), colour_scale);
      svg.line(tcp.x, tcp.y, mk.x, mk.y, "class=\"approach\"");
      const auto it = counts.find(g.id);
      std::string tip = g.id + ": priority " + std::to_string(g.priority) + " of " +
                        std::to_string(db.priority_levels) + ", tool " + g.tool;
      if (it != counts.end()) {
        tip += "; " + std::to_string(it->second.first) + " attempts, " + std::to_string(it->second.second) +
               " successes in this run";
      }
      svg.circle(mk.x, mk.y, 4.5,
                 "class=\"grasp\" data-view=\"" + std::string(view.key) + "\" data-grasp=\"" + escape(g.id) +
                     "\" data-priority=\"" + std::to_string(g.priority) + "\" fill=\"" + colour + "\"",
                 tip);
    }
    for (size_t rank = 0; rank < best.size(); ++rank) {
      const Grasp& g = db.grasps[best[rank]];
      const Point mk = to_px(marker_geometry(g, offset).marker);
      svg.text(mk.x + 6, mk.y - 6 - 9.0 * static_cast<double>(rank % 2), g.id, "class=\"grasp-id\"");
    }
    // Axis directions and a scale bar.
    const double ax = left + 14, ay = top + view_h - 14;
    svg.line(ax, ay, ax + 30, ay, "class=\"frame-axis\"");
    svg.line(ax, ay, ax, ay - 30, "class=\"frame-axis\"");
    svg.text(ax + 34, ay + 4, view.right_name, "class=\"tick\"");
    svg.text(ax - 3, ay - 34, view.up_name, "class=\"tick\"");
    double bar_m = 0.001;
    for (double cand : {0.001, 0.002, 0.005, 0.01, 0.02, 0.05, 0.1, 0.2, 0.5}) {
      if (cand * s <= view_w / 4) bar_m = cand;
    }
    const double bx = left + view_w - 14 - bar_m * s, by = top + view_h - 14;
    svg.line(bx, by, bx + bar_m * s, by, "class=\"scale-bar\"");
    svg.text(bx + bar_m * s / 2, by - 6, fixed(bar_m * 1000, 0) + " mm", "class=\"tick\" text-anchor=\"middle\"");
  }
  priority_legend(svg, 20, top + view_h + 30, colour_scale);
  if (colour_scale != db.priority_levels) {
    svg.text(260, top + view_h + 30,
             "ranks 1-" + std::to_string(db.priority_levels) + " coloured by the baseline's level sizes", "class=\"legend\"");
  }
  svg.text(width - 20, top + view_h + 30,
           std::to_string(db.grasps.size()) + " grasps, priority set \u201c" + db.priority_set + "\u201d",
           "class=\"legend\" text-anchor=\"end\"");
  svg.raw("</g>\n");
  return svg.finish();
}

std::string section_priority_maps(const ExperimentResult& r, const ObjectModel& object) {
  std::ostringstream o;
  o << "<section id=\"priority-map\">\n<h2>Grasp priority map before and after learning (Fig. 3)</h2>\n"
    << "<p class=\"note\">Each circle is one grasp of the database, drawn on its approach line a short way back "
       "from the gripper's TCP (where the thin line starts), over the part's silhouette in the object frame. "
       "Colour: priority, green = 1 (best) through yellow to red (worst); an updated ranking is coloured on the "
       "baseline's scale (its best ranks as many green as the engineer's level 1, and so on). The best six grasps "
       "carry their ids; hover any marker for its id and counts, or read every grasp in the table below.</p>\n"
    << priority_map_panel("Baseline priorities (step 1)", "baseline", r.baseline, object, r)
    << priority_map_panel("Updated priorities (step 3, Eq. 3)", "updated", r.updated, object, r, &r.baseline)
    << "</section>\n";
  return o.str();
}

// ---------------------------------------------------------------------------------------
// 4. Normal distributions of P-hat (Fig. 4/5)

double normal_pdf(double x, double mean, double sd) {
  constexpr double kSqrtTwoPi = 2.5066282746310002;
  const double u = (x - mean) / sd;
  return std::exp(-0.5 * u * u) / (sd * kSqrtTwoPi);
}

std::string section_distributions(const ExperimentResult& r) {
  struct Curve {
    const ProportionSummary* s;
    const char* name;
    const char* colour;
    const char* key;
  };
  const Curve curves[] = {{&r.baseline_stats, "Baseline priorities", kBaselineColour, "baseline"},
                          {&r.updated_stats, "Updated priorities", kUpdatedColour, "updated"}};
  auto sd_of = [](const ProportionSummary& s) {
    return s.trials > 0 ? std::sqrt(s.p_hat * (1 - s.p_hat) / static_cast<double>(s.trials)) : 0.0;
  };
  // x range: both means +/- 4 sd, within [0, 1]; y range: the taller peak.
  double x0 = 1, x1 = 0, ymax = 0;
  for (const auto& c : curves) {
    if (c.s->trials == 0) continue;
    const double sd = sd_of(*c.s);
    x0 = std::min(x0, c.s->p_hat - 4 * sd - 0.01);
    x1 = std::max(x1, c.s->p_hat + 4 * sd + 0.01);
    if (sd > 0) ymax = std::max(ymax, normal_pdf(c.s->p_hat, c.s->p_hat, sd));
  }
  x0 = std::max(0.0, x0);
  x1 = std::min(1.0, x1);
  if (!(x1 > x0)) x0 = 0, x1 = 1;
  if (!(ymax > 0)) ymax = 1;

  Svg svg(1040, 380, "Normal distributions of the estimated success probabilities", "distributions");
  const PlotArea area(80, 50, 920, 270, x0, x1, 0, ymax * 1.08);
  draw_axes(svg, area, "Success probability P\u0302", "Probability density");
  double ly = 24;
  for (const auto& c : curves) {
    const ProportionSummary& s = *c.s;
    if (s.trials == 0) continue;
    const double sd = sd_of(s);
    const std::string stroke = std::string("stroke=\"") + c.colour + "\"";
    if (sd > 0) {
      // The 95% interval shaded under the curve, then the curve.
      std::vector<Point> band{{area.x(s.ci95_normal.lo), area.y(0)}};
      std::vector<Point> curve;
      const int samples = 300;
      for (int i = 0; i <= samples; ++i) {
        const double x = x0 + (x1 - x0) * i / samples;
        curve.push_back({area.x(x), area.y(normal_pdf(x, s.p_hat, sd))});
      }
      for (int i = 0; i <= 60; ++i) {
        const double x = s.ci95_normal.lo + (s.ci95_normal.hi - s.ci95_normal.lo) * i / 60;
        band.push_back({area.x(x), area.y(normal_pdf(x, s.p_hat, sd))});
      }
      band.push_back({area.x(s.ci95_normal.hi), area.y(0)});
      svg.polygon(band, std::string("class=\"ci-band\" data-set=\"") + c.key + "\" fill=\"" + c.colour + "\"");
      svg.polyline(curve, std::string("class=\"density\" data-set=\"") + c.key + "\" " + stroke);
    }
    svg.line(area.x(s.p_hat), area.y(0), area.x(s.p_hat), area.top, "class=\"mean-line\" " + stroke);
    for (double b : {s.ci95_normal.lo, s.ci95_normal.hi}) {
      svg.line(area.x(b), area.y(0), area.x(b), area.y(0) - 10, "stroke-width=\"2\" " + stroke);
    }
    legend_entry(svg, 100 + (c.key[0] == 'b' ? 0 : 460), ly, c.colour,
                 std::string(c.name) + ": P\u0302 = " + fixed(s.p_hat, 3) + ", N = " + std::to_string(s.trials) +
                     ", 95% " + interval_text(s.ci95_normal),
                 false);
  }
  std::ostringstream o;
  o << "<section id=\"distributions\">\n<h2>Distributions of P&#770; (Fig. 4/5)</h2>\n"
    << "<p class=\"note\">N(P&#770;, P&#770;(1 &#8722; P&#770;)/N) for the step-4 attempts of each set; the shaded "
       "area and the ticks on the axis mark the 95% interval, the vertical line P&#770;.</p>\n"
    << svg.finish() << "</section>\n";
  return o.str();
}

// ---------------------------------------------------------------------------------------
// 5. Success rate over time

// Rolling mean of the last `window` outcomes of one series, plotted from the first full
// window on (a series shorter than the window gets one window of its own length).
std::vector<std::pair<int, double>> rolling_success(const std::vector<std::pair<int, bool>>& series, size_t window) {
  std::vector<std::pair<int, double>> out;
  if (series.empty()) return out;
  window = std::min(window, series.size());
  int sum = 0;
  for (size_t i = 0; i < series.size(); ++i) {
    sum += series[i].second ? 1 : 0;
    if (i >= window) sum -= series[i - window].second ? 1 : 0;
    if (i + 1 >= window) out.push_back({series[i].first, static_cast<double>(sum) / static_cast<double>(window)});
  }
  return out;
}

std::string section_success_over_time(const ExperimentResult& r) {
  std::vector<std::pair<int, bool>> learning, ab_base, ab_upd;
  int last_step2 = -1, max_index = 0;
  for (const auto& a : r.attempts) {
    max_index = std::max(max_index, a.index);
    if (a.phase == ExperimentPhase::kBaseline) {
      learning.push_back({a.index, a.success});
      last_step2 = std::max(last_step2, a.index);
    } else {
      (is_baseline_set(r, a) ? ab_base : ab_upd).push_back({a.index, a.success});
    }
  }
  // 50 attempts smooth the paper-sized runs; short runs get a quarter of their shortest
  // series (at least 10), so each line starts early in its phase.
  size_t shortest = 0;
  for (const auto* s : {&learning, &ab_base, &ab_upd}) {
    if (!s->empty()) shortest = shortest == 0 ? s->size() : std::min(shortest, s->size());
  }
  const size_t window = std::clamp<size_t>(shortest / 4, 10, 50);
  Svg svg(1040, 360, "Rolling success rate over the attempts", "over-time");
  const PlotArea area(80, 50, 920, 250, 0, std::max(1, max_index), 0, 1);
  draw_axes(svg, area, "Attempt index", "Success rate (rolling mean)");
  struct Series {
    const std::vector<std::pair<int, bool>>* data;
    const char* colour;
    const char* key;
    std::string name;
  };
  const Series series[] = {
      {&learning, kLearningColour, "learning", "Step 2: baseline priorities (learning batch)"},
      {&ab_base, kBaselineColour, "baseline", "Step 4: baseline priorities"},
      {&ab_upd, kUpdatedColour, "updated", "Step 4: updated priorities"}};
  double lx = 100;
  for (const auto& s : series) {
    std::vector<Point> pts;
    for (const auto& [index, rate] : rolling_success(*s.data, window)) pts.push_back({area.x(index), area.y(rate)});
    svg.polyline(pts, std::string("class=\"rate\" data-set=\"") + s.key + "\" stroke=\"" + s.colour + "\"");
    legend_entry(svg, lx, 24, s.colour, s.name, false);
    lx += 310;
  }
  if (last_step2 >= 0 && !(ab_base.empty() && ab_upd.empty())) {
    const double x = area.x(last_step2 + 0.5);
    svg.line(x, area.top - 12, x, area.bottom(), "class=\"phase-line\"");
    svg.text(x + 6, area.top - 4, "step 2 ends (Eq. 3 update)", "class=\"tick\"");
  }
  std::ostringstream o;
  o << "<section id=\"over-time\">\n<h2>Success rate over time</h2>\n"
    << "<p class=\"note\">Mean outcome of the last " << window
    << " attempts of each series (fewer when a series is shorter), plotted at the attempt index.</p>\n"
    << svg.finish() << "</section>\n";
  return o.str();
}

// Learning in production (--online): the online policy against the frozen baseline on
// the same piles, and its per-pick gap over the picks so far. Empty without the run.
std::string section_online(const ExperimentResult& r) {
  const OnlineEvaluation& e = r.online;
  if (e.attempts <= 0) return "";
  const PairedTest& t = e.per_pick_paired;
  std::ostringstream o;
  o << "<section id=\"online\">\n<h2>Learning in production: " << escape(e.policy) << "</h2>\n"
    << "<table class=\"views\">\n<thead><tr><th></th><th>Baseline (frozen)</th><th>" << escape(e.policy)
    << "</th><th>p, one-sided</th></tr></thead>\n<tbody>\n";
  o << "<tr><th scope=\"row\">Per attempt</th><td>" << share_text(e.frozen.per_attempt) << "</td><td>"
    << share_text(e.online.per_attempt) << "</td><td>" << p_text(e.z_per_attempt.p_value) << "</td></tr>\n";
  o << "<tr class=\"paired\"><th scope=\"row\">Per pick, the same piles (" << t.pairs << " picks)</th><td>"
    << fixed(t.p_a, 3) << " (alone " << t.only_a << ")</td><td>" << fixed(t.p_b, 3) << " (alone " << t.only_b
    << ")</td><td>" << p_text(t.p_value) << "</td></tr>\n";
  o << "<tr><th scope=\"row\">Gap per pick: worst, last</th><td colspan=\"3\">" << fixed(e.worst_gap, 3) << ", "
    << fixed(e.final_gap, 3) << "</td></tr>\n";
  o << "<tr><th scope=\"row\">Gap per pick after the first third of the attempts</th><td colspan=\"3\">"
    << fixed(e.late_gap, 3) << " over " << e.late_picks << " picks</td></tr>\n</tbody>\n</table>\n";
  if (!e.gap.empty()) {
    double lo = 0, hi = 0;
    for (const auto& [k, g] : e.gap) {
      lo = std::min(lo, g);
      hi = std::max(hi, g);
    }
    const double pad = std::max(0.01, 0.1 * (hi - lo));
    Svg svg(1040, 320, "Per-pick gap of the online policy against the frozen baseline", "online-gap");
    const PlotArea area(80, 30, 920, 230, 0, e.gap.back().first, lo - pad, hi + pad);
    draw_axes(svg, area, "Picks so far", "Online minus baseline, per pick");
    svg.line(area.left, area.y(0), area.right(), area.y(0), "class=\"phase-line\"");
    std::vector<Point> pts{{area.x(0), area.y(0)}};
    for (const auto& [k, g] : e.gap) pts.push_back({area.x(k), area.y(g)});
    svg.polyline(pts, std::string("class=\"rate\" data-set=\"online\" stroke=\"") + kUpdatedColour + "\"");
    o << svg.finish();
  }
  o << "<p class=\"note\">Every pick of the online policy was also planned with the frozen baseline and both were "
       "decided on the same true pile with the same outcome draws; the pile moved on with the online policy's "
       "result. The gap is the online policy's success per pick minus the baseline's over the picks so far: its worst "
       "value is what production lost while the policy learned. McNemar's test counts the picks only one of them "
       "got right.</p>\n</section>\n";
  return o.str();
}

// The approach planning judged on the same piles (--approach-ab): the straight lines
// alone against the search, per attempt, per pick and per hour, and the blocked
// approaches and retreats of each. Empty without the run.
std::string section_approach(const ExperimentResult& r) {
  const ApproachComparison& c = r.approach_ab;
  const PairedTest& t = c.per_pick;
  if (t.pairs <= 0) return "";
  const auto count = [](const std::map<std::string, int>& f, const char* key) {
    const auto it = f.find(key);
    return it != f.end() ? it->second : 0;
  };
  std::ostringstream o;
  o << "<section id=\"approach\">\n<h2>Approach planning on the same piles</h2>\n"
    << "<table class=\"views\">\n<thead><tr><th></th><th>Straight lines alone</th><th>Searched</th>"
    << "<th>p, one-sided</th></tr></thead>\n<tbody>\n";
  o << "<tr><th scope=\"row\">Per attempt</th><td>" << share_text(c.straight.per_attempt) << "</td><td>"
    << share_text(c.searched.per_attempt) << "</td><td>" << p_text(c.z_per_attempt.p_value) << "</td></tr>\n";
  o << "<tr class=\"paired\"><th scope=\"row\">Per pick, the same piles (" << t.pairs << " picks)</th><td>"
    << fixed(t.p_a, 3) << " (alone " << t.only_a << ")</td><td>" << fixed(t.p_b, 3) << " (alone " << t.only_b
    << ")</td><td>" << p_text(t.p_value) << " (McNemar), " << p_text(c.z_per_pick.p_value) << " (Eq. 4)</td></tr>\n";
  o << "<tr><th scope=\"row\">Picks per hour</th><td>" << fixed(c.straight.picks_per_hour.value, 0) << "</td><td>"
    << fixed(c.searched.picks_per_hour.value, 0) << "</td><td></td></tr>\n";
  for (const char* key : {"approach_blocked", "retreat_blocked"}) {
    o << "<tr><th scope=\"row\">" << key << "</th><td>" << count(c.straight_failures, key) << "</td><td>"
      << count(c.searched_failures, key) << "</td><td></td></tr>\n";
  }
  o << "</tbody>\n</table>\n<p class=\"note\">Every pick was planned twice with the baseline priorities: with the "
       "straight approach and retreat lines alone (the fixed pre-grasp and lift, nothing searched) and with the "
       "approach search as the run plans; both were decided on the same true pile with the same outcome draws, and "
       "the pile moved on with one of the two results, chosen by a fair coin.</p>\n</section>\n";
  return o.str();
}

// ---------------------------------------------------------------------------------------
// 5b. What was learned per grasp: Eq. (1) against Eq. (3)

std::string section_grasps(const ExperimentResult& r) {
  struct Row {
    const Grasp* base = nullptr;
    const Grasp* upd = nullptr;
    int n = 0, ok = 0;
  };
  std::map<std::string, Row> rows;
  for (size_t i = 0; i < r.baseline.grasps.size(); ++i) {
    Row& row = rows[r.baseline.grasps[i].id];
    row.base = &r.baseline.grasps[i];
    row.upd = r.updated.find(r.baseline.grasps[i].id);
  }
  for (const ExperimentAttempt& a : r.attempts) {
    if (a.phase != ExperimentPhase::kBaseline || a.grasp_id.empty()) continue;
    auto it = rows.find(a.grasp_id);
    if (it == rows.end()) continue;
    ++it->second.n;
    it->second.ok += a.success ? 1 : 0;
  }
  std::vector<const Row*> order;
  for (const auto& [id, row] : rows) {
    if (row.upd != nullptr) order.push_back(&row);
  }
  std::stable_sort(order.begin(), order.end(), [](const Row* a, const Row* b) { return a->upd->priority < b->upd->priority; });
  std::ostringstream o;
  o << "<section id=\"grasps\">\n<h2>What was learned per grasp</h2>\n"
    << "<p class=\"note\">Every grasp of the database in the updated order: its attempts N in the learning batch "
       "(step 2), P&#770; of Eq. (1) and P&#770;* of Eq. (3) (fallback: "
    << escape(r.fallback.empty() ? std::string("pooled") : r.fallback) << ", N<sub>crit</sub> = " << fixed(r.n_crit, 0)
    << "), and its priority before and after.</p>\n<details>\n<summary>" << order.size()
    << " grasps</summary>\n<table class=\"grasps\">\n<thead><tr><th>Grasp</th><th>Tool</th>"
       "<th>N</th><th>Successes</th><th>P&#770; (Eq. 1)</th><th>P&#770;* (Eq. 3)</th><th>Baseline priority</th>"
       "<th>Updated priority</th></tr></thead>\n<tbody>\n";
  for (const Row* row : order) {
    o << "<tr data-grasp=\"" << escape(row->base->id) << "\"><td>" << escape(row->base->id) << "</td><td>"
      << escape(row->base->tool) << "</td><td>" << row->n << "</td><td>" << row->ok << "</td><td>"
      << (row->n > 0 ? fixed(double(row->ok) / row->n, 3) : std::string("&#8212;")) << "</td><td>"
      << (row->upd->success_estimate ? fixed(*row->upd->success_estimate, 3) : std::string("&#8212;")) << "</td><td>"
      << row->base->priority << "</td><td>" << row->upd->priority << "</td></tr>\n";
  }
  o << "</tbody>\n</table>\n</details>\n</section>\n";
  return o.str();
}

// ---------------------------------------------------------------------------------------
// 6. Failure reasons

std::string section_failures(const ExperimentResult& r) {
  std::vector<std::pair<std::string, int>> rows;
  for (const auto& [reason, count] : r.failure_reasons) {
    if (reason != "none" && count > 0) rows.push_back({reason, count});
  }
  std::stable_sort(rows.begin(), rows.end(), [](const auto& a, const auto& b) { return a.second > b.second; });
  std::ostringstream o;
  o << "<section id=\"failures\">\n<h2>Failure reasons</h2>\n";
  if (rows.empty()) {
    o << "<p class=\"note\">No failed attempts.</p>\n</section>\n";
    return o.str();
  }
  int total = 0, max_count = 0;
  for (const auto& row : rows) total += row.second, max_count = std::max(max_count, row.second);
  const double bar_h = 20, gap = 8;
  const int height = static_cast<int>(60 + rows.size() * (bar_h + gap) + 30);
  Svg svg(1040, height, "Failure reasons", "failures");
  const PlotArea area(230, 20, 720, rows.size() * (bar_h + gap), 0, max_count * 1.1, 0, 1);
  double step = 1;
  for (double t : nice_ticks(0, max_count * 1.1, 8, &step)) {
    svg.line(area.x(t), area.top, area.x(t), area.bottom(), "class=\"grid\"");
    svg.text(area.x(t), area.bottom() + 18, fixed(t, digits_for_step(step)), "class=\"tick\" text-anchor=\"middle\"");
  }
  for (size_t i = 0; i < rows.size(); ++i) {
    const double y = area.top + i * (bar_h + gap) + gap / 2;
    svg.text(area.left - 8, y + bar_h * 0.72, rows[i].first, "class=\"label\" text-anchor=\"end\"");
    svg.rect(area.left, y, area.x(rows[i].second) - area.left, bar_h,
             "class=\"bar\" data-reason=\"" + escape(rows[i].first) + "\" data-count=\"" +
                 std::to_string(rows[i].second) + "\"");
    svg.text(area.x(rows[i].second) + 6, y + bar_h * 0.72,
             std::to_string(rows[i].second) + " (" + fixed(100.0 * rows[i].second / total, 1) + "%)",
             "class=\"tick\"");
  }
  svg.line(area.left, area.top, area.left, area.bottom(), "class=\"axis\"");
  svg.text(area.left + area.width / 2, area.bottom() + 38, "Failed attempts", "class=\"label\" text-anchor=\"middle\"");
  o << "<p class=\"note\">" << total << " failed attempts over the whole run, by reason code; planning failures "
    << "count as failed grasps.</p>\n"
    << svg.finish();
  // Per priority set in step 4: where the update changed what goes wrong.
  std::map<std::string, std::pair<int, int>> per_set;  // reason -> (baseline, updated)
  int base_n = 0, upd_n = 0;
  for (const ExperimentAttempt& a : r.attempts) {
    if (a.phase != ExperimentPhase::kAb) continue;
    const bool base = is_baseline_set(r, a);
    (base ? base_n : upd_n) += 1;
    if (a.success) continue;
    auto& c = per_set[to_string(a.reason)];
    (base ? c.first : c.second) += 1;
  }
  o << "<table class=\"failures-by-set\">\n<thead><tr><th>Reason (step 4)</th><th>Baseline, per 100 attempts</th><th>"
    << escape(r.updated.priority_set) << ", per 100 attempts</th></tr></thead>\n<tbody>\n";
  for (const auto& [reason, c] : per_set) {
    o << "<tr data-reason=\"" << escape(reason) << "\"><th scope=\"row\">" << escape(reason) << "</th><td>" << c.first
      << " (" << fixed(base_n > 0 ? 100.0 * c.first / base_n : 0.0, 1) << ")</td><td>" << c.second << " ("
      << fixed(upd_n > 0 ? 100.0 * c.second / upd_n : 0.0, 1) << ")</td></tr>\n";
  }
  o << "</tbody>\n</table>\n</section>\n";
  return o.str();
}

// ---------------------------------------------------------------------------------------
// 7. Per-stage timing

std::string section_timing(const ExperimentResult& r) {
  const StageTimes& t = r.timings;
  const std::pair<const char*, const std::vector<double>*> stages[] = {
      {"pile", &t.pile_ms},         {"scan", &t.scan_ms},         {"estimate", &t.estimate_ms},
      {"map", &t.map_ms},           {"filter", &t.filter_ms},     {"plan", &t.plan_ms},
      {"validate", &t.validate_ms}, {"outcome", &t.outcome_ms},   {"total", &t.total_ms}};
  struct Row {
    const char* name;
    size_t n;
    double median, p95, mean;
  };
  std::vector<Row> rows;
  double max_ms = 0;
  for (const auto& [name, v] : stages) {
    double mean = 0;
    for (double x : *v) mean += x;
    mean = v->empty() ? std::nan("") : mean / static_cast<double>(v->size());
    rows.push_back({name, v->size(), percentile(*v, 0.5), percentile(*v, 0.95), mean});
    if (std::isfinite(rows.back().p95)) max_ms = std::max(max_ms, rows.back().p95);
  }
  std::ostringstream o;
  o << "<section id=\"timing\">\n<h2>Per-stage timing</h2>\n<table class=\"timing\">\n<thead><tr><th>Stage</th>"
       "<th>Picks</th><th>Median (ms)</th><th>p95 (ms)</th><th>Mean (ms)</th></tr></thead>\n<tbody>\n";
  for (const auto& row : rows) {
    o << "<tr" << (std::string(row.name) == "total" ? " class=\"total\"" : "") << "><th scope=\"row\">" << row.name
      << "</th><td>" << row.n << "</td><td>" << fixed(row.median, 2) << "</td><td>" << fixed(row.p95, 2)
      << "</td><td>" << fixed(row.mean, 2) << "</td></tr>\n";
  }
  o << "</tbody>\n</table>\n";
  if (!(max_ms > 0)) {
    o << "<p class=\"note\">"
      << (r.merged ? "A merged run keeps no stage times in the store: each shard printed its own."
                   : "No stage times were recorded.")
      << "</p>\n</section>\n";
    return o.str();
  }
  const double group_h = 30;
  Svg svg(1040, static_cast<int>(80 + rows.size() * group_h + 40), "Per-stage timing", "timing-chart");
  const PlotArea area(110, 40, 840, rows.size() * group_h, 0, max_ms * 1.1, 0, 1);
  double step = 1;
  for (double x : nice_ticks(0, max_ms * 1.1, 8, &step)) {
    svg.line(area.x(x), area.top, area.x(x), area.bottom(), "class=\"grid\"");
    svg.text(area.x(x), area.bottom() + 18, fixed(x, digits_for_step(step)), "class=\"tick\" text-anchor=\"middle\"");
  }
  for (size_t i = 0; i < rows.size(); ++i) {
    const double y = area.top + i * group_h + 4;
    svg.text(area.left - 8, y + 16, rows[i].name, "class=\"label\" text-anchor=\"end\"");
    if (!std::isfinite(rows[i].median)) continue;
    svg.rect(area.left, y, area.x(rows[i].median) - area.left, 11,
             std::string("class=\"bar median\" data-stage=\"") + rows[i].name + "\"");
    svg.rect(area.left, y + 12, area.x(rows[i].p95) - area.left, 11,
             std::string("class=\"bar p95\" data-stage=\"") + rows[i].name + "\"");
    svg.text(area.x(rows[i].p95) + 6, y + 16, fixed(rows[i].median, 2) + " / " + fixed(rows[i].p95, 2),
             "class=\"tick\"");
  }
  svg.line(area.left, area.top, area.left, area.bottom(), "class=\"axis\"");
  svg.text(area.left + area.width / 2, area.bottom() + 38, "Milliseconds per pick",
           "class=\"label\" text-anchor=\"middle\"");
  legend_entry(svg, area.left, 24, "#4c72b0", "median", true);
  legend_entry(svg, area.left + 100, 24, "#a9bedf", "95th percentile", true);
  o << svg.finish() << "</section>\n";
  return o.str();
}

// ---------------------------------------------------------------------------------------

const char* const kStyle = R"(
.panel-title { font-size: 15px; font-weight: 600; }
.view-title { font-size: 12px; fill: #555; }
.view-frame { fill: #fbfcfd; stroke: #ccd; }
.silhouette polygon { fill: #b9c0cb; stroke: #b9c0cb; stroke-width: 0.6; stroke-linejoin: round; }
.approach { stroke: #555; stroke-width: 0.8; stroke-opacity: 0.7; }
.grasp { stroke: #222; stroke-width: 0.7; }
.grasp-id { font-size: 10px; fill: #111; paint-order: stroke; stroke: #fff; stroke-width: 2.5px; }
.frame-axis { stroke: #444; stroke-width: 1.2; }
.scale-bar { stroke: #222; stroke-width: 3; }
.density { fill: none; stroke-width: 2.2; }
.ci-band { fill-opacity: 0.18; stroke: none; }
.mean-line { stroke-width: 1.2; stroke-dasharray: 5 3; }
.rate { fill: none; stroke-width: 1.8; stroke-linejoin: round; }
.phase-line { stroke: #333; stroke-width: 1.2; stroke-dasharray: 6 4; }
.bar { fill: #d9734e; }
.bar.median { fill: #4c72b0; }
.bar.p95 { fill: #a9bedf; }
)";

}  // namespace

std::string render_experiment_report(const ExperimentResult& result, const ObjectModel& object) {
  std::ostringstream o;
  o << html::document_head("binpick experiment: " + result.object + " in " + result.cell, kStyle)
    << section_header(result) << section_table(result) << section_priority_maps(result, object)
    << section_distributions(result) << section_success_over_time(result) << section_online(result)
    << section_approach(result) << section_grasps(result)
    << section_failures(result)
    << section_timing(result) << html::document_tail();
  return o.str();
}

void write_experiment_report(const ExperimentResult& result, const ObjectModel& object, const std::string& path) {
  write_file_atomically(path, render_experiment_report(result, object));
}

}  // namespace binpick
