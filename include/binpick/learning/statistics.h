// Benchmarking statistics of Ellekilde et al., Section V-A: each priority set's attempts
// are Bernoulli trials; P-hat = successes / trials (Eq. 1 over the set) is approximately
// normal with variance P-hat(1 - P-hat)/N, which gives the 95% intervals of Tables I and
// II; the two sets are compared with the two-proportion z-test of Eq. (4). The paper
// checked with an autocorrelation test that the outcomes are uncorrelated; here that is
// the lag-k sample autocorrelation and the Ljung-Box portmanteau statistic
//   Q = n (n + 2) sum_{k=1..h} r_k^2 / (n - k),  Q ~ chi-square(h) under independence
// (Ljung and Box, Biometrika 65(2), 1978), whose p-value needs the regularised upper
// incomplete gamma function Q(h/2, Q/2), computed here by its series and continued
// fraction (Numerical Recipes, 3rd ed., Section 6.2).
//
// Usage:
//   auto base = summarize_proportion(449, 234, "baseline");
//   auto upd = summarize_proportion(469, 298, "updated");
//   ZTest t = two_proportion_z_test(base, upd);   // t.z = -3.50498, t.p_value = 0.00023
#pragma once

#include <cstdint>
#include <random>
#include <string>
#include <utility>
#include <vector>

namespace binpick {

struct Interval {
  double lo = 0;
  double hi = 0;
};

struct ProportionSummary {
  std::string label;
  std::int64_t trials = 0;
  std::int64_t successes = 0;
  double p_hat = 0;
  Interval ci95_normal;  // the paper's: p_hat -/+ 1.96 sqrt(p_hat (1 - p_hat) / N)
  Interval ci95_wilson;  // Wilson score interval, better near 0 and 1 and for small N
};

// A ratio of sums, sum(y_i) / sum(x_i) over i.i.d. pairs (y_i, x_i) (e.g. successful
// picks per second of cycle time), with a 95% interval by the delta method:
// SE = sqrt(sum (y_i - R x_i)^2 / (n (n - 1))) / mean(x). Times `scale` (3600 for per
// hour). value 0 and an empty interval for fewer than two pairs or sum(x) = 0.
struct RatioEstimate {
  double value = 0;
  Interval ci95;
  std::int64_t n = 0;
};
RatioEstimate ratio_estimate(const std::vector<double>& y, const std::vector<double>& x, double scale = 1.0);

// Throws InputError(label, "", ...) for zero trials, negative counts or successes >
// trials.
ProportionSummary summarize_proportion(std::int64_t trials, std::int64_t successes, const std::string& label);

// Intervals at `confidence` (two-sided). The normal interval is clipped to [0, 1].
Interval normal_interval(std::int64_t trials, std::int64_t successes, double confidence = 0.95);
Interval wilson_interval(std::int64_t trials, std::int64_t successes, double confidence = 0.95);

// Standard normal CDF and its inverse (p in (0, 1)).
// The q-quantile (0 <= q <= 1) of `values` by linear interpolation between order
// statistics (Hyndman and Fan's definition 7, the default of R and NumPy); NaN when empty.
double percentile(std::vector<double> values, double q);

double normal_cdf(double z);
double normal_quantile(double p);

// Eq. (4): z = (P_a - P_b) / sqrt(P_c (1 - P_c) (1/N_a + 1/N_b)), P_c pooled over both.
// The null hypothesis is P_b <= P_a (b no better than a); `p_value` is the one-sided
// area left of z, as in the paper; `p_value_two_sided` is 2 min(Phi(z), 1 - Phi(z)).
// Throws InputError when the pooled proportion is 0 or 1 (z undefined).
struct ZTest {
  double z = 0;
  double p_value = 1;
  double p_value_two_sided = 1;
  double pooled = 0;
};
ZTest two_proportion_z_test(const ProportionSummary& a, const ProportionSummary& b);

// Eq. (4) with attempts that come in clusters (the attempts of one pick: planning
// failures and the executed grasp share the pick's scan and pile, so they are not
// independent). Each cluster is (attempts, successes). The per-attempt proportion
// p = sum y_i / sum n_i gets the cluster-robust (ratio-estimator) variance
//   V = k / (k - 1) * sum_i (y_i - p n_i)^2 / (sum_i n_i)^2     (k clusters),
// and z = (p_a - p_b) / sqrt(V_a + V_b); p_value is one-sided left of z as in Eq. (4).
// `se_a`, `se_b` are sqrt(V). Throws InputError with fewer than 2 clusters in a set or
// when both variances vanish.
struct ClusterCount {
  std::int64_t attempts = 0, successes = 0;
};
struct ClusteredZTest {
  double z = 0, p_value = 1, p_value_two_sided = 1;
  double p_a = 0, p_b = 0, se_a = 0, se_b = 0;
  // The binomial standard errors sqrt(p (1 - p) / N) beside them, for the design effect.
  double binomial_se_a = 0, binomial_se_b = 0;
};
ClusteredZTest clustered_z_test(const std::vector<ClusterCount>& a, const std::vector<ClusterCount>& b);

// A paired comparison of two sets on the same situations (common random numbers): per
// pair the outcome of a and of b. McNemar's test on the discordant pairs
// (only_a: a succeeded, b failed; only_b: the reverse), in the sign convention of
// Eq. (4): z = (only_a - only_b) / sqrt(only_a + only_b), p_value = Phi(z) one-sided (a
// small p says b beats a). z = 0, p = 0.5 without discordant pairs.
struct PairedTest {
  std::int64_t pairs = 0, both = 0, only_a = 0, only_b = 0, neither = 0;
  double p_a = 0, p_b = 0;  // success share of each over the pairs
  double z = 0, p_value = 0.5, p_value_two_sided = 1;
};
PairedTest mcnemar_test(const std::vector<std::pair<bool, bool>>& outcomes);

// r_1..r_max_lag of a 0/1 outcome sequence in time order. A constant sequence has no
// defined autocorrelation: its r_k are 0 (and Ljung-Box gives Q = 0, p = 1).
std::vector<double> autocorrelations(const std::vector<bool>& outcomes, int max_lag);

struct LjungBox {
  int lags = 0;
  double q = 0;
  double p_value = 1;  // P(chi-square(lags) >= q)
};
// Throws InputError when lags < 1 or lags >= outcomes.size().
LjungBox ljung_box(const std::vector<bool>& outcomes, int lags);

// Regularised lower and upper incomplete gamma functions P(a, x) and Q(a, x) = 1 - P,
// a > 0, x >= 0; and the chi-square CDF with k degrees of freedom, P(k/2, x/2).
double regularized_gamma_p(double a, double x);
double regularized_gamma_q(double a, double x);
double chi_square_cdf(double x, double dof);
double chi_square_sf(double x, double dof);  // 1 - CDF, accurate in the tail

// Do k groups (cells) share one success probability? Pearson's chi-square test of
// homogeneity of the 2 x k table (successes, failures per group):
//   X^2 = sum_i (s_i - n_i p)^2 / (n_i p (1 - p)),  p = sum s_i / sum n_i,
// chi-square with k - 1 degrees of freedom under H0 (groups without trials are left
// out). `min_expected` is the smallest expected count n_i p or n_i (1 - p): below 5 the
// chi-square approximation is rough.
struct HomogeneityTest {
  int groups = 0;  // groups with trials
  double chi2 = 0;
  int dof = 0;
  double p_value = 1;
  double min_expected = 0;
};
// `groups`: (trials, successes) per group.
HomogeneityTest homogeneity_test(const std::vector<std::pair<std::int64_t, std::int64_t>>& groups);
// Holm's step-down adjustment of several p-values (same order as given): reject H0_i
// at level alpha when adjusted[i] <= alpha, with the family-wise error rate <= alpha.
std::vector<double> holm_adjust(const std::vector<double>& p_values);

// Sample-size planning. Attempts needed in EACH of two sets to detect that set b's
// success probability p_b exceeds p_a with the one-sided test of Eq. (4) at level alpha
// with the given power (normal approximation, Fleiss, Statistical Methods for Rates and
// Proportions, 1981):
//   n = [z_{1-alpha} sqrt(2 pbar (1 - pbar)) + z_{power} sqrt(p_a q_a + p_b q_b)]^2 / (p_b - p_a)^2
// Throws InputError unless 0 < p_a < p_b < 1, 0 < alpha < 1/2 and alpha < power < 1.
std::int64_t attempts_to_detect(double p_a, double p_b, double alpha = 0.05, double power = 0.8);
// Power of that test with n_a and n_b attempts when the true probabilities are p_a, p_b.
double power_to_detect(double p_a, double p_b, std::int64_t n_a, std::int64_t n_b, double alpha = 0.05);
// Attempts needed so that the normal 95% (or `confidence`) interval of a single
// estimate near p has half-width at most half_width: n = z^2 p (1 - p) / h^2. This is
// what a grasp needs before Eq. (1) alone can be trusted, i.e. a sensible N_crit.
std::int64_t attempts_for_precision(double p, double half_width, double confidence = 0.95);

// Interleaved A/B runs (the paper's step 4): per pick, choose set b with probability
// p_b, else set a, from a seeded generator, so slow drifts in the cell hit both sets
// alike. Deterministic for a seed.
class InterleavedChooser {
 public:
  InterleavedChooser(std::string set_a, std::string set_b, std::uint64_t seed, double p_b = 0.5);
  // The priority set to use for the next pick.
  const std::string& next();
  std::int64_t picks_a() const { return picks_a_; }
  std::int64_t picks_b() const { return picks_b_; }

 private:
  std::string a_, b_;
  std::mt19937_64 rng_;
  double p_b_;
  std::int64_t picks_a_ = 0, picks_b_ = 0;
};

}  // namespace binpick
