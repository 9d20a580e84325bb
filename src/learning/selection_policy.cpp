#include "binpick/learning/selection_policy.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <mutex>
#include <unordered_map>

#include "binpick/core/error.h"
#include "binpick/learning/statistics.h"
#include "learning/random.h"

namespace binpick {
namespace {

using learning_random::uniform01;
using learning_random::uniform_open01;

void check_range(const SelectionContext& c, size_t grasps) {
  for (size_t i = 0; i < c.size; ++i) {
    const int g = c.candidates[i].grasp;
    if (g < 0 || static_cast<size_t>(g) >= grasps) {
      throw InputError("selection policy", "candidates[" + std::to_string(i) + "]",
                       "grasp index " + std::to_string(g) + " is not in the database (" + std::to_string(grasps) +
                           " grasps)");
    }
  }
}

// A candidate with the keys the sorts need; sorted copies keep the caller's data intact.
struct Keyed {
  double key;        // larger first
  int priority;
  std::uint64_t tie;  // smaller first
  int grasp;
};

// Larger key first, then the lower grasp index.
bool key_first(const Keyed& a, const Keyed& b) {
  if (a.key != b.key) return a.key > b.key;
  return a.grasp < b.grasp;
}

std::vector<int> grasps_of(const std::vector<Keyed>& k) {
  std::vector<int> out(k.size());
  for (size_t i = 0; i < k.size(); ++i) out[i] = k[i].grasp;
  return out;
}

// Best priority first; within a priority the higher `key` (the learned success
// estimate), then `tie` (the grasp index, or a random key).
void sort_by_priority(std::vector<Keyed>& k) {
  std::sort(k.begin(), k.end(), [](const Keyed& a, const Keyed& b) {
    if (a.priority != b.priority) return a.priority < b.priority;
    if (a.key != b.key) return a.key > b.key;
    if (a.tie != b.tie) return a.tie < b.tie;
    return a.grasp < b.grasp;
  });
}

// The within-level key of every grasp: its success_estimate, or -1 where the database
// has none (so a database without estimates keeps the index order).
std::vector<double> within_level_keys(const GraspDatabase& db) {
  std::vector<double> k(db.grasps.size(), -1.0);
  for (size_t i = 0; i < db.grasps.size(); ++i) k[i] = db.grasps[i].success_estimate.value_or(-1.0);
  return k;
}

std::vector<Keyed> keyed(const SelectionContext& c, const std::vector<double>& within, bool random_ties,
                         std::mt19937_64& rng) {
  std::vector<Keyed> k(c.size);
  for (size_t i = 0; i < c.size; ++i) {
    const SelectionCandidate& s = c.candidates[i];
    k[i] = {within[static_cast<size_t>(s.grasp)], s.priority, random_ties ? rng() : static_cast<std::uint64_t>(s.grasp),
            s.grasp};
  }
  return k;
}

// sort_by_priority's first candidate with the grasp index as the tie key, in O(n); the
// priority of a candidate is priority_of(candidate).
template <typename PriorityOf>
int first_by_priority(const SelectionContext& c, const std::vector<double>& within, PriorityOf priority_of) {
  int best = -1, best_priority = 0;
  double best_key = 0;
  for (size_t i = 0; i < c.size; ++i) {
    const SelectionCandidate& s = c.candidates[i];
    const int priority = priority_of(s);
    const double key = within[static_cast<size_t>(s.grasp)];
    const bool better = best < 0 || priority < best_priority ||
                        (priority == best_priority && (key > best_key || (key == best_key && s.grasp < best)));
    if (better) {
      best = s.grasp;
      best_priority = priority;
      best_key = key;
    }
  }
  return best;
}

class HighestPriority final : public SelectionPolicy {
 public:
  HighestPriority(const GraspDatabase& db, bool random_ties)
      : grasps_(db.grasps.size()), within_(within_level_keys(db)), random_ties_(random_ties) {
    for (const std::string& cls : pose_class_names()) {
      std::vector<double> keys = within_;
      bool any = false;
      for (size_t i = 0; i < db.grasps.size(); ++i) {
        const auto it = db.grasps[i].class_success_estimates.find(cls);
        if (it == db.grasps[i].class_success_estimates.end()) continue;
        keys[i] = it->second;
        any = true;
      }
      if (any) by_class_.emplace(cls, std::move(keys));
    }
  }
  const char* name() const override { return "highest_priority"; }
  std::vector<int> order(const SelectionContext& c, std::mt19937_64& rng) const override {
    check_range(c, grasps_);
    if (const std::vector<double>* keys = class_keys(c)) {
      // Per class: by the class's estimate, then priority, then the tie key.
      std::vector<Keyed> k = keyed(c, *keys, random_ties_, rng);
      std::sort(k.begin(), k.end(), [](const Keyed& a, const Keyed& b) {
        if (a.key != b.key) return a.key > b.key;
        if (a.priority != b.priority) return a.priority < b.priority;
        if (a.tie != b.tie) return a.tie < b.tie;
        return a.grasp < b.grasp;
      });
      return grasps_of(k);
    }
    std::vector<Keyed> k = keyed(c, within_, random_ties_, rng);
    sort_by_priority(k);
    return grasps_of(k);
  }
  int choose(const SelectionContext& c, std::mt19937_64& rng) const override {
    if (random_ties_ || class_keys(c) != nullptr) return SelectionPolicy::choose(c, rng);
    check_range(c, grasps_);
    return first_by_priority(c, within_, [](const SelectionCandidate& s) { return s.priority; });
  }

 private:
  const std::vector<double>* class_keys(const SelectionContext& c) const {
    if (by_class_.empty() || c.pose_class.empty()) return nullptr;
    const auto it = by_class_.find(c.pose_class);
    return it == by_class_.end() ? nullptr : &it->second;
  }

  size_t grasps_;
  std::vector<double> within_;
  std::map<std::string, std::vector<double>> by_class_;  // pose class -> key per grasp
  bool random_ties_;
};

class WeightedRandom final : public SelectionPolicy {
 public:
  WeightedRandom(size_t grasps, int levels, const SelectionPolicyOptions& o) : grasps_(grasps) {
    if (!o.level_weights.empty()) {
      for (size_t i = 0; i < o.level_weights.size(); ++i) {
        const double w = o.level_weights[i];
        if (!(w > 0.0) || !std::isfinite(w)) {
          throw InputError("policy", "level_weights[" + std::to_string(i) + "]",
                           "every weight must be finite and > 0 (Section IV-B.1: every grasp must have a "
                           "non-zero chance)");
        }
      }
      level_weights_ = o.level_weights;
    }
    if (!(o.weight_decay > 0.0 && o.weight_decay <= 1.0)) {
      throw InputError("policy", "weight_decay", "must be in (0, 1]");
    }
    decay_ = o.weight_decay;
    // The weights of the database's priority levels, computed once (pow is the
    // expensive part of a draw); other priorities are computed on demand.
    table_.resize(static_cast<size_t>(std::clamp(levels, 1, 4096)) + 1);
    for (size_t p = 1; p < table_.size(); ++p) table_[p] = compute_weight(static_cast<int>(p));
  }
  const char* name() const override { return "weighted_random"; }
  double weight(int priority) const {
    return priority >= 1 && static_cast<size_t>(priority) < table_.size() ? table_[static_cast<size_t>(priority)]
                                                                          : compute_weight(priority);
  }
  double compute_weight(int priority) const {
    if (!level_weights_.empty()) {
      const size_t i = static_cast<size_t>(std::max(priority, 1) - 1);
      return level_weights_[std::min(i, level_weights_.size() - 1)];
    }
    // Never 0: a huge priority number underflows the power, so clamp to the smallest
    // normal double; the grasp keeps a (tiny) chance.
    return std::max(std::pow(decay_, std::max(priority, 1) - 1), std::numeric_limits<double>::min());
  }
  std::vector<int> order(const SelectionContext& c, std::mt19937_64& rng) const override {
    check_range(c, grasps_);
    std::vector<Keyed> k(c.size);
    for (size_t i = 0; i < c.size; ++i) {
      const SelectionCandidate& s = c.candidates[i];
      // Efraimidis-Spirakis: key u^(1/w), compared as log(u)/w.
      k[i] = {std::log(uniform_open01(rng)) / weight(s.priority), s.priority, static_cast<std::uint64_t>(s.grasp),
              s.grasp};
    }
    std::sort(k.begin(), k.end(), key_first);
    return grasps_of(k);
  }
  // One weighted draw, O(n): the same distribution as order().front(), but not the same
  // draw for a given RNG state.
  int choose(const SelectionContext& c, std::mt19937_64& rng) const override {
    check_range(c, grasps_);
    if (c.size == 0) return -1;
    double total = 0;
    for (size_t i = 0; i < c.size; ++i) total += weight(c.candidates[i].priority);
    double x = uniform01(rng) * total;
    for (size_t i = 0; i + 1 < c.size; ++i) {
      x -= weight(c.candidates[i].priority);
      if (x < 0.0) return c.candidates[i].grasp;
    }
    return c.candidates[c.size - 1].grasp;
  }

 private:
  size_t grasps_;
  std::vector<double> level_weights_;
  std::vector<double> table_;
  double decay_ = 0.5;
};

class Explore final : public SelectionPolicy {
 public:
  Explore(const GraspDatabase& db, const SelectionPolicyOptions& o)
      : grasps_(db.grasps.size()), within_(within_level_keys(db)), random_ties_(o.random_ties) {
    if (!(o.explore_rate >= 0.0 && o.explore_rate <= 1.0)) {
      throw InputError("policy", "explore_rate", "must be in [0, 1]");
    }
    rate_ = o.explore_rate;
  }
  const char* name() const override { return "explore"; }
  std::vector<int> order(const SelectionContext& c, std::mt19937_64& rng) const override {
    check_range(c, grasps_);
    // Draw the coin and the pick unconditionally so the RNG advances the same way
    // whatever the candidates are.
    const bool explore = uniform01(rng) < rate_;
    const std::uint64_t pick = rng();
    std::vector<Keyed> k = keyed(c, within_, random_ties_, rng);
    sort_by_priority(k);
    if (explore && !k.empty()) {
      const int best = k.front().priority;
      const auto first_lower =
          std::find_if(k.begin(), k.end(), [best](const Keyed& x) { return x.priority > best; });
      const auto lower = static_cast<std::uint64_t>(k.end() - first_lower);
      if (lower > 0) {
        const auto chosen = first_lower + static_cast<std::ptrdiff_t>(pick % lower);
        std::rotate(k.begin(), chosen, chosen + 1);
      }
    }
    return grasps_of(k);
  }

 private:
  size_t grasps_;
  std::vector<double> within_;
  double rate_ = 0.05;
  bool random_ties_;
};

void check_estimates(const GraspDatabase& db, const SelectionPolicyOptions& o) {
  if (!o.success_estimates.empty()) {
    if (o.success_estimates.size() != db.grasps.size()) {
      throw InputError("policy", "success_estimates", "needs one value per grasp (" +
                                                          std::to_string(db.grasps.size()) + "), got " +
                                                          std::to_string(o.success_estimates.size()));
    }
    for (size_t i = 0; i < o.success_estimates.size(); ++i) {
      if (!(o.success_estimates[i] >= 0.0 && o.success_estimates[i] <= 1.0)) {
        throw InputError("policy", "success_estimates[" + std::to_string(i) + "]", "must be in [0, 1]");
      }
    }
  }
  if (!(o.prior_low >= 0.0 && o.prior_low <= o.prior_high && o.prior_high <= 1.0)) {
    throw InputError("policy", "prior_low, prior_high", "need 0 <= prior_low <= prior_high <= 1");
  }
}

// The confidence guards' order: the credible grasps `first` as given, then the baseline's
// order without them (a flag per database index, no quadratic search).
std::vector<int> first_then_baseline(std::vector<int> first, const std::vector<int>& baseline, size_t grasps) {
  std::vector<char> is_first(grasps, 0);
  for (int g : first) is_first[static_cast<size_t>(g)] = 1;
  for (int g : baseline) {
    if (!is_first[static_cast<size_t>(g)]) first.push_back(g);
  }
  return first;
}

// Whether guard_confidence is on; throws for a value outside 0 and [0.5, 1).
bool confidence_guarded(const SelectionPolicyOptions& o) {
  if (!(o.guard_confidence == 0.0 || (o.guard_confidence >= 0.5 && o.guard_confidence < 1.0))) {
    throw InputError("policy", "guard_confidence", "must be 0 (off) or in [0.5, 1)");
  }
  return o.guard_confidence > 0.0;
}

class Thompson final : public SelectionPolicy {
 public:
  Thompson(const GraspDatabase& db, const SelectionPolicyOptions& o) {
    check_estimates(db, o);
    if (!(o.prior_strength > 0.0) || !std::isfinite(o.prior_strength)) {
      throw InputError("policy", "prior_strength", "must be finite and > 0");
    }
    if (!std::isfinite(o.guard_margin)) throw InputError("policy", "guard_margin", "must be finite");
    guarded_ = o.guard_margin >= 0.0;
    margin_ = o.guard_margin;
    if (confidence_guarded(o)) {
      baseline_ = std::make_unique<HighestPriority>(db, false);
      z_ = normal_quantile(o.guard_confidence);
    }
    strength_ = o.prior_strength;
    const size_t n = db.grasps.size();
    prior_.resize(n);
    level_of_.assign(n, -1);
    wins_.assign(n, 0.0);
    losses_.assign(n, 0.0);
    for (size_t i = 0; i < n; ++i) {
      prior_[i] = assumed_success(db, i, o);
      // Only a grasp whose prior is the priority mapping follows its level; a stated
      // estimate or prior_success stays the grasp's own.
      const Grasp& g = db.grasps[i];
      const bool mapped = o.success_estimates.empty() && !g.success_estimate && !g.prior_success;
      if (o.level_prior && mapped) level_of_[i] = std::max(0, g.priority - 1);
    }
    int levels = 0;
    for (int l : level_of_) levels = std::max(levels, l + 1);
    level_wins_.assign(static_cast<size_t>(levels), 0.0);
    level_trials_.assign(static_cast<size_t>(levels), 0.0);
    level_version_.assign(static_cast<size_t>(levels), 0);
    built_version_.assign(n, -1);
    quantiles_.resize(n);
    for (size_t i = 0; i < n; ++i) rebuild(i);
  }
  const char* name() const override { return "thompson"; }
  std::vector<int> order(const SelectionContext& c, std::mt19937_64& rng) const override {
    check_range(c, prior_.size());
    if (baseline_) return confident_order(c, rng);
    std::vector<Keyed> k(c.size);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      sample(c, rng, [&](size_t i, double key) {
        k[i] = {key, c.candidates[i].priority, 0, c.candidates[i].grasp};
      });
    }
    std::sort(k.begin(), k.end(), key_first);
    return grasps_of(k);
  }
  // order().front() without the sort: the same draw.
  int choose(const SelectionContext& c, std::mt19937_64& rng) const override {
    check_range(c, prior_.size());
    if (baseline_) return confident_choice(c, rng);
    int best = -1;
    double best_key = 0;
    std::lock_guard<std::mutex> lock(mutex_);
    sample(c, rng, [&](size_t i, double key) {
      const int g = c.candidates[i].grasp;
      if (best < 0 || key > best_key || (key == best_key && g < best)) {
        best = g;
        best_key = key;
      }
    });
    return best;
  }
  void observe(int grasp, bool success) override {
    if (grasp < 0 || static_cast<size_t>(grasp) >= prior_.size()) {
      throw InputError("selection policy", "observe", "grasp index " + std::to_string(grasp) + " out of range");
    }
    std::lock_guard<std::mutex> lock(mutex_);
    const auto g = static_cast<size_t>(grasp);
    (success ? wins_ : losses_)[g] += 1.0;
    const int l = level_of_[g];
    if (l >= 0) {
      // The level's prior moved: its grasps are rebuilt when next drawn.
      level_wins_[static_cast<size_t>(l)] += success ? 1.0 : 0.0;
      level_trials_[static_cast<size_t>(l)] += 1.0;
      ++level_version_[static_cast<size_t>(l)];
    }
    rebuild(g);
  }

 private:
  // Confidence guard: the baseline's order (highest_priority on the same database),
  // except that the candidates better than the baseline's first choice b with posterior
  // probability above the confidence go first, drawn (and guarded) among themselves as
  // without the confidence guard. P(theta_g > theta_b) uses the normal approximation to
  // the two Beta posteriors: g is credible when mean_g - mean_b > z sqrt(var_g + var_b).
  // At confidence 0.5 (z = 0) a grasp must be strictly better on the mean: the greedy
  // policy with the baseline's order for ties.
  std::vector<int> confident_order(const SelectionContext& c, std::mt19937_64& rng) const {
    std::vector<int> order = baseline_->order(c, rng);  // fixed ties: draws nothing
    if (order.empty()) return order;
    std::vector<Keyed> k = credible_draws(c, order.front(), rng);
    if (k.empty()) return order;
    std::sort(k.begin(), k.end(), key_first);
    return first_then_baseline(grasps_of(k), order, prior_.size());
  }
  // confident_order().front() in O(n): the same draws.
  int confident_choice(const SelectionContext& c, std::mt19937_64& rng) const {
    const int b = baseline_->choose(c, rng);  // draws nothing
    if (b < 0) return b;
    const std::vector<Keyed> k = credible_draws(c, b, rng);
    if (k.empty()) return b;
    return std::min_element(k.begin(), k.end(), key_first)->grasp;
  }
  // The candidates credibly better than the baseline's first choice b, each with its key
  // (drawn, or its mean where the margin guard keeps it from the draw).
  std::vector<Keyed> credible_draws(const SelectionContext& c, int baseline_choice, std::mt19937_64& rng) const {
    std::vector<SelectionCandidate> credible;
    std::vector<Keyed> k;
    std::lock_guard<std::mutex> lock(mutex_);
    const auto b = static_cast<size_t>(baseline_choice);
    const double mean_b = mean(b), var_b = variance(b);
    for (size_t i = 0; i < c.size; ++i) {
      const auto g = static_cast<size_t>(c.candidates[i].grasp);
      if (g != b && mean(g) - mean_b > z_ * std::sqrt(var_b + variance(g))) credible.push_back(c.candidates[i]);
    }
    if (credible.empty()) return k;
    k.resize(credible.size());
    sample(SelectionContext(credible), rng,
           [&](size_t i, double key) { k[i] = {key, credible[i].priority, 0, credible[i].grasp}; });
    return k;
  }
  double variance(size_t g) const {
    const double n = a(g) + b(g);
    return a(g) * b(g) / (n * n * (n + 1.0));
  }
  std::unique_ptr<HighestPriority> baseline_;  // set with the confidence guard
  double z_ = 0;                                // its normal quantile
  // Calls out(i, key) for every candidate; a larger key goes first. Holds mutex_.
  template <class Out>
  void sample(const SelectionContext& c, std::mt19937_64& rng, Out&& out) const {
    double best_mean = -1.0;
    if (guarded_) {
      for (size_t i = 0; i < c.size; ++i) best_mean = std::max(best_mean, mean(static_cast<size_t>(c.candidates[i].grasp)));
    }
    for (size_t i = 0; i < c.size; ++i) {
      const auto g = static_cast<size_t>(c.candidates[i].grasp);
      // Guard: grasps whose posterior mean is more than the margin below the best are
      // ranked after all others (by their mean), so they are never tried first. They
      // take their uniform from the stream all the same (a draw takes one), so that the
      // stream does not depend on which are eligible; only the eligible need their
      // quantile table current.
      const bool eligible = !guarded_ || mean(g) >= best_mean - margin_;
      if (!eligible) {
        (void)learning_random::uniform01(rng);
        out(i, mean(g));
        continue;
      }
      refresh(g);
      out(i, 2.0 + quantiles_[g].draw(rng));
    }
  }
  // The prior mean of grasp g: its own, or (level prior) its level's success so far with
  // the mapped prior as prior_strength pseudo-attempts of it.
  double prior_mean(size_t g) const {
    const int l = level_of_[g];
    if (l < 0) return prior_[g];
    const auto L = static_cast<size_t>(l);
    return (level_wins_[L] + strength_ * prior_[g]) / (level_trials_[L] + strength_);
  }
  // Beta(1 + s m + wins, 1 + s (1 - m) + losses): a uniform prior plus s pseudo-attempts
  // at the prior mean m, so that neither parameter is ever 0.
  double a(size_t g) const { return 1.0 + strength_ * prior_mean(g) + wins_[g]; }
  double b(size_t g) const { return 1.0 + strength_ * (1.0 - prior_mean(g)) + losses_[g]; }
  double mean(size_t g) const { return a(g) / (a(g) + b(g)); }
  void rebuild(size_t g) const {
    quantiles_[g].build(a(g), b(g));
    const int l = level_of_[g];
    built_version_[g] = l < 0 ? 0 : level_version_[static_cast<size_t>(l)];
  }
  void refresh(size_t g) const {
    const int l = level_of_[g];
    if (l >= 0 && built_version_[g] != level_version_[static_cast<size_t>(l)]) rebuild(g);
  }
  mutable std::mutex mutex_;
  double strength_ = 10;
  std::vector<double> prior_;          // the grasp's stated or mapped prior mean
  std::vector<int> level_of_;          // level prior: the grasp's level (priority - 1); -1: its own prior
  std::vector<double> wins_, losses_;  // observed on the grasp
  std::vector<double> level_wins_, level_trials_;
  std::vector<std::int64_t> level_version_;
  mutable std::vector<std::int64_t> built_version_;                    // the level version quantiles_ was built at
  mutable std::vector<learning_random::BetaQuantiles> quantiles_;    // Beta(a, b), rebuilt when a or b moved
  bool guarded_ = false;
  double margin_ = 0;
};

// The paper's update in production: highest_priority on the database's priorities, and
// after every `relearn_every` observed attempts learn_priorities over the counts so far
// against the database (so the level fallback groups by the engineer's levels), whose
// ranking and P-hat* then order the candidates; with guard_confidence only the
// candidates credible() against the baseline's first choice go before it.
class Relearn final : public SelectionPolicy {
 public:
  Relearn(const GraspDatabase& db, const SelectionPolicyOptions& o)
      : db_(db), learning_(o.relearn), every_(o.relearn_every), trials_(db.grasps.size(), 0),
        successes_(db.grasps.size(), 0), within_(within_level_keys(db)), variance_(db.grasps.size(), 0.0) {
    if (every_ < 1) throw InputError("policy", "relearn_every", "must be >= 1");
    if (!(learning_.n_crit > 0.0) || !std::isfinite(learning_.n_crit)) {
      throw InputError("policy", "relearn.n_crit", "N_crit must be a number > 0");
    }
    if (learning_.levels < 0) throw InputError("policy", "relearn.levels", "must be >= 0");
    if (db.grasps.empty()) throw InputError("policy", "relearn", "the grasp database has no grasps");
    priority_.reserve(db.grasps.size());
    for (const Grasp& g : db.grasps) priority_.push_back(g.priority);
    if (confidence_guarded(o)) {
      baseline_ = std::make_unique<HighestPriority>(db, false);
      z_ = normal_quantile(o.guard_confidence);
    }
  }
  const char* name() const override { return "relearn"; }
  std::vector<int> order(const SelectionContext& c, std::mt19937_64& rng) const override {
    check_range(c, db_.grasps.size());
    std::vector<int> baseline;
    int b = -1;
    if (baseline_) {
      baseline = baseline_->order(c, rng);  // fixed ties: draws nothing
      if (baseline.empty()) return baseline;
      b = baseline.front();
    }
    const std::lock_guard<std::mutex> lock(mutex_);
    std::vector<Keyed> k;
    for (size_t i = 0; i < c.size; ++i) {
      const int g = c.candidates[i].grasp;
      if (b < 0 || credible(g, b)) k.push_back({within_[static_cast<size_t>(g)], priority_[static_cast<size_t>(g)],
                                                static_cast<std::uint64_t>(g), g});
    }
    sort_by_priority(k);
    if (b < 0) return grasps_of(k);
    return k.empty() ? baseline : first_then_baseline(grasps_of(k), baseline, db_.grasps.size());
  }
  int choose(const SelectionContext& c, std::mt19937_64& rng) const override {
    check_range(c, db_.grasps.size());
    const int b = baseline_ ? baseline_->choose(c, rng) : -1;  // draws nothing
    if (baseline_ && b < 0) return b;
    const std::lock_guard<std::mutex> lock(mutex_);
    return choice(c, b);
  }
  void observe(int grasp, bool success) override {
    if (grasp < 0 || static_cast<size_t>(grasp) >= db_.grasps.size()) {
      throw InputError("selection policy", "observe", "grasp index " + std::to_string(grasp) + " out of range");
    }
    const std::lock_guard<std::mutex> lock(mutex_);
    ++trials_[static_cast<size_t>(grasp)];
    successes_[static_cast<size_t>(grasp)] += success ? 1 : 0;
    if (++observed_ % every_ == 0) relearn();
  }
  std::optional<double> learned_success(int grasp) const override {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (!updated_ || grasp < 0 || static_cast<size_t>(grasp) >= within_.size()) return std::nullopt;
    return within_[static_cast<size_t>(grasp)];
  }
  std::optional<double> learned_success_of_choice(const SelectionContext& c) const override {
    check_range(c, db_.grasps.size());
    int b = -1;
    if (baseline_) {
      std::mt19937_64 unused;  // the baseline's choice draws nothing
      b = baseline_->choose(c, unused);
    }
    const std::lock_guard<std::mutex> lock(mutex_);
    if (!updated_ || c.size == 0) return std::nullopt;
    return within_[static_cast<size_t>(choice(c, b))];
  }

 private:
  // The grasp to try first among c (not empty), given the baseline's first choice b
  // (-1 without the guard); the caller holds the mutex.
  int choice(const SelectionContext& c, int b) const {
    const auto priority_of = [this](const SelectionCandidate& s) { return priority_[static_cast<size_t>(s.grasp)]; };
    if (b < 0) return first_by_priority(c, within_, priority_of);
    std::vector<SelectionCandidate> credible_ones;
    for (size_t i = 0; i < c.size; ++i) {
      if (credible(c.candidates[i].grasp, b)) credible_ones.push_back(c.candidates[i]);
    }
    return credible_ones.empty() ? b : first_by_priority(SelectionContext(credible_ones), within_, priority_of);
  }
  // With the confidence guard: whether g beats the baseline's first choice b with a
  // probability above the confidence on the last update's estimates (never before it):
  // P-hat*_g - P-hat*_b > z sqrt(v_g + v_b), v = P-hat* (1 - P-hat*) / max(N, N_crit), as
  // Eq. (3)'s P-hat* is a mean over at least N_crit attempts and pseudo-attempts.
  bool credible(int g, int b) const {
    if (!updated_ || g == b) return false;
    const auto gi = static_cast<size_t>(g), bi = static_cast<size_t>(b);
    return within_[gi] - within_[bi] > z_ * std::sqrt(variance_[gi] + variance_[bi]);
  }
  void relearn() {
    std::vector<GraspOutcomeCount> counts;
    for (size_t i = 0; i < trials_.size(); ++i) {
      if (trials_[i] > 0) counts.push_back({db_.grasps[i].id, trials_[i], successes_[i]});
    }
    const LearningResult r = learn_priorities(db_, counts, learning_);
    for (size_t i = 0; i < r.grasps.size(); ++i) {
      priority_[i] = r.grasps[i].priority_new;
      within_[i] = r.grasps[i].p_star;
      variance_[i] = within_[i] * (1.0 - within_[i]) / std::max(static_cast<double>(r.grasps[i].n), learning_.n_crit);
    }
    updated_ = true;
  }

  const GraspDatabase db_;
  const LearningOptions learning_;
  const std::int64_t every_;
  mutable std::mutex mutex_;
  std::int64_t observed_ = 0;
  bool updated_ = false;
  std::vector<std::int64_t> trials_, successes_;
  std::vector<int> priority_;     // in force: the database's, then the last update's
  std::vector<double> within_;    // the key within a priority: success_estimate, then P-hat*
  std::vector<double> variance_;  // of P-hat*, at the last update
  std::unique_ptr<HighestPriority> baseline_;  // with the confidence guard
  double z_ = 0;
};

class CycleTime final : public SelectionPolicy {
 public:
  CycleTime(const GraspDatabase& db, const SelectionPolicyOptions& o) {
    check_estimates(db, o);
    if (!o.times.empty() && o.times.size() != db.grasps.size()) {
      throw InputError("policy", "times", "needs one entry per grasp (" + std::to_string(db.grasps.size()) + ")");
    }
    auto check_time = [](double t, const std::string& key) {
      if (!(t >= 0.0) || !std::isfinite(t)) throw InputError("policy", key, "must be a finite time >= 0 s");
    };
    check_time(o.default_planning_time_s, "default_planning_time_s");
    check_time(o.default_motion_time_s, "default_motion_time_s");
    check_time(o.failure_penalty_s, "failure_penalty_s");
    rate_.resize(db.grasps.size());
    for (size_t i = 0; i < db.grasps.size(); ++i) {
      const double p = assumed_success(db, i, o);
      double tp = o.default_planning_time_s, tm = o.default_motion_time_s;
      if (!o.times.empty()) {
        tp = o.times[i].planning_time_s;
        tm = o.times[i].motion_time_s;
        check_time(tp, "times[" + std::to_string(i) + "].planning_time_s");
        check_time(tm, "times[" + std::to_string(i) + "].motion_time_s");
      }
      // Expected successful picks per second when this grasp is tried: a failure costs
      // the planning and motion time plus the penalty.
      const double t = tp + tm + (1.0 - p) * o.failure_penalty_s;
      rate_[i] = t > 0.0 ? p / t : (p > 0.0 ? std::numeric_limits<double>::max() : 0.0);
    }
  }
  const char* name() const override { return "cycle_time"; }
  std::vector<int> order(const SelectionContext& c, std::mt19937_64& /*rng*/) const override {
    check_range(c, rate_.size());
    std::vector<Keyed> k(c.size);
    for (size_t i = 0; i < c.size; ++i) {
      const SelectionCandidate& s = c.candidates[i];
      k[i] = {rate_[static_cast<size_t>(s.grasp)], s.priority, static_cast<std::uint64_t>(s.grasp), s.grasp};
    }
    std::sort(k.begin(), k.end(), [](const Keyed& a, const Keyed& b) {
      if (a.key != b.key) return a.key > b.key;
      if (a.priority != b.priority) return a.priority < b.priority;
      return a.grasp < b.grasp;
    });
    return grasps_of(k);
  }
  int choose(const SelectionContext& c, std::mt19937_64& /*rng*/) const override {
    check_range(c, rate_.size());
    int best = -1;
    for (size_t i = 0; i < c.size; ++i) {
      const SelectionCandidate& s = c.candidates[i];
      if (best < 0) {
        best = static_cast<int>(i);
        continue;
      }
      const SelectionCandidate& b = c.candidates[static_cast<size_t>(best)];
      const double rs = rate_[static_cast<size_t>(s.grasp)], rb = rate_[static_cast<size_t>(b.grasp)];
      if (rs > rb || (rs == rb && (s.priority < b.priority || (s.priority == b.priority && s.grasp < b.grasp)))) {
        best = static_cast<int>(i);
      }
    }
    return best < 0 ? -1 : c.candidates[static_cast<size_t>(best)].grasp;
  }

 private:
  std::vector<double> rate_;
};

}  // namespace

int SelectionPolicy::choose(const SelectionContext& context, std::mt19937_64& rng) const {
  const std::vector<int> o = order(context, rng);
  return o.empty() ? -1 : o.front();
}

double assumed_success(const GraspDatabase& db, size_t i, const SelectionPolicyOptions& o) {
  if (!o.success_estimates.empty()) return o.success_estimates[i];
  const Grasp& g = db.grasps[i];
  if (g.success_estimate) return *g.success_estimate;
  if (g.prior_success) return *g.prior_success;
  if (db.priority_levels <= 1) return o.prior_high;
  const double t = static_cast<double>(std::clamp(g.priority, 1, db.priority_levels) - 1) /
                   static_cast<double>(db.priority_levels - 1);
  return o.prior_high + t * (o.prior_low - o.prior_high);
}

std::vector<GraspTimeEstimate> estimate_grasp_times(const ExperienceLog& log, const GraspDatabase& db,
                                                    const AttemptFilter& filter, double default_planning_time_s,
                                                    double default_motion_time_s) {
  std::unordered_map<std::string, size_t> index;
  for (size_t i = 0; i < db.grasps.size(); ++i) index.emplace(db.grasps[i].id, i);
  struct Sums {
    double planning_s = 0, motion_s = 0;
    std::int64_t n = 0, moved = 0;
  };
  std::vector<Sums> sums(db.grasps.size());
  std::string key;
  log.for_each_outcome(filter, [&](const OutcomeRow& r) {
    key.assign(r.grasp_id);
    const auto it = index.find(key);
    if (it == index.end()) return;
    Sums& s = sums[it->second];
    s.planning_s += r.planning_time_ms / 1000.0;
    ++s.n;
    if (r.motion_time_s > 0.0) {
      s.motion_s += r.motion_time_s;
      ++s.moved;
    }
  });
  std::vector<GraspTimeEstimate> out(db.grasps.size());
  for (size_t i = 0; i < out.size(); ++i) {
    out[i].planning_time_s = sums[i].n > 0 ? sums[i].planning_s / static_cast<double>(sums[i].n) : default_planning_time_s;
    out[i].motion_time_s = sums[i].moved > 0 ? sums[i].motion_s / static_cast<double>(sums[i].moved) : default_motion_time_s;
  }
  return out;
}

std::vector<std::string> selection_policy_names() {
  return {"highest_priority", "weighted_random", "explore", "thompson", "relearn", "cycle_time"};
}

bool selection_policy_learns_online(const std::string& name) { return name == "thompson" || name == "relearn"; }

std::unique_ptr<SelectionPolicy> make_selection_policy(const std::string& name, const GraspDatabase& db,
                                                       const SelectionPolicyOptions& options) {
  if (name == "highest_priority") return std::make_unique<HighestPriority>(db, options.random_ties);
  if (name == "weighted_random") {
    return std::make_unique<WeightedRandom>(db.grasps.size(), db.priority_levels, options);
  }
  if (name == "explore") return std::make_unique<Explore>(db, options);
  if (name == "thompson") return std::make_unique<Thompson>(db, options);
  if (name == "relearn") return std::make_unique<Relearn>(db, options);
  if (name == "cycle_time") return std::make_unique<CycleTime>(db, options);
  std::string known;
  for (const std::string& n : selection_policy_names()) known += (known.empty() ? "" : ", ") + n;
  throw InputError("--policy", "", "unknown selection policy '" + name + "' (known: " + known + ")");
}

}  // namespace binpick
