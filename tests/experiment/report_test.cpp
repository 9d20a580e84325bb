#include "binpick/experiment/report.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "binpick/core/error.h"
#include "experiment/report_sample.h"

namespace binpick {
namespace {

size_t count(const std::string& text, const std::string& needle) {
  size_t n = 0;
  for (size_t pos = text.find(needle); pos != std::string::npos; pos = text.find(needle, pos + needle.size())) ++n;
  return n;
}

std::string format_fixed(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

// The part of the HTML between `begin` and the next `end`.
std::string between(const std::string& html, const std::string& begin, const std::string& end) {
  const size_t b = html.find(begin);
  if (b == std::string::npos) return "";
  const size_t e = html.find(end, b);
  return html.substr(b, e == std::string::npos ? std::string::npos : e - b);
}

// Checks that every element is closed in order (void elements and "/>" excepted);
// returns the first problem, or "" when the tags nest properly.
std::string tag_nesting_problem(const std::string& html) {
  static const std::vector<std::string> kVoid = {"meta", "br", "hr", "img", "input", "link"};
  std::vector<std::string> open;
  for (size_t pos = html.find('<'); pos != std::string::npos; pos = html.find('<', pos + 1)) {
    const size_t close = html.find('>', pos);
    if (close == std::string::npos) return "unterminated tag at " + std::to_string(pos);
    const std::string tag = html.substr(pos + 1, close - pos - 1);
    if (tag.empty() || tag[0] == '!') continue;
    const bool closing = tag[0] == '/';
    const size_t name_start = closing ? 1 : 0;
    const size_t name_end = tag.find_first_of(" \t\n/", name_start);
    const std::string name = tag.substr(name_start, name_end == std::string::npos ? std::string::npos : name_end - name_start);
    if (closing) {
      if (open.empty() || open.back() != name) {
        return "</" + name + "> closes <" + (open.empty() ? std::string("nothing") : open.back()) + "> at " +
               std::to_string(pos);
      }
      open.pop_back();
    } else if (tag.back() != '/' && std::find(kVoid.begin(), kVoid.end(), name) == kVoid.end()) {
      open.push_back(name);
    }
  }
  return open.empty() ? "" : "<" + open.back() + "> never closed";
}

class ReportTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    part_ = new ObjectModel(testing::load_sample_object());
    result_ = new ExperimentResult(testing::make_sample_experiment(*part_, 11, 300, 260));
    html_ = new std::string(render_experiment_report(*result_, *part_));
  }
  static void TearDownTestSuite() {
    delete html_;
    delete result_;
    delete part_;
  }
  static ObjectModel* part_;
  static ExperimentResult* result_;
  static std::string* html_;
};
ObjectModel* ReportTest::part_ = nullptr;
ExperimentResult* ReportTest::result_ = nullptr;
std::string* ReportTest::html_ = nullptr;

TEST_F(ReportTest, TableShowsTheCountsEstimatesAndIntervals) {
  const std::string table = between(*html_, "<table class=\"table1\">", "</table>");
  ASSERT_FALSE(table.empty());
  const auto row = [&](const std::string& name) { return between(table, name, "</tr>"); };
  for (const auto& [name, s] : {std::pair{std::string("Baseline priorities"), result_->baseline_stats},
                                std::pair{std::string("Updated priorities"), result_->updated_stats}}) {
    SCOPED_TRACE(name);
    ASSERT_GT(s.trials, 0);
    const std::string r = row(name);
    EXPECT_NE(r.find("<td>" + std::to_string(s.trials) + "</td><td>" + std::to_string(s.successes) + "</td><td>" +
                     std::to_string(s.trials - s.successes) + "</td>"),
              std::string::npos)
        << r;
    EXPECT_NE(r.find("<td>" + format_fixed(s.p_hat, 3) + "</td>"), std::string::npos) << r;
    EXPECT_NE(r.find("[" + format_fixed(s.ci95_normal.lo, 3) + "; " + format_fixed(s.ci95_normal.hi, 3) + "]"),
              std::string::npos)
        << r;
    EXPECT_NE(r.find("[" + format_fixed(s.ci95_wilson.lo, 3) + "; " + format_fixed(s.ci95_wilson.hi, 3) + "]"),
              std::string::npos)
        << r;
  }
  const std::string tests = between(*html_, "<table class=\"tests\">", "</table>");
  EXPECT_NE(tests.find("<td>" + format_fixed(result_->z_test.z, 3) + "</td>"), std::string::npos) << tests;
  EXPECT_NE(tests.find("<td>" + format_fixed(result_->autocorrelation.q, 2) + "</td><td>10</td>"), std::string::npos)
      << tests;
  // The table's rows come in the paper's order.
  EXPECT_LT(table.find("Baseline priorities"), table.find("Updated priorities"));
}

TEST_F(ReportTest, HeaderNamesTheRun) {
  const std::string header = between(*html_, "<header>", "</header>");
  EXPECT_NE(header.find("platform_1"), std::string::npos);
  EXPECT_NE(header.find("t_part"), std::string::npos);
  EXPECT_NE(header.find("highest_priority"), std::string::npos);
  EXPECT_NE(header.find("<dd>11</dd>"), std::string::npos);  // the seed
  EXPECT_NE(header.find("<dd>560 (step 2: 300, step 4: 260)</dd>"), std::string::npos) << header;
}

TEST_F(ReportTest, PriorityMapsHaveOneMarkerPerGraspInEachView) {
  const std::string baseline = between(*html_, "data-panel=\"baseline\"", "</svg>");
  const std::string updated = between(*html_, "data-panel=\"updated\"", "</svg>");
  ASSERT_FALSE(baseline.empty());
  ASSERT_FALSE(updated.empty());
  for (const std::string view : {"xy", "xz"}) {
    SCOPED_TRACE(view);
    EXPECT_EQ(count(baseline, "class=\"grasp\" data-view=\"" + view + "\""), result_->baseline.grasps.size());
    EXPECT_EQ(count(updated, "class=\"grasp\" data-view=\"" + view + "\""), result_->updated.grasps.size());
  }
  // Every mesh triangle that is not edge-on is drawn in the top view: t_part's 24
  // triangles include the 4 of each large face that the top view shows.
  EXPECT_GE(count(between(baseline, "<g class=\"silhouette\">", "</g>"), "<polygon"), 4u);
}

TEST_F(ReportTest, MarkersAreColouredByPriority) {
  // Baseline: three levels, green / yellow / red. Updated: a full ranking, 1 green, n red.
  const Grasp& best = *std::find_if(result_->baseline.grasps.begin(), result_->baseline.grasps.end(),
                                    [](const Grasp& g) { return g.priority == 1; });
  EXPECT_NE(html_->find("data-grasp=\"" + best.id + "\" data-priority=\"1\" fill=\"#1a9850\""), std::string::npos);
  const std::string worst_updated = "data-priority=\"" + std::to_string(result_->updated.priority_levels) + "\" fill=\"#d73027\"";
  const std::string updated = between(*html_, "data-panel=\"updated\"", "</svg>");
  EXPECT_EQ(count(updated, worst_updated), 2u) << "the last-ranked grasp, once per view";
  EXPECT_EQ(count(between(*html_, "data-panel=\"baseline\"", "</svg>"), "data-priority=\"2\" fill=\"#f0c800\""),
            2 * static_cast<size_t>(std::count_if(result_->baseline.grasps.begin(), result_->baseline.grasps.end(),
                                                  [](const Grasp& g) { return g.priority == 2; })));
}

TEST_F(ReportTest, SelfContainedWithoutNetworkReferencesOrScripts) {
  const std::string xmlns = "xmlns=\"http://www.w3.org/2000/svg\"";
  size_t svgs = 0;
  for (const std::string scheme : {"http://", "https://"}) {
    for (size_t pos = html_->find(scheme); pos != std::string::npos; pos = html_->find(scheme, pos + 1)) {
      const bool is_xmlns = pos >= 7 && html_->compare(pos - 7, xmlns.size(), xmlns) == 0;
      EXPECT_TRUE(is_xmlns) << html_->substr(pos > 40 ? pos - 40 : 0, 100);
      if (is_xmlns) ++svgs;
    }
  }
  EXPECT_EQ(svgs, count(*html_, "<svg "));
  EXPECT_EQ(html_->find("<script"), std::string::npos);
  EXPECT_EQ(html_->find("<link"), std::string::npos);
  EXPECT_EQ(html_->find(" src="), std::string::npos);
  EXPECT_EQ(html_->find("url("), std::string::npos);
  EXPECT_EQ(html_->find("@import"), std::string::npos);
}

TEST_F(ReportTest, ElementsNestProperly) {
  EXPECT_EQ(tag_nesting_problem(*html_), "");
  // Two priority maps, the distributions, success over time, failures, timing.
  EXPECT_EQ(count(*html_, "<svg "), 6u);
  EXPECT_EQ(count(*html_, "<svg "), count(*html_, "</svg>"));
  EXPECT_EQ(count(*html_, "<section "), 7u);
}

TEST_F(ReportTest, PlotsCarryTheirSeries) {
  const std::string dist = between(*html_, "<section id=\"distributions\">", "</section>");
  EXPECT_EQ(count(dist, "class=\"density\""), 2u);
  EXPECT_EQ(count(dist, "class=\"ci-band\""), 2u);
  const std::string time = between(*html_, "<section id=\"over-time\">", "</section>");
  for (const std::string key : {"learning", "baseline", "updated"}) {
    EXPECT_EQ(count(time, "class=\"rate\" data-set=\"" + key + "\""), 1u) << key;
  }
  EXPECT_EQ(count(time, "class=\"phase-line\""), 1u);
  // A run this short gets a window of a quarter of its shortest series.
  size_t shortest = 300;
  for (const auto& set : {result_->baseline_stats, result_->updated_stats}) {
    shortest = std::min(shortest, static_cast<size_t>(set.trials));
  }
  EXPECT_NE(time.find("last " + std::to_string(std::max<size_t>(10, shortest / 4)) + " attempts"), std::string::npos)
      << time.substr(0, 300);
}

TEST_F(ReportTest, FailureBarsMatchTheCounts) {
  const std::string failures = between(*html_, "<section id=\"failures\">", "</section>");
  size_t reasons = 0;
  for (const auto& [reason, n] : result_->failure_reasons) {
    ++reasons;
    EXPECT_NE(failures.find("data-reason=\"" + reason + "\" data-count=\"" + std::to_string(n) + "\""),
              std::string::npos)
        << reason;
  }
  EXPECT_GE(reasons, 3u);
  EXPECT_EQ(count(failures, "class=\"bar\""), reasons);
}

TEST(ReportTiming, TableShowsMedianAndP95PerStage) {
  const ObjectModel part = testing::load_sample_object();
  ExperimentResult r = testing::make_sample_experiment(part, 3, 40, 40);
  // 1..101 ms: median 51, p95 96 (linear interpolation between order statistics).
  r.timings.plan_ms.clear();
  for (int i = 101; i >= 1; --i) r.timings.plan_ms.push_back(i);
  r.timings.validate_ms.clear();
  const std::string html = render_experiment_report(r, part);
  const std::string timing = between(html, "<table class=\"timing\">", "</table>");
  EXPECT_NE(timing.find("<th scope=\"row\">plan</th><td>101</td><td>51.00</td><td>96.00</td><td>51.00</td>"),
            std::string::npos)
      << timing;
  EXPECT_NE(timing.find("<th scope=\"row\">validate</th><td>0</td><td>n/a</td>"), std::string::npos) << timing;
  EXPECT_EQ(count(between(html, "<section id=\"timing\">", "</section>"), "class=\"bar median\""), 8u);
}

// The online run has a section of its own, with its numbers and one point per gap entry;
// a run without it has none.
TEST(ReportOnline, SectionShowsTheSamePilesComparisonAndTheGap) {
  const ObjectModel part = testing::load_sample_object();
  ExperimentResult r = testing::make_sample_experiment(part, 3, 40, 40);
  EXPECT_EQ(render_experiment_report(r, part).find("<section id=\"online\">"), std::string::npos);
  OnlineEvaluation& e = r.online;
  e.policy = "thompson";
  e.attempts = 150;
  e.frozen.per_attempt = summarize_proportion(140, 56, "frozen");
  e.online.per_attempt = summarize_proportion(150, 66, "thompson");
  e.per_pick_paired = mcnemar_test(std::vector<std::pair<bool, bool>>(
      {{true, true}, {false, true}, {false, true}, {true, false}, {false, false}}));
  e.gap = {{50, -0.02}, {100, 0.01}, {130, 0.031}};
  e.worst_gap = -0.02;
  e.final_gap = 0.031;
  e.late_gap = 0.045;
  e.late_picks = 88;
  const std::string html = render_experiment_report(r, part);
  EXPECT_EQ(tag_nesting_problem(html), "");
  const std::string online = between(html, "<section id=\"online\">", "</section>");
  ASSERT_FALSE(online.empty());
  EXPECT_NE(online.find("Learning in production: thompson"), std::string::npos);
  EXPECT_NE(online.find("56 / 140 = 0.400"), std::string::npos) << online;
  EXPECT_NE(online.find("66 / 150 = 0.440"), std::string::npos) << online;
  EXPECT_NE(online.find("(5 picks)</th><td>0.400 (alone 1)</td><td>0.600 (alone 2)"), std::string::npos) << online;
  EXPECT_NE(online.find("-0.020, 0.031"), std::string::npos) << online;
  EXPECT_NE(online.find("0.045 over 88 picks"), std::string::npos) << online;
  // The line starts at 0 and has a point per gap entry.
  EXPECT_EQ(count(between(online, "<polyline", "/>"), ","), 4u) << online;
}

// The approach A/B has a section of its own with both arms' numbers; a run without it
// has none.
TEST(ReportApproach, SectionShowsBothArmsOnTheSamePiles) {
  const ObjectModel part = testing::load_sample_object();
  ExperimentResult r = testing::make_sample_experiment(part, 3, 40, 40);
  EXPECT_EQ(render_experiment_report(r, part).find("<section id=\"approach\">"), std::string::npos);
  ApproachComparison& c = r.approach_ab;
  c.straight.per_attempt = summarize_proportion(120, 48, "straight lines");
  c.searched.per_attempt = summarize_proportion(110, 50, "searched");
  c.per_pick = mcnemar_test(std::vector<std::pair<bool, bool>>({{true, true}, {false, true}, {false, false}}));
  c.straight_failures = {{"approach_blocked", 7}, {"retreat_blocked", 3}, {"jaw_on_part", 9}};
  c.searched_failures = {{"approach_blocked", 2}};
  const std::string html = render_experiment_report(r, part);
  EXPECT_EQ(tag_nesting_problem(html), "");
  const std::string approach = between(html, "<section id=\"approach\">", "</section>");
  ASSERT_FALSE(approach.empty());
  EXPECT_NE(approach.find("48 / 120 = 0.400"), std::string::npos) << approach;
  EXPECT_NE(approach.find("50 / 110 = 0.455"), std::string::npos) << approach;
  EXPECT_NE(approach.find("(3 picks)</th><td>0.333 (alone 0)</td><td>0.667 (alone 1)"), std::string::npos) << approach;
  EXPECT_NE(approach.find("approach_blocked</th><td>7</td><td>2</td>"), std::string::npos) << approach;
  EXPECT_NE(approach.find("retreat_blocked</th><td>3</td><td>0</td>"), std::string::npos) << approach;
}

TEST(ReportEscaping, TextFromTheResultIsEscaped) {
  ObjectModel part = testing::load_sample_object();
  ExperimentResult r = testing::make_sample_experiment(part, 5, 60, 60);
  r.policy = "greedy<script>alert(1)</script>";
  r.cell = "cell \"A\" & 'B'";
  r.updated.priority_set = "upd<1>";
  r.baseline.grasps[0].id = "t<001>";
  r.updated.grasps[0].id = "t<001>";
  r.baseline.grasps[0].tool = "jaw&<wide>";
  r.failure_reasons["odd<reason>"] = 3;
  for (auto& a : r.attempts) {
    if (a.priority_set == "updated-1") a.priority_set = "upd<1>";
  }
  const std::string html = render_experiment_report(r, part);
  EXPECT_EQ(html.find("<script"), std::string::npos);
  EXPECT_EQ(html.find("t<001>"), std::string::npos);
  EXPECT_EQ(html.find("upd<1>"), std::string::npos);
  EXPECT_EQ(html.find("odd<reason>"), std::string::npos);
  EXPECT_EQ(html.find("<wide>"), std::string::npos);
  EXPECT_NE(html.find("greedy&lt;script&gt;alert(1)&lt;/script&gt;"), std::string::npos);
  EXPECT_NE(html.find("cell &quot;A&quot; &amp; &#39;B&#39;"), std::string::npos);
  EXPECT_NE(html.find("data-grasp=\"t&lt;001&gt;\""), std::string::npos);
  EXPECT_NE(html.find("<title>t&lt;001&gt;: priority"), std::string::npos);
  EXPECT_NE(html.find("jaw&amp;&lt;wide&gt;"), std::string::npos);
  EXPECT_NE(html.find("odd&lt;reason&gt;"), std::string::npos);
  EXPECT_EQ(tag_nesting_problem(html), "");
}

TEST(ReportVerdict, SentenceFollowsTheTests) {
  const ObjectModel part = testing::load_sample_object();
  ExperimentResult r = testing::make_sample_experiment(part, 5, 60, 60);
  r.z_test.p_value = 0.003;
  r.autocorrelation.p_value = 0.4;
  std::string html = render_experiment_report(r, part);
  EXPECT_NE(html.find("significant at the 5% level (one-sided p = 0.0030)"), std::string::npos);
  EXPECT_NE(html.find("Bernoulli assumption behind the intervals holds"), std::string::npos);
  r.z_test.p_value = 0.2;
  r.autocorrelation.p_value = 0.01;
  html = render_experiment_report(r, part);
  EXPECT_NE(html.find("not significant at the 5% level (one-sided p = 0.2000)"), std::string::npos);
  EXPECT_NE(html.find("Bernoulli assumption behind the intervals is doubtful"), std::string::npos);
  r.z_test.p_value = 2.3e-7;
  html = render_experiment_report(r, part);
  EXPECT_NE(html.find("(one-sided p = 2.3e-07)"), std::string::npos);
}

TEST(ReportDeterminism, SameResultSameBytesOtherSeedOtherReport) {
  const ObjectModel part = testing::load_sample_object();
  const std::string a = render_experiment_report(testing::make_sample_experiment(part, 9, 100, 100), part);
  const std::string b = render_experiment_report(testing::make_sample_experiment(part, 9, 100, 100), part);
  const std::string c = render_experiment_report(testing::make_sample_experiment(part, 10, 100, 100), part);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
}

TEST(ReportEmpty, ARunWithoutAttemptsStillRenders) {
  const ObjectModel part = testing::load_sample_object();
  ExperimentResult r;
  r.cell = "c";
  r.object = part.name;
  r.baseline = part.grasps;
  r.updated = part.grasps;
  r.updated.priority_set = "updated";
  const std::string html = render_experiment_report(r, part);
  EXPECT_EQ(tag_nesting_problem(html), "");
  EXPECT_NE(html.find("No failed attempts."), std::string::npos);
  EXPECT_NE(html.find("No stage times were recorded."), std::string::npos);
  EXPECT_NE(html.find("Bernoulli assumption behind the intervals is untested"), std::string::npos);
  EXPECT_EQ(count(html, "class=\"density\""), 0u);
  EXPECT_EQ(count(html, "class=\"grasp\""), 4 * part.grasps.grasps.size());
  EXPECT_EQ(html.find("=\"n/a\""), std::string::npos) << "a coordinate that is not finite";
  EXPECT_EQ(html.find("nan,"), std::string::npos);
}

TEST(ReportFile, WritesTheRenderedTextAndNamesAnUnwritablePath) {
  const ObjectModel part = testing::load_sample_object();
  const ExperimentResult r = testing::make_sample_experiment(part, 2, 50, 50);
  const auto dir = std::filesystem::path(BINPICK_BINARY_DIR) / "report_test_out";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "report.html").string();
  write_experiment_report(r, part, path);
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_EQ(text.str(), render_experiment_report(r, part));

  const std::string bad = (dir / "no_such_dir" / "report.html").string();
  try {
    write_experiment_report(r, part, bad);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(bad), std::string::npos) << e.what();
  }
}


// The views a plant manager reads: per pick and per executed grasp beside Table I.
TEST_F(ReportTest, ViewsTableShowsPerPickAndPerExecutedGrasp) {
  const std::string views = between(*html_, "<table class=\"views\">", "</table>");
  ASSERT_FALSE(views.empty());
  for (const ArmSummary* arm : {&result_->baseline_arm, &result_->updated_arm}) {
    const ProportionSummary& e = arm->per_executed;
    EXPECT_NE(views.find(std::to_string(e.successes) + " / " + std::to_string(e.trials) + " = " + format_fixed(e.p_hat, 3)),
              std::string::npos)
        << views;
  }
  EXPECT_NE(views.find(format_fixed(result_->z_per_executed.z, 3)), std::string::npos);
  EXPECT_NE(views.find("Per pick"), std::string::npos);
}

// Every grasp in a readable row with its learning-batch counts; ids need no hovering.
TEST_F(ReportTest, GraspTableHasEveryGraspWithItsCounts) {
  const std::string table = between(*html_, "<table class=\"grasps\">", "</table>");
  EXPECT_EQ(count(table, "<tr data-grasp="), result_->baseline.grasps.size());
  std::map<std::string, int> n;
  for (const ExperimentAttempt& a : result_->attempts) {
    if (a.phase == ExperimentPhase::kBaseline && !a.grasp_id.empty()) ++n[a.grasp_id];
  }
  ASSERT_FALSE(n.empty());
  const auto& [id, tries] = *n.begin();
  EXPECT_NE(table.find("<tr data-grasp=\"" + id + "\"><td>" + id + "</td><td>"), std::string::npos);
  const std::string row = between(table, "<tr data-grasp=\"" + id + "\">", "</tr>");
  EXPECT_NE(row.find("<td>" + std::to_string(tries) + "</td>"), std::string::npos) << row;
  EXPECT_GE(count(*html_, "class=\"grasp-id\""), 4u);  // labelled markers in both maps and views
}

// The updated ranking is coloured on the baseline's scale: as many green markers as the
// engineer's level 1 has grasps.
TEST_F(ReportTest, UpdatedMapUsesTheBaselinesLevelSizes) {
  const auto level1 = static_cast<size_t>(std::count_if(result_->baseline.grasps.begin(), result_->baseline.grasps.end(),
                                                        [](const Grasp& g) { return g.priority == 1; }));
  const std::string updated = between(*html_, "data-panel=\"updated\"", "</svg>");
  EXPECT_EQ(count(updated, "fill=\"#1a9850\""), 2 * level1 + 1);  // two views, plus the legend's swatch
  const std::string failures = between(*html_, "<table class=\"failures-by-set\">", "</table>");
  EXPECT_GE(count(failures, "<tr data-reason="), 3u);
}

}  // namespace
}  // namespace binpick
