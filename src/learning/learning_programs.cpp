#include "learning/learning_programs.h"

#include <sys/stat.h>

#include <cstdio>
#include <iomanip>
#include <map>
#include <nlohmann/json.hpp>
#include <ostream>
#include <sstream>
#include <unordered_map>
#include <unordered_set>

#include "binpick/core/error.h"
#include "binpick/learning/attempt_csv.h"
#include "binpick/learning/estimators.h"
#include "binpick/learning/experience_log.h"
#include "binpick/learning/statistics.h"
#include "binpick/objects/grasp_database.h"
#include "core/atomic_file.h"

namespace binpick::learning_cli {
namespace {

using nlohmann::json;

bool same_file(const std::string& a, const std::string& b) {
  struct stat sa {}, sb {};
  if (::stat(a.c_str(), &sa) != 0 || ::stat(b.c_str(), &sb) != 0) return a == b;
  return sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
}

std::string fixed(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

json interval_json(const Interval& i) { return json::array({i.lo, i.hi}); }

// Per-grasp counts of the attempts learn uses, with where each grasp id first occurs
// (for error messages).
struct Counts {
  std::vector<GraspOutcomeCount> counts;
  std::vector<GraspClassCount> per_class;  // only when asked for
  std::int64_t skipped_other_objects = 0;
};

// On a server the per-grasp totals are counted where the attempts are (GROUP BY), so a
// fleet's millions of attempts never cross the network; a file is read in one pass.
Counts grouped_counts_from_server(const ExperienceLog& log, const GraspDatabase& db, const AttemptFilter& filter) {
  std::map<std::string, GraspOutcomeCount> by_id;
  std::vector<std::optional<std::string>> objects = {db.object};
  if (!db.object.empty()) objects.push_back(std::string());  // attempts that name no object count too
  std::int64_t used = 0;
  for (const auto& object : objects) {
    AttemptFilter f = filter;
    f.object = object;
    if (db.object.empty()) f.object.reset();
    for (const GraspOutcomeCount& g : log.outcome_counts(f)) {
      GraspOutcomeCount& c = by_id[g.grasp_id];
      c.grasp_id = g.grasp_id;
      c.trials += g.trials;
      c.successes += g.successes;
      used += g.trials;
    }
  }
  std::unordered_set<std::string> known;
  for (const Grasp& g : db.grasps) known.insert(g.id);
  Counts c;
  for (auto& [id, count] : by_id) {
    if (!known.count(id)) {
      throw InputError(log.path(), "grasp_id '" + id + "'",
                       "unknown grasp_id '" + id + "' in " + std::to_string(count.trials) +
                           " attempts (not in the grasp database for '" + db.object + "')");
    }
    c.counts.push_back(count);
  }
  c.skipped_other_objects = log.count(filter) - used;
  return c;
}

Counts counts_from_log(const ExperienceLog& log, const GraspDatabase& db, const AttemptFilter& filter,
                       bool per_class) {
  if (!per_class && std::string(log.backend()) == "postgresql") return grouped_counts_from_server(log, db, filter);
  std::unordered_set<std::string> known;
  for (const Grasp& g : db.grasps) known.insert(g.id);
  std::unordered_map<std::string, GraspOutcomeCount> by_id;
  Counts c;
  std::string key;
  log.for_each_outcome(filter, [&](const OutcomeRow& r) {
    if (!r.object.empty() && !db.object.empty() && r.object != db.object) {
      ++c.skipped_other_objects;
      return;
    }
    key.assign(r.grasp_id);
    auto it = by_id.find(key);
    if (it == by_id.end()) {
      if (!known.count(key)) {
        throw InputError(log.path(), "attempt " + std::to_string(r.id),
                         "unknown grasp_id '" + key + "' (not in the grasp database for '" + db.object + "')");
      }
      it = by_id.emplace(key, GraspOutcomeCount{key, 0, 0}).first;
    }
    ++it->second.trials;
    it->second.successes += r.success ? 1 : 0;
  });
  for (auto& [id, count] : by_id) c.counts.push_back(count);
  if (per_class) {
    // The poses are in the full records; the outcome rows above checked every id.
    std::vector<AttemptRecord> used;
    log.for_each_attempt(filter, [&](const AttemptRecord& a) {
      if (a.object.empty() || db.object.empty() || a.object == db.object) used.push_back(a);
    });
    c.per_class = class_counts(used);
  }
  return c;
}

Counts counts_from_csv(const std::string& path, const GraspDatabase& db, const std::optional<std::string>& set,
                       bool per_class, std::ostream& err) {
  CsvAttempts csv = read_attempts_csv(path);
  for (const std::string& w : csv.warnings) err << "warning: " << w << "\n";
  CsvAttempts used;
  Counts c;
  for (size_t i = 0; i < csv.attempts.size(); ++i) {
    const AttemptRecord& a = csv.attempts[i];
    if (set && a.priority_set != *set) continue;
    if (!a.object.empty() && !db.object.empty() && a.object != db.object) {
      ++c.skipped_other_objects;
      continue;
    }
    used.attempts.push_back(a);
    used.lines.push_back(csv.lines[i]);
  }
  check_csv_grasp_ids(used, db, path);
  std::map<std::string, GraspOutcomeCount> by_id;
  for (const AttemptRecord& a : used.attempts) {
    GraspOutcomeCount& g = by_id[a.grasp_id];
    g.grasp_id = a.grasp_id;
    ++g.trials;
    g.successes += a.success ? 1 : 0;
  }
  for (auto& [id, count] : by_id) c.counts.push_back(count);
  if (per_class) c.per_class = class_counts(used.attempts);
  return c;
}

LearningOptions learning_options(const LearnOptions& o, const std::string& source) {
  LearningOptions lo;
  lo.n_crit = o.n_crit;
  lo.levels = o.levels;
  lo.fallback = parse_eq3_fallback(o.fallback);
  lo.priority_set = o.new_priority_set;
  lo.source_log = source;
  return lo;
}

json learned_json(const LearnOptions& o, const GraspDatabase& db, const LearningResult& r, const std::string& source) {
  json j;
  j["source"] = source;
  j["grasp_database"] = o.grasps;
  j["object"] = db.object;
  j["attempts"] = r.attempts;
  j["successes"] = r.successes;
  j["p_mean"] = r.p_mean;
  j["n_crit"] = o.n_crit;
  j["fallback"] = o.fallback;
  j["per_class"] = o.per_class;
  j["priority_set_old"] = db.priority_set;
  j["priority_set_new"] = r.updated.priority_set;
  j["priority_levels"] = r.updated.priority_levels;
  if (o.priority_set) j["priority_set_filter"] = *o.priority_set;
  if (!o.out.empty()) j["out"] = o.out;
  json grasps = json::array();
  for (const GraspEstimate& g : r.grasps) {
    json e;
    e["id"] = g.id;
    e["n"] = g.n;
    e["successes"] = g.successes;
    e["p_hat"] = g.p_hat ? json(*g.p_hat) : json(nullptr);
    e["p_star"] = g.p_star;
    e["fallback"] = g.fallback;
    e["fallback_source"] = g.fallback_source;
    e["wilson95"] = interval_json(g.wilson95);
    e["priority_old"] = g.priority_old;
    e["priority_new"] = g.priority_new;
    if (o.per_class) {
      json pc = json::object();
      for (const auto& [cls, n] : g.class_n) pc[cls] = {{"n", n}, {"p_star", g.class_p_star.count(cls) ? json(g.class_p_star.at(cls)) : json(nullptr)}};
      e["per_class"] = pc;
    }
    grasps.push_back(e);
  }
  j["grasps"] = grasps;
  return j;
}

void print_learned(std::ostream& out, const LearnOptions& o, const GraspDatabase& db, const LearningResult& r,
                   const std::string& source) {
  out << "learned from " << source << ": " << r.attempts << " attempts, " << r.successes
      << " successes, pooled P-hat = " << fixed(r.p_mean, 4) << ", N_crit = " << o.n_crit << "\n";
  out << "priority set '" << r.updated.priority_set << "' (from '" << db.priority_set << "'), "
      << r.updated.priority_levels << " priority levels\n\n";
  out << std::left << std::setw(16) << "grasp" << std::right << std::setw(8) << "n" << std::setw(10) << "success"
      << std::setw(8) << "P-hat" << std::setw(8) << "P-hat*" << "  " << std::left << std::setw(17) << "Wilson 95%"
      << std::right << std::setw(5) << "old" << std::setw(5) << "new" << "\n";
  for (const GraspEstimate& g : r.grasps) {
    out << std::left << std::setw(16) << g.id << std::right << std::setw(8) << g.n << std::setw(10) << g.successes
        << std::setw(8) << (g.p_hat ? fixed(*g.p_hat, 3) : std::string("-")) << std::setw(8) << fixed(g.p_star, 3)
        << "  " << std::left << std::setw(17)
        << ("[" + fixed(g.wilson95.lo, 3) + "; " + fixed(g.wilson95.hi, 3) + "]") << std::right << std::setw(5)
        << g.priority_old << std::setw(5) << g.priority_new << "\n";
  }
}

// Adds b's counts to a's (per grasp, per grasp and class).
void merge(Counts& a, const Counts& b) {
  std::map<std::string, GraspOutcomeCount> by_id;
  for (const Counts* c : {static_cast<const Counts*>(&a), &b}) {
    for (const GraspOutcomeCount& g : c->counts) {
      GraspOutcomeCount& m = by_id[g.grasp_id];
      m.grasp_id = g.grasp_id;
      m.trials += g.trials;
      m.successes += g.successes;
    }
  }
  std::map<std::pair<std::string, std::string>, GraspClassCount> by_class;
  for (const Counts* c : {static_cast<const Counts*>(&a), &b}) {
    for (const GraspClassCount& g : c->per_class) {
      GraspClassCount& m = by_class[{g.grasp_id, g.pose_class}];
      m.grasp_id = g.grasp_id;
      m.pose_class = g.pose_class;
      m.trials += g.trials;
      m.successes += g.successes;
    }
  }
  a.counts.clear();
  for (auto& [id, g] : by_id) a.counts.push_back(g);
  a.per_class.clear();
  for (auto& [key, g] : by_class) a.per_class.push_back(g);
  a.skipped_other_objects += b.skipped_other_objects;
}

// Per grasp: do the cells agree on its success probability? (chi-square test of
// homogeneity, Holm-adjusted over the grasps tested)
struct GraspAgreement {
  std::string grasp_id;
  HomogeneityTest test;
  double p_holm = 1;
};

std::vector<GraspAgreement> agreement(const GraspDatabase& db, const std::vector<Counts>& per_cell) {
  std::vector<GraspAgreement> out;
  for (const Grasp& g : db.grasps) {
    std::vector<std::pair<std::int64_t, std::int64_t>> groups;
    for (const Counts& c : per_cell) {
      std::int64_t n = 0, k = 0;
      for (const GraspOutcomeCount& x : c.counts) {
        if (x.grasp_id == g.id) {
          n = x.trials;
          k = x.successes;
        }
      }
      groups.emplace_back(n, k);
    }
    GraspAgreement a;
    a.grasp_id = g.id;
    a.test = homogeneity_test(groups);
    if (a.test.groups >= 2) out.push_back(a);
  }
  std::vector<double> p;
  for (const GraspAgreement& a : out) p.push_back(a.test.p_value);
  const std::vector<double> adjusted = holm_adjust(p);
  for (size_t i = 0; i < out.size(); ++i) out[i].p_holm = adjusted[i];
  return out;
}

constexpr double kAgreementAlpha = 0.05;

// learn --cells A,B | --pooled [--publish]: per cell or pooled over the fleet's cells,
// with the test that says whether pooling is justified.
int run_fleet_learn(const LearnOptions& o, const GraspDatabase& db, std::ostream& out, std::ostream& err) {
  const std::string source = printable_location(o.log);
  const ExperienceLog log = ExperienceLog::open(o.log, ExperienceLog::Mode::ReadOnly);
  const std::vector<std::string> known = log.cells();
  const std::vector<std::string> cells = o.cells.empty() ? known : o.cells;
  for (const std::string& c : cells) {
    if (std::find(known.begin(), known.end(), c) == known.end()) {
      std::string list;
      for (const std::string& k : known) list += (list.empty() ? "'" : ", '") + k + "'";
      throw InputError("--cells", c, "no attempts of cell '" + c + "' in " + source + " (its cells: " +
                                         (list.empty() ? "none" : list) + ")");
    }
  }
  if (cells.empty()) throw InputError(o.log, "", "no attempts to learn from");
  if (!o.pooled && cells.size() > 1 && !o.out.empty()) {
    throw InputError("--out", "", "learning per cell gives one set per cell: give --pooled, a single cell, or "
                                  "--publish to put every cell's set in the store");
  }
  std::vector<Counts> per_cell;
  for (const std::string& c : cells) {
    AttemptFilter f;
    f.priority_set = o.priority_set;
    f.cell = c;
    per_cell.push_back(counts_from_log(log, db, f, o.per_class));
  }
  const std::vector<GraspAgreement> agree = agreement(db, per_cell);
  std::vector<std::string> disagree;
  for (const GraspAgreement& a : agree) {
    if (a.p_holm <= kAgreementAlpha) disagree.push_back(a.grasp_id);
  }

  struct Learned {
    std::string cell;  // the cell it is for; empty: every cell
    std::vector<std::string> cells;
    Counts counts;
    LearningResult result;
    std::string source;  // the log and which of its cells, as reports name it
  };
  std::vector<Learned> sets;
  if (o.pooled) {
    Learned l;
    l.cells = cells;
    for (const Counts& c : per_cell) merge(l.counts, c);
    sets.push_back(std::move(l));
  } else {
    for (size_t i = 0; i < cells.size(); ++i) sets.push_back(Learned{cells[i], {cells[i]}, per_cell[i], {}, {}});
  }
  for (Learned& l : sets) {
    l.source = source + (o.pooled ? " (pooled over " + std::to_string(l.cells.size()) + " cells)"
                                  : " (cell " + l.cell + ")");
    l.result =
        learn_priorities(db, l.counts.counts, learning_options(o, l.source), o.per_class ? &l.counts.per_class : nullptr);
    if (l.counts.skipped_other_objects > 0) {
      err << "note: " << (o.pooled ? std::string("pooled") : "cell " + l.cell) << ": skipped "
          << l.counts.skipped_other_objects << " attempts for objects other than '" << db.object << "'\n";
    }
  }
  if (!o.out.empty()) save_grasp_database(sets.front().result.updated, o.out);

  std::vector<std::pair<std::string, std::int64_t>> published;  // (cell, id)
  if (o.publish) {
    LogOpenOptions lo;
    lo.migrate = o.migrate;
    ExperienceLog store = ExperienceLog::open(o.log, ExperienceLog::Mode::OpenExisting, lo);
    for (const Learned& l : sets) {
      json provenance{{"method", "eq3"},
                      {"n_crit", o.n_crit},
                      {"fallback", o.fallback},
                      {"attempts", l.result.attempts},
                      {"p_mean", l.result.p_mean},
                      {"cells", l.cells},
                      {"pooled", o.pooled},
                      {"cells_disagree_on", disagree},
                      {"parent", db.priority_set},
                      {"source", source}};
      if (o.priority_set) provenance["priority_set_filter"] = *o.priority_set;
      // A pooled set over every cell is the fleet's; over listed cells, each one's.
      const std::vector<std::string> targets =
          o.pooled ? (o.cells.empty() ? std::vector<std::string>{""} : l.cells) : std::vector<std::string>{l.cell};
      for (const std::string& t : targets) {
        PublishedPrioritySet p;
        p.cell = t;
        p.object = db.object;
        p.name = l.result.updated.priority_set;
        p.provenance = provenance.dump();
        p.grasps = format_grasp_database(l.result.updated);
        published.emplace_back(t, store.publish_priority_set(p));
      }
    }
  }

  if (o.json) {
    json j;
    j["source"] = source;
    j["cells"] = cells;
    j["pooled"] = o.pooled;
    json tests = json::array();
    for (const GraspAgreement& a : agree) {
      tests.push_back({{"grasp", a.grasp_id},
                       {"cells", a.test.groups},
                       {"chi2", a.test.chi2},
                       {"dof", a.test.dof},
                       {"p_value", a.test.p_value},
                       {"p_holm", a.p_holm},
                       {"min_expected", a.test.min_expected}});
    }
    j["agreement"] = {{"alpha", kAgreementAlpha},
                      {"tests", tests},
                      {"cells_disagree_on", disagree},
                      {"pooling_justified", disagree.empty()}};
    json learned = json::array();
    for (const Learned& l : sets) {
      json e = learned_json(o, db, l.result, source);
      e["cell"] = l.cell;
      e["cells"] = l.cells;
      learned.push_back(e);
    }
    j["sets"] = learned;
    json pub = json::array();
    for (const auto& [cell, id] : published) pub.push_back({{"cell", cell}, {"id", id}});
    j["published"] = pub;
    out << j.dump(2) << "\n";
    return 0;
  }
  if (cells.size() > 1) {
    out << "do the " << cells.size() << " cells agree? chi-square test of homogeneity per grasp (Holm-adjusted, "
        << "alpha " << kAgreementAlpha << ")\n";
    out << std::left << std::setw(16) << "grasp" << std::right << std::setw(7) << "cells" << std::setw(10) << "chi2"
        << std::setw(5) << "dof" << std::setw(10) << "p" << std::setw(10) << "p Holm" << "\n";
    for (const GraspAgreement& a : agree) {
      out << std::left << std::setw(16) << a.grasp_id << std::right << std::setw(7) << a.test.groups << std::setw(10)
          << fixed(a.test.chi2, 3) << std::setw(5) << a.test.dof << std::setw(10) << fixed(a.test.p_value, 4)
          << std::setw(10) << fixed(a.p_holm, 4) << (a.test.min_expected < 5 ? "  (few trials: approximate)" : "")
          << "\n";
    }
    if (disagree.empty()) {
      out << "pooling is justified: no grasp's success differs between the cells\n\n";
    } else {
      std::string list;
      for (const std::string& g : disagree) list += (list.empty() ? "" : ", ") + g;
      out << "the cells disagree on " << disagree.size() << " grasps (" << list
          << "): learn per cell rather than pooled\n\n";
    }
  }
  for (const Learned& l : sets) {
    print_learned(out, o, db, l.result, l.source);
    out << "\n";
  }
  for (const auto& [cell, id] : published) {
    out << "published priority set " << id << " for " << (cell.empty() ? std::string("every cell") : "cell " + cell)
        << "\n";
  }
  if (!o.out.empty()) out << "wrote " << o.out << "\n";
  return 0;
}

}  // namespace

int run_learn(const LearnOptions& o, std::ostream& out, std::ostream& err) {
  if (!o.out.empty() && same_file(o.out, o.grasps)) {
    throw InputError("--out", "", "would overwrite the input grasp database " + o.grasps + "; choose another file");
  }
  if (!o.out.empty() && same_file(o.out, o.log)) {
    throw InputError("--out", "", "would overwrite the experience log " + o.log + "; choose another file");
  }
  std::vector<std::string> warnings;
  const GraspDatabase db = load_grasp_database(o.grasps, &warnings);
  for (const std::string& w : warnings) err << "warning: " << w << "\n";
  struct stat st {};
  const bool server = is_server_location(o.log);
  if (!server && ::stat(o.log.c_str(), &st) != 0) throw InputError(o.log, "", "no such experience log or CSV file");
  const bool is_log = server || looks_like_sqlite_file(o.log);
  if (!o.cells.empty() || o.pooled || o.publish) {
    if (!is_log) throw InputError(o.log, "", "--cells, --pooled and --publish need an experience log, not a CSV file");
    return run_fleet_learn(o, db, out, err);
  }
  AttemptFilter filter;
  filter.priority_set = o.priority_set;
  const Counts counts =
      is_log ? counts_from_log(ExperienceLog::open(o.log, ExperienceLog::Mode::ReadOnly), db, filter, o.per_class)
             : counts_from_csv(o.log, db, o.priority_set, o.per_class, err);
  if (counts.skipped_other_objects > 0) {
    err << "note: skipped " << counts.skipped_other_objects << " attempts for objects other than '" << db.object
        << "'\n";
  }
  const LearningResult r = learn_priorities(db, counts.counts, learning_options(o, printable_location(o.log)),
                                            o.per_class ? &counts.per_class : nullptr);
  if (!o.out.empty()) save_grasp_database(r.updated, o.out);
  if (o.json) {
    out << learned_json(o, db, r, printable_location(o.log)).dump(2) << "\n";
  } else {
    print_learned(out, o, db, r, printable_location(o.log));
    if (!o.out.empty()) out << "\nwrote " << o.out << "\n";
  }
  return 0;
}

namespace {

struct SetData {
  ProportionSummary summary;
  std::vector<bool> outcomes;  // in time order; empty for --counts
  std::vector<double> acf;
  std::optional<LjungBox> ljung_box;
};

std::pair<std::int64_t, std::int64_t> parse_counts(const std::string& text) {
  const auto colon = text.find(':');
  auto bad = [&]() { return InputError("--counts", "", "expected TRIALS:SUCCESSES, got '" + text + "'"); };
  if (colon == std::string::npos) throw bad();
  std::int64_t v[2];
  const std::string parts[2] = {text.substr(0, colon), text.substr(colon + 1)};
  for (int i = 0; i < 2; ++i) {
    if (parts[i].empty() || parts[i].find_first_not_of("0123456789") != std::string::npos || parts[i].size() > 15) {
      throw bad();
    }
    v[i] = std::stoll(parts[i]);
  }
  return {v[0], v[1]};
}

json set_json(const SetData& s) {
  json j;
  j["label"] = s.summary.label;
  j["trials"] = s.summary.trials;
  j["successes"] = s.summary.successes;
  j["failures"] = s.summary.trials - s.summary.successes;
  j["p_hat"] = s.summary.p_hat;
  j["ci95"] = interval_json(s.summary.ci95_normal);
  j["ci95_wilson"] = interval_json(s.summary.ci95_wilson);
  if (s.ljung_box) {
    j["autocorrelation"] = s.acf;
    j["ljung_box"] = {{"lags", s.ljung_box->lags}, {"q", s.ljung_box->q}, {"p_value", s.ljung_box->p_value}};
  }
  return j;
}

std::string ci_text(const Interval& i) { return "[" + fixed(i.lo, 3) + "; " + fixed(i.hi, 3) + "]"; }

}  // namespace

void print_table_i(std::ostream& out, const ProportionSummary& a, const ProportionSummary& b, const ZTest& t) {
  auto row = [&](const ProportionSummary& s) {
    out << std::left << std::setw(28) << (s.label + " priorities") << std::right << std::setw(7) << s.trials
        << std::setw(9) << s.successes << std::setw(9) << (s.trials - s.successes) << std::setw(8) << fixed(s.p_hat, 3)
        << "   " << ci_text(s.ci95_normal) << "\n";
  };
  out << std::left << std::setw(28) << "" << std::right << std::setw(7) << "Total" << std::setw(9) << "Success"
      << std::setw(9) << "Failure" << std::setw(8) << "P-hat" << "   Confidence Interval (95%)\n";
  row(a);
  row(b);
  out << "\nWilson 95%: " << a.label << " " << ci_text(a.ci95_wilson) << ", " << b.label << " " << ci_text(b.ci95_wilson)
      << "\n";
  out << "Eq. (4): z = " << fixed(t.z, 5) << ", one-sided p = " << fixed(t.p_value, 5) << " (H0: P_" << b.label
      << " <= P_" << a.label << "), difference " << fixed(b.p_hat - a.p_hat, 3) << "\n";
}

int run_compare(const CompareOptions& o, std::ostream& out, std::ostream& /*err*/) {
  if (o.log.empty() == o.counts.empty()) {
    throw InputError("compare", "", "give either --log LOG or --counts TRIALS_A:SUCCESSES_A TRIALS_B:SUCCESSES_B");
  }
  SetData a, b;
  std::string name_a = o.a, name_b = o.b;
  if (!o.counts.empty()) {
    if (o.counts.size() != 2) throw InputError("--counts", "", "needs exactly two TRIALS:SUCCESSES values");
    if (name_b.empty()) name_b = "updated";
    const auto ca = parse_counts(o.counts[0]);
    const auto cb = parse_counts(o.counts[1]);
    a.summary = summarize_proportion(ca.first, ca.second, "--counts " + name_a);
    b.summary = summarize_proportion(cb.first, cb.second, "--counts " + name_b);
    a.summary.label = name_a;
    b.summary.label = name_b;
  } else {
    const ExperienceLog log = ExperienceLog::open(o.log, ExperienceLog::Mode::ReadOnly);
    if (name_b.empty()) {
      std::vector<std::string> others;
      for (const std::string& s : log.priority_sets()) {
        if (s != name_a) others.push_back(s);
      }
      if (others.size() != 1) {
        std::string list;
        for (const std::string& s : others) list += (list.empty() ? "'" : ", '") + s + "'";
        throw InputError(log.path(), "", "cannot tell which priority set to compare with '" + name_a +
                                        "'; give --b (other sets in the log: " + (list.empty() ? "none" : list) + ")");
      }
      name_b = others.front();
    }
    if (name_a == name_b) throw InputError("--b", "", "compare two different priority sets");
    for (SetData* s : {&a, &b}) {
      const std::string& name = s == &a ? name_a : name_b;
      AttemptFilter f;
      f.priority_set = name;
      f.object = o.object;
      std::int64_t successes = 0;
      log.for_each_outcome(f, [&](const OutcomeRow& r) {
        s->outcomes.push_back(r.success);
        successes += r.success ? 1 : 0;
      });
      s->summary = summarize_proportion(static_cast<std::int64_t>(s->outcomes.size()), successes,
                                        log.path() + ": priority set '" + name + "'");
      s->summary.label = name;
      // The Bernoulli check of Section V-A: as many lags as asked, but fewer than the
      // trials.
      const int lags = std::min<int>(o.lags, static_cast<int>(s->outcomes.size()) - 1);
      if (lags >= 1) {
        s->acf = autocorrelations(s->outcomes, lags);
        s->ljung_box = ljung_box(s->outcomes, lags);
      }
    }
  }
  const ZTest t = two_proportion_z_test(a.summary, b.summary);

  if (o.json) {
    json j;
    j["a"] = set_json(a);
    j["b"] = set_json(b);
    j["z"] = t.z;
    j["p_value"] = t.p_value;
    j["p_value_two_sided"] = t.p_value_two_sided;
    j["pooled"] = t.pooled;
    j["difference"] = b.summary.p_hat - a.summary.p_hat;
    j["hypothesis"] = "H0: P_" + name_b + " <= P_" + name_a + "; p_value = Phi(z), Eq. (4)";
    if (!o.log.empty()) j["log"] = printable_location(o.log);
    out << j.dump(2) << "\n";
    return 0;
  }
  print_table_i(out, a.summary, b.summary, t);
  for (const SetData* s : {&a, &b}) {
    if (!s->ljung_box) continue;
    out << "autocorrelation of '" << s->summary.label << "' outcomes, lags 1.." << s->ljung_box->lags << ":";
    for (double r : s->acf) out << " " << fixed(r, 3);
    out << "; Ljung-Box Q = " << fixed(s->ljung_box->q, 3) << ", p = " << fixed(s->ljung_box->p_value, 4) << "\n";
  }
  return 0;
}

int run_sample_size(const SampleSizeOptions& o, std::ostream& out, std::ostream& /*err*/) {
  const std::int64_t n = attempts_to_detect(o.p_a, o.p_b, o.alpha, o.power);
  const double achieved = power_to_detect(o.p_a, o.p_b, n, n, o.alpha);
  if (o.json) {
    json j{{"p_a", o.p_a}, {"p_b", o.p_b}, {"alpha", o.alpha}, {"power", o.power},
           {"attempts_per_set", n}, {"attempts_total", 2 * n}, {"power_achieved", achieved}};
    out << j.dump(2) << "\n";
    return 0;
  }
  out << "to detect " << fixed(o.p_a, 3) << " -> " << fixed(o.p_b, 3) << " with the one-sided test of Eq. (4) at alpha "
      << o.alpha << " and power " << o.power << ": " << n << " attempts per priority set (" << 2 * n
      << " in all; power " << fixed(achieved, 3) << ")\n";
  return 0;
}

int run_log_export(const LogExportOptions& o, std::ostream& out, std::ostream& err) {
  if (!o.out.empty() && same_file(o.out, o.log)) {
    throw InputError("--out", "", "would overwrite the experience log " + o.log);
  }
  const ExperienceLog log = ExperienceLog::open(o.log, ExperienceLog::Mode::ReadOnly);
  AttemptFilter f;
  f.priority_set = o.priority_set;
  f.object = o.object;
  std::ostringstream buffer;
  std::ostream& sink = o.out.empty() ? out : buffer;
  write_attempts_csv_header(sink);
  std::int64_t n = 0;
  log.for_each_attempt(f, [&](const AttemptRecord& a) {
    write_attempt_csv_row(sink, a);
    ++n;
  });
  if (!o.out.empty()) {
    write_file_atomically(o.out, buffer.str());
    err << "exported " << n << " attempts to " << o.out << "\n";
  }
  return 0;
}

int run_log_import(const LogImportOptions& o, std::ostream& out, std::ostream& err) {
  if (same_file(o.csv, o.log)) throw InputError("--log", "", "the log and the CSV file are the same file");
  CsvAttempts csv = read_attempts_csv(o.csv);
  for (const std::string& w : csv.warnings) err << "warning: " << w << "\n";
  if (!o.grasps.empty()) {
    const GraspDatabase db = load_grasp_database(o.grasps);
    check_csv_grasp_ids(csv, db, o.csv);
  }
  if (csv.attempts.empty()) throw InputError(o.csv, "", "no attempts to import");
  LogOpenOptions lo;
  lo.migrate = o.migrate;
  ExperienceLog log = ExperienceLog::open(o.log, ExperienceLog::Mode::OpenOrCreate, lo);
  const std::vector<std::int64_t> ids = log.record_batch(csv.attempts);
  out << "imported " << ids.size() << " attempts into " << log.path() << " (ids " << ids.front() << ".."
      << ids.back() << ")\n";
  return 0;
}

int run_log_migrate(const LogMigrateOptions& o, std::ostream& out, std::ostream& /*err*/) {
  const int before = ExperienceLog::open(o.log, ExperienceLog::Mode::ReadOnly).schema_version();
  LogOpenOptions lo;
  lo.migrate = true;
  const ExperienceLog log = ExperienceLog::open(o.log, ExperienceLog::Mode::OpenExisting, lo);
  if (before == log.schema_version()) {
    out << log.path() << ": schema version " << before << ", nothing to migrate\n";
  } else {
    out << log.path() << ": migrated from schema version " << before << " to " << log.schema_version() << "\n";
  }
  return 0;
}

int run_log_info(const LogInfoOptions& o, std::ostream& out, std::ostream& /*err*/) {
  const ExperienceLog log = ExperienceLog::open(o.log, ExperienceLog::Mode::ReadOnly);
  const std::string integrity = log.integrity_check();
  json sets = json::object();
  for (const std::string& s : log.priority_sets()) {
    AttemptFilter f;
    f.priority_set = s;
    std::int64_t n = 0, k = 0;
    log.for_each_outcome(f, [&](const OutcomeRow& r) {
      ++n;
      k += r.success ? 1 : 0;
    });
    sets[s] = {{"trials", n}, {"successes", k}};
  }
  if (o.json) {
    json j{{"log", log.path()},        {"backend", log.backend()},  {"schema_version", log.schema_version()},
           {"attempts", log.count()},  {"objects", log.objects()}, {"priority_sets", sets},
           {"integrity", integrity}};
    out << j.dump(2) << "\n";
  } else {
    out << log.path() << " (" << log.backend() << "): schema version " << log.schema_version() << ", " << log.count() << " attempts, integrity "
        << integrity << "\n";
    for (auto it = sets.begin(); it != sets.end(); ++it) {
      out << "  priority set '" << it.key() << "': " << it.value()["trials"] << " attempts, "
          << it.value()["successes"] << " successes\n";
    }
  }
  return integrity == "ok" ? 0 : 1;
}

int run_fleet_status(const FleetStatusOptions& o, std::ostream& out, std::ostream& /*err*/) {
  const ExperienceLog log = ExperienceLog::open(o.log, ExperienceLog::Mode::ReadOnly);
  std::vector<std::string> objects;
  for (const std::string& ob : log.objects()) {
    if (!ob.empty()) objects.push_back(ob);
  }
  json cells = json::array();
  for (const std::string& cell : log.cells()) {
    AttemptFilter f;
    f.cell = cell;
    std::int64_t n = 0, k = 0;
    for (const GraspOutcomeCount& g : log.outcome_counts(f)) {
      n += g.trials;
      k += g.successes;
    }
    const PickTotals t = log.pick_totals(f);
    json sets = json::object();
    for (const std::string& ob : objects) {
      const auto in_force = log.priority_set_in_force(cell, ob);
      if (!in_force) continue;
      sets[ob] = {{"name", in_force->name},
                  {"id", in_force->id},
                  {"published", in_force->published},
                  {"for", in_force->cell.empty() ? "every cell" : "this cell"}};
    }
    cells.push_back({{"cell", cell},
                     {"attempts", n},
                     {"successes", k},
                     {"success_rate", n > 0 ? json(static_cast<double>(k) / static_cast<double>(n)) : json(nullptr)},
                     {"success_rate_ci95", interval_json(wilson_interval(n, k))},
                     {"picks", t.picks},
                     {"picks_with_a_part", t.with_part},
                     {"picked", t.picked},
                     {"pick_success_rate", t.with_part > 0 ? json(t.success_rate()) : json(nullptr)},
                     {"pick_success_rate_ci95", interval_json(wilson_interval(t.with_part, t.picked))},
                     {"picks_per_hour", t.picks_per_hour()},
                     {"priority_sets_in_force", sets}});
  }
  if (o.json) {
    json j{{"log", log.path()},
           {"backend", log.backend()},
           {"schema_version", log.schema_version()},
           {"cells", cells},
           {"published", log.published_priority_sets().size()}};
    out << j.dump(2) << "\n";
    return 0;
  }
  out << log.path() << " (" << log.backend() << "): " << cells.size() << " cells, "
      << log.published_priority_sets().size() << " priority sets published\n\n";
  out << std::left << std::setw(14) << "cell" << std::right << std::setw(10) << "attempts" << std::setw(9) << "success"
      << "  " << std::left << std::setw(17) << "Wilson 95%" << std::right << std::setw(8) << "picks" << std::setw(8)
      << "picked" << "  " << std::left << std::setw(17) << "per pick 95%" << std::right << std::setw(10) << "picks/h"
      << "  set in force\n";
  for (const json& c : cells) {
    auto ci = [](const json& i) { return "[" + fixed(i[0], 3) + "; " + fixed(i[1], 3) + "]"; };
    std::string in_force;
    for (auto it = c["priority_sets_in_force"].begin(); it != c["priority_sets_in_force"].end(); ++it) {
      in_force += (in_force.empty() ? "" : ", ") + it.key() + ": " + it.value()["name"].get<std::string>() + " (#" +
                  std::to_string(it.value()["id"].get<std::int64_t>()) +
                  (it.value()["for"] == "every cell" ? ", the fleet's" : ", its own") + ")";
    }
    out << std::left << std::setw(14) << c["cell"].get<std::string>() << std::right << std::setw(10)
        << c["attempts"].get<std::int64_t>() << std::setw(9)
        << (c["success_rate"].is_null() ? std::string("-") : fixed(c["success_rate"], 3)) << "  " << std::left
        << std::setw(17) << ci(c["success_rate_ci95"]) << std::right << std::setw(8)
        << c["picks_with_a_part"].get<std::int64_t>() << std::setw(8) << c["picked"].get<std::int64_t>() << "  "
        << std::left << std::setw(17) << (c["pick_success_rate"].is_null() ? "-" : ci(c["pick_success_rate_ci95"]))
        << std::right << std::setw(10) << fixed(c["picks_per_hour"], 1) << "  " << (in_force.empty() ? "-" : in_force)
        << "\n";
  }
  return 0;
}

}  // namespace binpick::learning_cli
