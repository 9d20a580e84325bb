// Grasp selection policies: given the applicable grasps Omega(p) of a detected object
// (indices into the grasp database and the priorities in force), a policy returns the
// order in which the pick loop should try them (it plans each in turn until one works).
//
//  - "highest_priority": the paper's Section IV-B.2, best priority first; within a
//    priority level the higher learned success_estimate first (learned databases with
//    levels), then database order. A database learned per pose class ranks, for a
//    context with a pose class, by the class's estimate of each grasp (its overall
//    success_estimate where the class has none), then as above.
//  - "weighted_random": Section IV-B.1, a random order in which every grasp has a
//    non-zero chance to come first; weight w(priority) = decay^(priority - 1), or per
//    level weights, all > 0 (sampling without replacement, Efraimidis and Spirakis,
//    "Weighted random sampling with a reservoir", IPL 97(5), 2006).
//  - "explore": highest priority, but with probability `explore_rate` a uniformly
//    chosen grasp of lower priority than the best goes first, as the paper's conclusion
//    proposes for running production.
//  - "thompson": Thompson sampling with a Beta(a, b) posterior per grasp, started from
//    the stated prior_success (or from the priority level mapped linearly onto
//    [prior_low, prior_high]) with `prior_strength` pseudo-attempts, updated online by
//    observe(); the Beta draws come from a tabulated quantile function per grasp, rebuilt
//    when the grasp is observed (learning/random.h). With `level_prior` a grasp without a
//    stated prior starts from its priority level's success so far instead of the fixed
//    mapping. With `guard_margin` >= 0 only grasps whose posterior mean is within the
//    margin of the best candidate's may be drawn first, so the expected success of a
//    pick never drops more than the margin below the current best. With
//    `guard_confidence` c in [0.5, 1) the order is highest_priority's (the engineer's
//    baseline) unless a candidate beats the baseline's first choice with posterior
//    probability above c; only such candidates go first (drawn, and guarded, among
//    themselves), so production leaves the baseline's choice only on evidence.
//  - "relearn": the paper's update run in production. It orders as highest_priority on
//    the priorities in force, and after every `relearn_every` observed attempts it
//    re-ranks all grasps by Eq. (3) (learn_priorities with `relearn`'s options) from
//    every attempt it has observed, as the paper's step 3 does from a batch: until the
//    first update it is highest_priority, and each update is the batch update from the
//    attempts so far. The candidates' priorities are ignored once it has re-ranked, and
//    the P-hat* of the grasp it would try first among a part's feasible grasps is the
//    part's success in the pick planner's object order (learned_success_of_choice), as
//    an updated database's success_estimates are for the batch update. With the guard
//    that is the grasp the guard lets it choose, so the parts are ranked by what will
//    be tried on them. With `guard_confidence` c the
//    order is highest_priority's unless the last update's P-hat* of a candidate beats the
//    baseline's first choice's with probability above c (normal approximation, variance
//    P-hat* (1 - P-hat*) / max(N, N_crit)); such candidates go first in the update's
//    order, the others follow in the baseline's.
//  - "cycle_time": by expected successful picks per second if the grasp is tried:
//      rate = p / (t_plan + t_motion + (1 - p) t_fail),
//    with p the success estimate and t_fail the extra time a failure costs (re-scan,
//    clearing the gripper); planning and motion times per grasp from the log or defaults.
//
// Determinism: the order depends only on the context, the policy's state and the RNG
// passed in; all random variates are built from the raw mt19937_64 output, so a seed
// gives the same order with any standard library. Ties are broken by database index.
//
// Thread safety: order() is const and may be called from several threads at once, each
// with its own RNG. observe() of "thompson" and "relearn" locks an internal mutex, which order() also
// takes, so observing while other threads choose is safe (the stateless policies ignore
// observe()).
//
// Usage:
//   auto policy = make_selection_policy("thompson", db, {});
//   std::mt19937_64 rng(seed);
//   std::vector<int> try_order = policy->order({candidates}, rng);
//   ... policy->observe(try_order[k], success);
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "binpick/learning/estimators.h"
#include "binpick/learning/experience_log.h"
#include "binpick/objects/grasp_database.h"

namespace binpick {

struct SelectionCandidate {
  int grasp = -1;    // index into the grasp database
  int priority = 1;  // priority in force (1 = best)
};

struct SelectionContext {
  // Omega(p). The policy reads it during the call only.
  const SelectionCandidate* candidates = nullptr;
  size_t size = 0;
  // pose_class() of the estimate (empty: unknown); policies of per-class databases use it.
  std::string pose_class;

  SelectionContext() = default;
  explicit SelectionContext(const std::vector<SelectionCandidate>& c) : candidates(c.data()), size(c.size()) {}
};

class SelectionPolicy {
 public:
  virtual ~SelectionPolicy() = default;
  virtual const char* name() const = 0;
  // Grasp indices (the candidates' `grasp` values) in the order to try them: a
  // permutation of the candidates. Empty for an empty context.
  virtual std::vector<int> order(const SelectionContext& context, std::mt19937_64& rng) const = 0;
  // The grasp to try first, or -1 for no candidates, in O(n) where possible. For every
  // policy but weighted_random it is order().front() for the same RNG state;
  // weighted_random draws one grasp directly (same distribution, different draw).
  virtual int choose(const SelectionContext& context, std::mt19937_64& rng) const;
  // Feedback after an attempt with `grasp` (database index); online policies learn.
  virtual void observe(int /*grasp*/, bool /*success*/) {}
  // The success probability of `grasp` that the policy has learned from what it observed,
  // where it holds one of its own (relearn after its first update: P-hat*); empty
  // otherwise. The pick planner's object order ranks by it where given, as it ranks a
  // learned database by its success_estimates.
  virtual std::optional<double> learned_success(int /*grasp*/) const { return std::nullopt; }
  // What the policy has learned of the success of the grasp it would try first among
  // the candidates (relearn after its first update: that grasp's P-hat*; guarded, the
  // baseline's choice unless a candidate is credibly better); empty where it holds no
  // estimate of its own, or for no candidates. Never above the highest learned_success
  // of the candidates, which the object order uses as the bound before filtering.
  virtual std::optional<double> learned_success_of_choice(const SelectionContext& /*context*/) const {
    return std::nullopt;
  }
};

// Per-grasp estimates a policy may use; empty vectors mean "not known".
struct GraspTimeEstimate {
  double planning_time_s = 0;
  double motion_time_s = 0;
};

struct SelectionPolicyOptions {
  // weighted_random
  double weight_decay = 0.5;          // w = decay^(priority - 1), in (0, 1]
  std::vector<double> level_weights;  // if set: weight of priority 1, 2, ...; last repeats
  // explore
  double explore_rate = 0.05;
  // thompson
  double prior_strength = 10;  // pseudo-attempts in the Beta prior
  double prior_high = 0.8;     // prior mean of priority 1 when no prior_success is stated
  double prior_low = 0.4;      // prior mean of the lowest priority level
  double guard_margin = -1;    // < 0: unguarded
  // thompson and relearn. 0: off; else in [0.5, 1): leave the baseline's first choice
  // only for a grasp that is better with a probability above this (normal approximation).
  double guard_confidence = 0;
  // The prior mean of a grasp whose prior is the priority mapping (no stated estimate or
  // prior_success) is its level's success so far, the mapping counting as prior_strength
  // pseudo-attempts of it: the online form of Eq. (3)'s level fallback (the paper's
  // pi_alpha), so one grasp's failures lower the hopes for the untried ones of its level.
  bool level_prior = false;
  // thompson and cycle_time: success estimates per grasp (e.g. P-hat* from learning);
  // when empty, stated priors or the priority mapping above are used.
  std::vector<double> success_estimates;
  // relearn: Eq. (3) over the attempts observed so far, after every this many (>= 1),
  // with these options (N_crit > 0, levels, fallback; an experiment sets them to its
  // step 3's; the fixed provenance date keeps an update off the clock).
  int relearn_every = 50;
  LearningOptions relearn{10, 0, Eq3Fallback::kLevel, "", "online", "-"};
  // cycle_time
  std::vector<GraspTimeEstimate> times;  // per grasp; empty: the defaults below
  double default_planning_time_s = 0.2;
  double default_motion_time_s = 3.0;
  double failure_penalty_s = 4.0;
  // highest_priority and explore: break priority ties at random instead of by index.
  bool random_ties = false;
};

// Per-grasp time estimates for "cycle_time" from a log: the mean planning time over a
// grasp's attempts, and the mean motion time over its attempts that moved (motion time
// > 0). Grasps without such attempts get the defaults. Attempts for grasp ids not in
// `db` are ignored (they may belong to other objects).
std::vector<GraspTimeEstimate> estimate_grasp_times(const ExperienceLog& log, const GraspDatabase& db,
                                                    const AttemptFilter& filter, double default_planning_time_s,
                                                    double default_motion_time_s);

// The names make_selection_policy accepts.
std::vector<std::string> selection_policy_names();

// Whether the named policy learns from observe(), so that its order depends on the
// attempts observed before ("thompson", "relearn"). Several threads that plan and report with one
// such policy see each other's attempts in the order they happen to report them; a run
// that must be reproduced orders them (the experiment's workers pick in rounds).
bool selection_policy_learns_online(const std::string& name);

// Throws InputError("--policy", ...) for an unknown name and InputError("policy", key,
// ...) for invalid options (non-positive weights, rates outside [0, 1], vectors of the
// wrong size).
std::unique_ptr<SelectionPolicy> make_selection_policy(const std::string& name, const GraspDatabase& db,
                                                       const SelectionPolicyOptions& options = {});

// The prior success probability a policy assumes for grasp i: success_estimates[i] if
// given, else the learner's success_estimate in the database (Eq. 3's P-hat*), else the
// stated prior_success, else the priority level mapped linearly from prior_high
// (priority 1) to prior_low (priority_levels).
double assumed_success(const GraspDatabase& db, size_t i, const SelectionPolicyOptions& options);

}  // namespace binpick
