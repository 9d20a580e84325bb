#include "binpick/learning/selection_policy.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <thread>

#include "binpick/core/error.h"
#include "learning/learning_test_util.h"
#include "learning/random.h"

namespace binpick {
namespace {

std::vector<SelectionCandidate> candidates_of(const GraspDatabase& db, const std::vector<int>& grasps) {
  std::vector<SelectionCandidate> c;
  for (int g : grasps) c.push_back({g, db.grasps[static_cast<size_t>(g)].priority});
  return c;
}

// Properties every policy must have: the order is a permutation of the candidates, the
// same seed gives the same order, choose() is the first of order(), empty is empty.
class EveryPolicy : public ::testing::TestWithParam<std::string> {};

TEST_P(EveryPolicy, PermutationDeterminismAndChoose) {
  const GraspDatabase db = test::make_grasp_db(40, 3);
  const auto policy = make_selection_policy(GetParam(), db);
  EXPECT_EQ(policy->name(), GetParam());
  const auto cands = candidates_of(db, {3, 7, 8, 12, 20, 21, 30, 39});
  std::vector<int> sorted_in;
  for (const auto& c : cands) sorted_in.push_back(c.grasp);
  for (std::uint64_t seed = 1; seed < 30; ++seed) {
    std::mt19937_64 r1(seed), r2(seed), r3(seed);
    const std::vector<int> o1 = policy->order(SelectionContext(cands), r1);
    const std::vector<int> o2 = policy->order(SelectionContext(cands), r2);
    EXPECT_EQ(o1, o2);
    std::vector<int> s = o1;
    std::sort(s.begin(), s.end());
    EXPECT_EQ(s, sorted_in);
    const int chosen = policy->choose(SelectionContext(cands), r3);
    if (GetParam() == "weighted_random") {
      EXPECT_NE(std::find(sorted_in.begin(), sorted_in.end(), chosen), sorted_in.end());
    } else {
      EXPECT_EQ(chosen, o1.front());
    }
  }
  std::mt19937_64 rng(1);
  EXPECT_TRUE(policy->order(SelectionContext(), rng).empty());
  EXPECT_EQ(policy->choose(SelectionContext(), rng), -1);
  const std::vector<SelectionCandidate> bad = {{40, 1}};
  EXPECT_THROW(policy->order(SelectionContext(bad), rng), InputError);
}

INSTANTIATE_TEST_SUITE_P(Policies, EveryPolicy, ::testing::ValuesIn(selection_policy_names()));

TEST(Factory, UnknownNameAndBadOptions) {
  const GraspDatabase db = test::make_grasp_db(5);
  try {
    make_selection_policy("greedy", db);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("thompson"), std::string::npos);  // lists the known names
  }
  SelectionPolicyOptions o;
  o.level_weights = {1.0, 0.0};
  EXPECT_THROW(make_selection_policy("weighted_random", db, o), InputError);  // every weight non-zero
  o = {};
  o.weight_decay = 0;
  EXPECT_THROW(make_selection_policy("weighted_random", db, o), InputError);
  o = {};
  o.explore_rate = 1.5;
  EXPECT_THROW(make_selection_policy("explore", db, o), InputError);
  o = {};
  o.success_estimates = {0.5};
  EXPECT_THROW(make_selection_policy("thompson", db, o), InputError);
  o = {};
  o.prior_strength = 0;
  EXPECT_THROW(make_selection_policy("thompson", db, o), InputError);
  o = {};
  o.failure_penalty_s = -1;
  EXPECT_THROW(make_selection_policy("cycle_time", db, o), InputError);
}

TEST(HighestPriority, BestPriorityFirstTiesByIndex) {
  const GraspDatabase db = test::make_grasp_db(9, 3);  // priority = 1 + i % 3
  const auto p = make_selection_policy("highest_priority", db);
  std::mt19937_64 rng(1);
  EXPECT_EQ(p->order(SelectionContext(candidates_of(db, {5, 4, 3, 7, 2})), rng), (std::vector<int>{3, 4, 7, 2, 5}));
  // Priorities in force come from the context, not the database (A/B runs switch sets).
  std::vector<SelectionCandidate> c = {{0, 3}, {1, 1}};
  EXPECT_EQ(p->order(SelectionContext(c), rng), (std::vector<int>{1, 0}));
}

TEST(HighestPriority, RandomTiesStillRespectPriority) {
  const GraspDatabase db = test::make_grasp_db(30, 3);
  SelectionPolicyOptions o;
  o.random_ties = true;
  const auto p = make_selection_policy("highest_priority", db, o);
  std::mt19937_64 rng(4);
  std::map<int, int> first;
  std::vector<int> all;
  for (int i = 0; i < 30; ++i) all.push_back(i);
  for (int k = 0; k < 600; ++k) {
    const auto order = p->order(SelectionContext(candidates_of(db, all)), rng);
    ++first[order.front()];
    for (size_t i = 1; i < order.size(); ++i) {
      EXPECT_LE(db.grasps[static_cast<size_t>(order[i - 1])].priority, db.grasps[static_cast<size_t>(order[i])].priority);
    }
  }
  EXPECT_EQ(first.size(), 10u);  // every priority-1 grasp comes first sometimes
  for (const auto& [g, n] : first) EXPECT_EQ(db.grasps[static_cast<size_t>(g)].priority, 1);
}

TEST(WeightedRandom, FirstChoiceFrequenciesFollowTheWeights) {
  const GraspDatabase db = test::make_grasp_db(3, 3);  // priorities 1, 2, 3
  SelectionPolicyOptions o;
  o.level_weights = {4.0, 2.0, 1.0};
  const auto p = make_selection_policy("weighted_random", db, o);
  std::mt19937_64 rng(8);
  const auto c = candidates_of(db, {0, 1, 2});
  std::map<int, int> first;
  const int runs = 14000;
  for (int k = 0; k < runs; ++k) ++first[p->choose(SelectionContext(c), rng)];
  EXPECT_NEAR(first[0] / double(runs), 4.0 / 7.0, 0.02);
  EXPECT_NEAR(first[1] / double(runs), 2.0 / 7.0, 0.02);
  EXPECT_NEAR(first[2] / double(runs), 1.0 / 7.0, 0.02);
  // order() puts the grasps first with the same frequencies.
  std::map<int, int> ordered_first;
  for (int k = 0; k < runs; ++k) ++ordered_first[p->order(SelectionContext(c), rng).front()];
  EXPECT_NEAR(ordered_first[0] / double(runs), 4.0 / 7.0, 0.02);
  EXPECT_NEAR(ordered_first[2] / double(runs), 1.0 / 7.0, 0.02);
}

TEST(WeightedRandom, LowestPriorityKeepsANonZeroChance) {
  GraspDatabase db = test::make_grasp_db(2, 2);
  db.priority_levels = 2000;
  db.grasps[1].priority = 2000;  // decay^1999 underflows; the weight must not be 0
  const auto p = make_selection_policy("weighted_random", db);
  std::mt19937_64 rng(1);
  const auto c = candidates_of(db, {0, 1});
  int low_first = 0;
  for (int k = 0; k < 1000; ++k) low_first += p->choose(SelectionContext(c), rng) == 1;
  EXPECT_LT(low_first, 5);  // tiny, so practically never, but the order stays defined
  EXPECT_EQ(p->order(SelectionContext(c), rng).size(), 2u);
}

TEST(Explore, ExploresAtTheConfiguredRateAndOnlyLowerPriorities) {
  const GraspDatabase db = test::make_grasp_db(12, 3);
  SelectionPolicyOptions o;
  o.explore_rate = 0.2;
  const auto p = make_selection_policy("explore", db, o);
  std::mt19937_64 rng(12);
  std::vector<int> all;
  for (int i = 0; i < 12; ++i) all.push_back(i);
  const auto c = candidates_of(db, all);
  int explored = 0;
  std::map<int, int> explored_grasps;
  const int runs = 10000;
  for (int k = 0; k < runs; ++k) {
    const auto order = p->order(SelectionContext(c), rng);
    if (order.front() != 0) {
      ++explored;
      ++explored_grasps[order.front()];
      EXPECT_GT(db.grasps[static_cast<size_t>(order.front())].priority, 1);
      EXPECT_EQ(order[1], 0);  // then back to highest priority
    }
  }
  EXPECT_NEAR(explored / double(runs), 0.2, 0.015);
  EXPECT_EQ(explored_grasps.size(), 8u);  // every lower-priority grasp is tried sometimes
  // All candidates at the same priority: nothing lower to explore.
  const std::vector<SelectionCandidate> same = {{0, 1}, {3, 1}};
  for (int k = 0; k < 50; ++k) EXPECT_EQ(p->choose(SelectionContext(same), rng), 0);
}

TEST(Thompson, PriorsFromPrioritiesAndStatedPriors) {
  GraspDatabase db = test::make_grasp_db(3, 3);
  SelectionPolicyOptions o;
  EXPECT_DOUBLE_EQ(assumed_success(db, 0, o), 0.8);
  EXPECT_DOUBLE_EQ(assumed_success(db, 1, o), 0.6);
  EXPECT_DOUBLE_EQ(assumed_success(db, 2, o), 0.4);
  db.grasps[2].prior_success = 0.99;
  EXPECT_DOUBLE_EQ(assumed_success(db, 2, o), 0.99);
  // A learned database's Eq. (3) estimate outranks the engineer's stated prior.
  db.grasps[2].success_estimate = 0.55;
  EXPECT_DOUBLE_EQ(assumed_success(db, 2, o), 0.55);
  o.success_estimates = {0.1, 0.2, 0.3};
  EXPECT_DOUBLE_EQ(assumed_success(db, 2, o), 0.3);
}

TEST(Thompson, LearnsOnlineWhichGraspIsBetter) {
  // Two grasps: the engineer prefers g000, but g001 is really better.
  const GraspDatabase db = test::make_grasp_db(2, 2);
  const auto p = make_selection_policy("thompson", db);
  std::mt19937_64 rng(21), world(22);
  const double truth[2] = {0.5, 0.9};
  const auto c = candidates_of(db, {0, 1});
  int better = 0;
  for (int k = 0; k < 2000; ++k) {
    const int g = p->choose(SelectionContext(c), rng);
    p->observe(g, (world() >> 11) * 0x1.0p-53 < truth[g]);
    if (k >= 1000) better += g == 1;
  }
  EXPECT_GT(better, 900);
  EXPECT_THROW(p->observe(5, true), InputError);
}

TEST(Thompson, GuardKeepsPoorGraspsOutOfFirstPlace) {
  const GraspDatabase db = test::make_grasp_db(3, 3);
  SelectionPolicyOptions o;
  o.success_estimates = {0.9, 0.85, 0.3};
  o.prior_strength = 2;  // weak priors: unguarded, grasp 2 often comes first
  const auto unguarded = make_selection_policy("thompson", db, o);
  o.guard_margin = 0.1;
  const auto guarded = make_selection_policy("thompson", db, o);
  const auto c = candidates_of(db, {0, 1, 2});
  std::mt19937_64 r1(5), r2(5);
  int poor_first_unguarded = 0, middle_first_guarded = 0;
  for (int k = 0; k < 3000; ++k) {
    poor_first_unguarded += unguarded->choose(SelectionContext(c), r1) == 2;
    const auto order = guarded->order(SelectionContext(c), r2);
    EXPECT_NE(order.front(), 2);
    EXPECT_EQ(order.back(), 2);
    middle_first_guarded += order.front() == 1;
  }
  EXPECT_GT(poor_first_unguarded, 100);
  EXPECT_GT(middle_first_guarded, 300);  // within the margin: still explored
}

// With the level prior, one grasp's failures lower the hopes for the untried grasps of
// its level: after g000 (level 1) fails 20 times, the untried g002 (level 1) falls below
// the untried g001 (level 2). With the fixed mapping g002 keeps its 0.8 and stays first.
TEST(Thompson, LevelPriorFollowsTheLevelsOutcomes) {
  GraspDatabase db = test::make_grasp_db(3, 2);
  db.grasps[2].priority = 1;  // g000 and g002 level 1, g001 level 2
  SelectionPolicyOptions o;
  o.guard_margin = 0;  // greedy on the posterior mean: the order is the means'
  const auto fixed = make_selection_policy("thompson", db, o);
  o.level_prior = true;
  const auto level = make_selection_policy("thompson", db, o);
  const auto untried = candidates_of(db, {1, 2});
  std::mt19937_64 rng(3);
  // Before any outcome both priors are the mapping: level 1 (0.8) before level 2 (0.4).
  EXPECT_EQ(level->choose(SelectionContext(untried), rng), 2);
  for (int k = 0; k < 20; ++k) {
    fixed->observe(0, false);
    level->observe(0, false);
  }
  EXPECT_EQ(fixed->choose(SelectionContext(untried), rng), 2);
  EXPECT_EQ(level->choose(SelectionContext(untried), rng), 1);
  // The level's successes raise it again; a grasp with a stated prior keeps its own.
  for (int k = 0; k < 60; ++k) level->observe(0, true);
  EXPECT_EQ(level->choose(SelectionContext(untried), rng), 2);
  db.grasps[2].prior_success = 0.1;
  const auto stated = make_selection_policy("thompson", db, o);
  for (int k = 0; k < 60; ++k) stated->observe(0, true);
  EXPECT_EQ(stated->choose(SelectionContext(untried), rng), 1);
}

// The greedy policy with the level prior, the same with a confidence guard of 0.8, and
// the engineer's baseline, on one database.
struct GuardedPolicies {
  explicit GuardedPolicies(const GraspDatabase& db) {
    SelectionPolicyOptions o;
    o.guard_margin = 0;
    o.level_prior = true;
    greedy = make_selection_policy("thompson", db, o);
    o.guard_confidence = 0.8;
    confident = make_selection_policy("thompson", db, o);
    baseline = make_selection_policy("highest_priority", db);
  }
  std::unique_ptr<SelectionPolicy> greedy, confident, baseline;
};

// The confidence guard: production keeps the engineer's choice (highest_priority) until
// the posterior says with the stated confidence that another grasp is better.
TEST(Thompson, ConfidenceGuardKeepsTheBaselinesChoiceUntilTheEvidence) {
  const GraspDatabase db = test::make_grasp_db(6, 2);  // g000, g002, g004 level 1
  const GuardedPolicies p(db);
  const auto& [greedy, confident, baseline] = p;
  const auto c = candidates_of(db, {5, 4, 3, 2, 1, 0});
  // Untried, the level-1 grasps tie: the greedy policy draws among them, the confident
  // one keeps the baseline's whole order.
  int greedy_leaves = 0;
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    std::mt19937_64 r1(seed), r2(seed), r3(seed);
    EXPECT_EQ(confident->order(SelectionContext(c), r1), baseline->order(SelectionContext(c), r2));
    greedy_leaves += greedy->choose(SelectionContext(c), r3) != 0;
  }
  EXPECT_GT(greedy_leaves, 10);
  std::mt19937_64 rng(7);
  // Two failures of g000 are not evidence enough against it at 0.8.
  confident->observe(0, false);
  confident->observe(0, false);
  EXPECT_EQ(confident->choose(SelectionContext(c), rng), 0);
  // Many failures of g000 and successes of g002 are: g002 goes first. g000 (22 failures)
  // is now credibly worse than every other grasp, even the untried ones at their level's
  // prior (g004 at level 1's success so far, the level-2 grasps at 0.4), so those come
  // next by their means, and g000 last.
  for (int k = 0; k < 20; ++k) {
    confident->observe(0, false);
    confident->observe(2, k % 4 != 0);
  }
  const std::vector<int> order = confident->order(SelectionContext(c), rng);
  EXPECT_EQ(order, (std::vector<int>{2, 4, 1, 3, 5, 0}));
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {  // choose() is order().front(), drawn alike
    std::mt19937_64 r1(seed), r2(seed);
    EXPECT_EQ(confident->choose(SelectionContext(c), r1), confident->order(SelectionContext(c), r2).front());
    EXPECT_EQ(r1(), r2());
  }
  // Where g000 is not among the candidates, the baseline's first choice is g002 itself,
  // which nothing beats: the baseline's order.
  const auto without_0 = candidates_of(db, {1, 2, 3, 4});
  std::mt19937_64 r4(3), r5(3);
  EXPECT_EQ(confident->order(SelectionContext(without_0), r4), baseline->order(SelectionContext(without_0), r5));
  EXPECT_EQ(confident->choose(SelectionContext(c), rng), 2);
  SelectionPolicyOptions o;
  o.guard_confidence = 1.0;
  EXPECT_THROW(make_selection_policy("thompson", db, o), InputError);
  o.guard_confidence = 0.3;
  EXPECT_THROW(make_selection_policy("thompson", db, o), InputError);
  o.guard_confidence = std::nan("");
  EXPECT_THROW(make_selection_policy("thompson", db, o), InputError);
}

// A simulated cell in miniature: each pick offers a random three of six grasps, and the
// engineer's favourite g000 (level 1 with g002 and g004) is the worst. Every policy is
// judged on the same outcome draw per pick (common random numbers).
struct MiniatureCell {
  const GraspDatabase db = test::make_grasp_db(6, 2);
  const double truth[6] = {0.3, 0.6, 0.55, 0.6, 0.5, 0.65};
  std::mt19937_64 world{11};
  double u = 0;  // this pick's outcome draw: grasp g holds when u < truth[g]
  std::vector<SelectionCandidate> next_pick() {
    std::vector<int> all = {0, 1, 2, 3, 4, 5};
    for (size_t i = all.size() - 1; i > 0; --i) std::swap(all[i], all[world() % (i + 1)]);
    const auto c = candidates_of(db, {all[0], all[1], all[2]});
    u = (world() >> 11) * 0x1.0p-53;
    return c;
  }
  bool holds(int g) const { return u < truth[g]; }
};

// In the miniature cell the confident policy ends ahead of the baseline and is never
// more than a point behind it on the way; the greedy policy leaves the baseline's choice
// more often before it knows anything.
TEST(Thompson, ConfidenceGuardLearnsWithoutFallingBehindTheBaseline) {
  MiniatureCell cell;
  const GuardedPolicies p(cell.db);
  const auto& [greedy, confident, baseline] = p;
  std::mt19937_64 r1(12), r2(13), r0(14);
  int base = 0, conf = 0, greedy_early_leaves = 0, conf_early_leaves = 0;
  double worst = 0;
  for (int k = 1; k <= 1500; ++k) {
    const auto c = cell.next_pick();
    const int gb = baseline->choose(SelectionContext(c), r0);
    const int gc = confident->choose(SelectionContext(c), r1);
    const int gg = greedy->choose(SelectionContext(c), r2);
    base += cell.holds(gb);
    conf += cell.holds(gc);
    confident->observe(gc, cell.holds(gc));
    greedy->observe(gg, cell.holds(gg));
    if (k <= 30) {
      conf_early_leaves += gc != gb;
      greedy_early_leaves += gg != gb;
    }
    if (k % 50 == 0) worst = std::min(worst, static_cast<double>(conf - base) / k);
  }
  // g000 is the baseline's first choice on half the picks, 0.3 against about 0.6: some 225
  // picks to gain over 1500.
  EXPECT_GT(conf, base + 150);
  EXPECT_GE(worst, -0.01) << "confident " << conf << ", baseline " << base;
  EXPECT_LT(conf_early_leaves, greedy_early_leaves);
}

// relearn is the paper's update run in production: highest_priority until its first
// update, then the Eq. (3) ranking (level fallback) of everything it has observed.
TEST(Relearn, IsTheBaselineUntilItsFirstUpdateThenEq3OfWhatItObserved) {
  const GraspDatabase db = test::make_grasp_db(9, 3);  // level 1: g000 g003 g006; 2: g001 g004 g007
  SelectionPolicyOptions o;
  o.relearn_every = 10;
  o.relearn.n_crit = 10;
  const auto p = make_selection_policy("relearn", db, o);
  const auto baseline = make_selection_policy("highest_priority", db);
  const auto c = candidates_of(db, {8, 7, 6, 5, 4, 3, 2, 1, 0});
  std::mt19937_64 rng(1);
  const std::vector<int> engineer = baseline->order(SelectionContext(c), rng);
  EXPECT_EQ(p->order(SelectionContext(c), rng), engineer);
  for (int k = 0; k < 6; ++k) p->observe(0, false);
  for (int k = 0; k < 3; ++k) p->observe(3, true);
  EXPECT_EQ(p->order(SelectionContext(c), rng), engineer);  // 9 of 10: no update yet
  EXPECT_FALSE(p->learned_success(0).has_value());
  p->observe(1, true);
  // Level 1 succeeded 3 of 9, level 2 1 of 1, level 3 is untried (pooled 0.4). P-hat*:
  // g001 1.0 and the untried g004, g007 at level 2's 1.0 (the tried one first), g003
  // 0.3 + 0.7 / 3 = 0.53, the level-3 grasps 0.4, the untried g006 0.33, g000 0.13.
  const std::vector<int> learned = p->order(SelectionContext(c), rng);
  EXPECT_EQ(learned, (std::vector<int>{1, 4, 7, 3, 2, 5, 8, 6, 0}));
  EXPECT_EQ(p->choose(SelectionContext(c), rng), 1);
  ASSERT_TRUE(p->learned_success(0).has_value());  // its P-hat*, for the object order
  EXPECT_NEAR(*p->learned_success(0), 0.4 / 3.0, 1e-12);
  EXPECT_NEAR(*p->learned_success(4), 1.0, 1e-12);
  EXPECT_FALSE(baseline->learned_success(0).has_value());
  // The update is the batch update of the same counts.
  const LearningResult batch =
      learn_priorities(db, {{"g000", 6, 0}, {"g003", 3, 3}, {"g001", 1, 1}}, o.relearn);
  std::vector<SelectionCandidate> updated;
  for (const SelectionCandidate& s : c) {
    updated.push_back({s.grasp, batch.updated.grasps[static_cast<size_t>(s.grasp)].priority});
  }
  EXPECT_EQ(learned, baseline->order(SelectionContext(updated), rng));
  // Nothing moves until the next tenth attempt, however telling the ones between.
  for (int k = 0; k < 9; ++k) p->observe(1, false);
  EXPECT_EQ(p->order(SelectionContext(c), rng), learned);
  p->observe(1, false);
  EXPECT_NE(p->order(SelectionContext(c), rng).front(), 1);

  EXPECT_THROW(p->observe(9, true), InputError);  // not a grasp of the database
  o.relearn_every = 0;
  EXPECT_THROW(make_selection_policy("relearn", db, o), InputError);
  o.relearn_every = 5;
  o.relearn.n_crit = 0;
  EXPECT_THROW(make_selection_policy("relearn", db, o), InputError);
  o.relearn.n_crit = std::nan("");
  EXPECT_THROW(make_selection_policy("relearn", db, o), InputError);
}

// relearn with the confidence guard: the engineer's order unless the last update's P-hat*
// of a candidate beats the baseline's first choice's with the stated confidence (the
// normal approximation, v = P-hat* (1 - P-hat*) / max(N, N_crit)).
TEST(Relearn, ConfidenceGuardKeepsTheBaselinesChoiceUntilTheUpdateIsSure) {
  const GraspDatabase db = test::make_grasp_db(9, 3);
  SelectionPolicyOptions o;
  o.relearn_every = 4;
  o.relearn.n_crit = 10;
  const auto plain = make_selection_policy("relearn", db, o);
  o.guard_confidence = 0.8;
  const auto guarded = make_selection_policy("relearn", db, o);
  const auto c = candidates_of(db, {8, 7, 6, 5, 4, 3, 2, 1, 0});
  std::mt19937_64 rng(1);
  const std::vector<int> engineer = {0, 3, 6, 1, 4, 7, 2, 5, 8};
  const auto observe = [&](int g, bool success) {
    plain->observe(g, success);
    guarded->observe(g, success);
  };
  EXPECT_FALSE(guarded->learned_success_of_choice(SelectionContext(c)).has_value());  // no update yet
  observe(0, false);
  observe(0, true);
  observe(3, true);
  observe(3, true);
  // Level 1 (and the pooled mean) 0.75: P-hat* g003 0.8, the untried 0.75, g000 0.7. The
  // plain update puts g003 first and g000 last; 0.8 - 0.7 is not sure at 0.8.
  EXPECT_EQ(plain->order(SelectionContext(c), rng), (std::vector<int>{3, 6, 1, 4, 7, 2, 5, 8, 0}));
  EXPECT_EQ(guarded->order(SelectionContext(c), rng), engineer);
  EXPECT_EQ(guarded->choose(SelectionContext(c), rng), 0);
  // A part's success in the object order is the estimate of the grasp each would try.
  EXPECT_NEAR(*plain->learned_success_of_choice(SelectionContext(c)), 0.8, 1e-12);
  EXPECT_NEAR(*guarded->learned_success_of_choice(SelectionContext(c)), 0.7, 1e-12);
  for (int k = 0; k < 4; ++k) observe(0, false);
  // Level 1 now 3 of 8: g000 0.25, g003 0.5, the untried 0.375. g003 is sure (0.25 against
  // 0.84 sqrt(0.025 + 0.019) = 0.18), the untried are not (0.125 against 0.17): g003
  // first, the rest in the engineer's order.
  EXPECT_EQ(guarded->order(SelectionContext(c), rng), (std::vector<int>{3, 0, 6, 1, 4, 7, 2, 5, 8}));
  EXPECT_EQ(guarded->choose(SelectionContext(c), rng), 3);
  EXPECT_EQ(plain->order(SelectionContext(c), rng), (std::vector<int>{3, 6, 1, 4, 7, 2, 5, 8, 0}));
  // Without g003 among the candidates nothing is sure: the engineer's order.
  const auto without_3 = candidates_of(db, {0, 1, 2, 4, 5, 6, 7, 8});
  EXPECT_EQ(guarded->order(SelectionContext(without_3), rng), (std::vector<int>{0, 6, 1, 4, 7, 2, 5, 8}));
  EXPECT_EQ(guarded->choose(SelectionContext(without_3), rng), 0);
  // The object order's bound sees the update's estimates either way; a part's success
  // is that of the grasp the guard lets it try.
  EXPECT_NEAR(*guarded->learned_success(0), 0.25, 1e-12);
  EXPECT_NEAR(*guarded->learned_success_of_choice(SelectionContext(c)), 0.5, 1e-12);
  EXPECT_NEAR(*guarded->learned_success_of_choice(SelectionContext(without_3)), 0.25, 1e-12);
  EXPECT_NEAR(*plain->learned_success_of_choice(SelectionContext(without_3)), 0.375, 1e-12);
  EXPECT_FALSE(guarded->learned_success_of_choice(SelectionContext()).has_value());
  o.guard_confidence = 1.0;
  EXPECT_THROW(make_selection_policy("relearn", db, o), InputError);
}

// In the miniature cell relearn, updating every 50 picks, plain and with the confidence
// guard, ends well ahead of the baseline; with the guard it is never more than a point
// behind on the way.
TEST(Relearn, LearnsInProductionWhatTheBatchUpdateLearns) {
  for (double confidence : {0.0, 0.7}) {
    MiniatureCell cell;
    SelectionPolicyOptions o;
    o.guard_confidence = confidence;
    const auto relearn = make_selection_policy("relearn", cell.db, o);
    const auto baseline = make_selection_policy("highest_priority", cell.db);
    std::mt19937_64 r0(14), r1(12);
    int base = 0, learned = 0, first_fifty_differ = 0;
    double worst = 0;
    for (int k = 1; k <= 1500; ++k) {
      const auto c = cell.next_pick();
      const int gb = baseline->choose(SelectionContext(c), r0);
      const int gr = relearn->choose(SelectionContext(c), r1);
      if (k <= 50) first_fifty_differ += gr != gb;
      base += cell.holds(gb);
      learned += cell.holds(gr);
      relearn->observe(gr, cell.holds(gr));
      if (k % 50 == 0) worst = std::min(worst, static_cast<double>(learned - base) / k);
    }
    EXPECT_EQ(first_fifty_differ, 0) << confidence;  // the engineer's choices until the first update
    EXPECT_GT(learned, base + 150) << "relearn " << learned << ", baseline " << base << ", guard " << confidence;
    if (confidence > 0) {
      EXPECT_GE(worst, -0.01) << "relearn " << learned << ", baseline " << base;
    }
  }
}

TEST(SelectionPolicy, ObserveWhileOthersChoose) {
  const GraspDatabase db = test::make_grasp_db(50, 3);
  SelectionPolicyOptions o;
  o.relearn_every = 7;
  for (const char* name : {"thompson", "relearn"}) {
    const auto p = make_selection_policy(name, db, o);
    std::vector<int> all;
    for (int i = 0; i < 50; ++i) all.push_back(i);
    const auto c = candidates_of(db, all);
    std::vector<std::thread> threads;
    for (int t = 0; t < 4; ++t) {
      threads.emplace_back([&, t] {
        std::mt19937_64 rng(static_cast<std::uint64_t>(t));
        for (int k = 0; k < 300; ++k) {
          const int g = p->choose(SelectionContext(c), rng);
          if (t % 2 == 0) p->observe(g, k % 3 != 0);
        }
      });
    }
    for (auto& th : threads) th.join();
    std::mt19937_64 rng(1);
    EXPECT_EQ(p->order(SelectionContext(c), rng).size(), 50u) << name;
  }
}

// selection_policy_learns_online names exactly the policies whose order moves with what
// they observe: after a run of failures of the grasps that came first and successes of
// the others, the same RNG state gives another order exactly for those.
TEST(SelectionPolicy, LearnsOnlineNamesThePoliciesThatObserve) {
  const GraspDatabase db = test::make_grasp_db(12, 3);
  std::vector<int> all;
  for (int i = 0; i < 12; ++i) all.push_back(i);
  const auto c = candidates_of(db, all);
  EXPECT_FALSE(selection_policy_learns_online("no_such_policy"));
  for (const std::string& name : selection_policy_names()) {
    const auto p = make_selection_policy(name, db);
    std::mt19937_64 r(77);
    const std::vector<int> before = p->order(SelectionContext(c), r);
    for (int k = 0; k < 200; ++k) {
      for (int i = 0; i < 12; ++i) p->observe(before[static_cast<size_t>(i)], i >= 6);
    }
    r.seed(77);
    const std::vector<int> after = p->order(SelectionContext(c), r);
    EXPECT_EQ(before != after, selection_policy_learns_online(name)) << name;
  }
}

TEST(CycleTime, TradesSuccessAgainstTime) {
  const GraspDatabase db = test::make_grasp_db(3, 3);
  SelectionPolicyOptions o;
  o.success_estimates = {0.9, 0.8, 0.95};
  o.times = {{0.1, 6.0}, {0.1, 2.0}, {2.0, 8.0}};
  o.failure_penalty_s = 3.0;
  const auto p = make_selection_policy("cycle_time", db, o);
  // rates: 0.9/(6.1+0.3)=0.141, 0.8/(2.1+0.6)=0.296, 0.95/(10+0.15)=0.094
  std::mt19937_64 rng(1);
  EXPECT_EQ(p->order(SelectionContext(candidates_of(db, {0, 1, 2})), rng), (std::vector<int>{1, 0, 2}));
  // A failure costing a lot more favours the reliable grasp.
  o.failure_penalty_s = 60;
  const auto q = make_selection_policy("cycle_time", db, o);
  // rates: 0.9/12.1=0.074, 0.8/14.1=0.057, 0.95/13=0.073
  EXPECT_EQ(q->order(SelectionContext(candidates_of(db, {0, 1, 2})), rng), (std::vector<int>{0, 2, 1}));
}

TEST(CycleTime, TimeEstimatesFromALog) {
  test::TempDir dir;
  const GraspDatabase db = test::make_grasp_db(3, 3);
  auto log = ExperienceLog::open(dir.file("t.bplog"), ExperienceLog::Mode::Create);
  AttemptRecord a = test::make_attempt("g000", true);
  a.planning_time_ms = 100;
  a.motion_time_s = 3;
  log.record(a);
  a.planning_time_ms = 300;
  a.motion_time_s = 0;  // planning failed: nothing moved
  a.success = false;
  a.failure_reason = FailureReason::NoPath;
  log.record(a);
  a = test::make_attempt("other_part_grasp", true);
  log.record(a);
  const auto t = estimate_grasp_times(log, db, {}, 0.5, 4.0);
  ASSERT_EQ(t.size(), 3u);
  EXPECT_DOUBLE_EQ(t[0].planning_time_s, 0.2);  // mean of 100 and 300 ms
  EXPECT_DOUBLE_EQ(t[0].motion_time_s, 3.0);
  EXPECT_DOUBLE_EQ(t[1].planning_time_s, 0.5);
  EXPECT_DOUBLE_EQ(t[1].motion_time_s, 4.0);
  SelectionPolicyOptions o;
  o.times = t;
  EXPECT_NO_THROW(make_selection_policy("cycle_time", db, o));
}


// The tabulated Beta sampler of Thompson sampling against the exact gamma-ratio sampler:
// the same mean and spread, and CDFs that never differ by more than a percent.
TEST(BetaQuantiles, MatchesTheGammaRatioSampler) {
  for (const auto& [a, b] : std::vector<std::pair<double, double>>{{1, 1}, {1.5, 9}, {9, 3}, {60, 25}, {400, 900}}) {
    SCOPED_TRACE(::testing::Message() << "Beta(" << a << ", " << b << ")");
    learning_random::BetaQuantiles table;
    table.build(a, b);
    std::mt19937_64 r1(11), r2(12);
    learning_random::NormalPairs normal;
    const int n = 40000;
    std::vector<double> x(n), y(n);
    double mx = 0, my = 0;
    for (int i = 0; i < n; ++i) {
      x[static_cast<size_t>(i)] = table.draw(r1);
      y[static_cast<size_t>(i)] = learning_random::beta_variate(a, b, r2, normal);
      mx += x[static_cast<size_t>(i)];
      my += y[static_cast<size_t>(i)];
      ASSERT_GE(x[static_cast<size_t>(i)], 0.0);
      ASSERT_LE(x[static_cast<size_t>(i)], 1.0);
    }
    mx /= n;
    my /= n;
    const double mean = a / (a + b), sd = std::sqrt(a * b / ((a + b) * (a + b) * (a + b + 1)));
    EXPECT_NEAR(mx, mean, 4 * sd / std::sqrt(double(n)) + 1e-4);
    double vx = 0;
    for (double v : x) vx += (v - mx) * (v - mx);
    EXPECT_NEAR(std::sqrt(vx / (n - 1)), sd, 0.03 * sd);
    std::sort(x.begin(), x.end());
    std::sort(y.begin(), y.end());
    // Two-sample Kolmogorov-Smirnov distance; 0.012 is its 1% critical value for 40,000 each.
    double d = 0;
    size_t i = 0, j = 0;
    while (i < x.size() && j < y.size()) {
      if (x[i] <= y[j]) ++i;
      else ++j;
      d = std::max(d, std::abs(double(i) / n - double(j) / n));
    }
    EXPECT_LT(d, 0.012);
  }
}

}  // namespace
}  // namespace binpick
