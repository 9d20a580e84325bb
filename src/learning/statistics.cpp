#include "binpick/learning/statistics.h"

#include <algorithm>
#include <stdexcept>
#include <cmath>
#include <limits>

#include "binpick/core/error.h"
#include "learning/random.h"

namespace binpick {
namespace {

void check_counts(std::int64_t trials, std::int64_t successes, const std::string& label) {
  if (trials <= 0) throw InputError(label, "", "zero trials: no attempts to estimate a success probability from");
  if (successes < 0 || successes > trials) {
    throw InputError(label, "", "successes must be in [0, trials], got " + std::to_string(successes) + " of " +
                                    std::to_string(trials));
  }
}

void check_confidence(double confidence) {
  if (!(confidence > 0.0 && confidence < 1.0)) {
    throw InputError("confidence", "", "must be in (0, 1), got " + std::to_string(confidence));
  }
}

constexpr double kEpsilon = std::numeric_limits<double>::epsilon();
constexpr int kMaxIterations = 100000;

// P(a, x) by its series, for x < a + 1.
double gamma_p_series(double a, double x) {
  double term = 1.0 / a;
  double sum = term;
  for (int n = 1; n < kMaxIterations; ++n) {
    term *= x / (a + n);
    sum += term;
    if (std::abs(term) < std::abs(sum) * kEpsilon) break;
  }
  return sum * std::exp(-x + a * std::log(x) - std::lgamma(a));
}

// Q(a, x) by its continued fraction (modified Lentz), for x >= a + 1.
double gamma_q_fraction(double a, double x) {
  constexpr double tiny = std::numeric_limits<double>::min() / kEpsilon;
  double b = x + 1.0 - a;
  double c = 1.0 / tiny;
  double d = 1.0 / b;
  double h = d;
  for (int i = 1; i < kMaxIterations; ++i) {
    const double an = -i * (i - a);
    b += 2.0;
    d = an * d + b;
    if (std::abs(d) < tiny) d = tiny;
    c = b + an / c;
    if (std::abs(c) < tiny) c = tiny;
    d = 1.0 / d;
    const double delta = d * c;
    h *= delta;
    if (std::abs(delta - 1.0) < kEpsilon) break;
  }
  return std::exp(-x + a * std::log(x) - std::lgamma(a)) * h;
}

void check_gamma_args(double a, double x) {
  if (!(a > 0.0) || !(x >= 0.0) || !std::isfinite(a)) {
    throw InputError("incomplete gamma", "", "needs a > 0 and x >= 0");
  }
}

}  // namespace

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const double h = (static_cast<double>(v.size()) - 1.0) * std::clamp(q, 0.0, 1.0);
  const auto lo = static_cast<size_t>(std::floor(h));
  const size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (h - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

double normal_cdf(double z) { return 0.5 * std::erfc(-z / std::sqrt(2.0)); }

double normal_quantile(double p) {
  if (!(p > 0.0 && p < 1.0)) throw InputError("normal quantile", "", "probability must be in (0, 1)");
  // Bisection to the last bit, then nothing: normal_cdf is monotone and quantiles are
  // needed a handful of times per command, so simplicity beats a rational approximation.
  double lo = -40.0, hi = 40.0;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (mid == lo || mid == hi) break;
    (normal_cdf(mid) < p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

Interval normal_interval(std::int64_t trials, std::int64_t successes, double confidence) {
  check_counts(trials, successes, "normal interval");
  check_confidence(confidence);
  const double n = static_cast<double>(trials);
  const double p = static_cast<double>(successes) / n;
  const double z = normal_quantile(0.5 + 0.5 * confidence);
  const double half = z * std::sqrt(p * (1.0 - p) / n);
  return {std::max(0.0, p - half), std::min(1.0, p + half)};
}

Interval wilson_interval(std::int64_t trials, std::int64_t successes, double confidence) {
  check_counts(trials, successes, "Wilson interval");
  check_confidence(confidence);
  const double n = static_cast<double>(trials);
  const double p = static_cast<double>(successes) / n;
  const double z = normal_quantile(0.5 + 0.5 * confidence);
  const double z2 = z * z;
  const double denom = 1.0 + z2 / n;
  const double center = (p + z2 / (2.0 * n)) / denom;
  const double half = z * std::sqrt(p * (1.0 - p) / n + z2 / (4.0 * n * n)) / denom;
  return {std::max(0.0, center - half), std::min(1.0, center + half)};
}

RatioEstimate ratio_estimate(const std::vector<double>& y, const std::vector<double>& x, double scale) {
  RatioEstimate r;
  const size_t n = std::min(y.size(), x.size());
  r.n = static_cast<std::int64_t>(n);
  double sy = 0, sx = 0;
  for (size_t i = 0; i < n; ++i) {
    sy += y[i];
    sx += x[i];
  }
  if (n < 2 || !(sx > 0)) return r;
  const double ratio = sy / sx;
  double ss = 0;
  for (size_t i = 0; i < n; ++i) ss += (y[i] - ratio * x[i]) * (y[i] - ratio * x[i]);
  const double se = std::sqrt(ss / (static_cast<double>(n) * static_cast<double>(n - 1))) / (sx / static_cast<double>(n));
  r.value = scale * ratio;
  r.ci95 = {scale * (ratio - 1.959963984540054 * se), scale * (ratio + 1.959963984540054 * se)};
  return r;
}

ProportionSummary summarize_proportion(std::int64_t trials, std::int64_t successes, const std::string& label) {
  check_counts(trials, successes, label);
  ProportionSummary s;
  s.label = label;
  s.trials = trials;
  s.successes = successes;
  s.p_hat = static_cast<double>(successes) / static_cast<double>(trials);
  s.ci95_normal = normal_interval(trials, successes, 0.95);
  s.ci95_wilson = wilson_interval(trials, successes, 0.95);
  return s;
}

ZTest two_proportion_z_test(const ProportionSummary& a, const ProportionSummary& b) {
  check_counts(a.trials, a.successes, a.label);
  check_counts(b.trials, b.successes, b.label);
  const double na = static_cast<double>(a.trials), nb = static_cast<double>(b.trials);
  const double pa = static_cast<double>(a.successes) / na, pb = static_cast<double>(b.successes) / nb;
  ZTest t;
  t.pooled = static_cast<double>(a.successes + b.successes) / (na + nb);
  const double var = t.pooled * (1.0 - t.pooled) * (1.0 / na + 1.0 / nb);
  if (!(var > 0.0)) {
    throw InputError(a.label + " vs " + b.label, "",
                     "every attempt in both sets has the same outcome; the z-test of Eq. (4) is undefined");
  }
  // Eq. (4)
  t.z = (pa - pb) / std::sqrt(var);
  t.p_value = normal_cdf(t.z);
  t.p_value_two_sided = 2.0 * std::min(normal_cdf(t.z), normal_cdf(-t.z));
  return t;
}

ClusteredZTest clustered_z_test(const std::vector<ClusterCount>& a, const std::vector<ClusterCount>& b) {
  struct Arm {
    double p = 0, var = 0, binomial_var = 0;
  };
  auto arm = [](const std::vector<ClusterCount>& c, const char* name) {
    if (c.size() < 2) throw InputError("clustered z-test", name, "needs at least 2 clusters");
    double n = 0, y = 0;
    for (const ClusterCount& k : c) {
      if (k.attempts < 0 || k.successes < 0 || k.successes > k.attempts) {
        throw InputError("clustered z-test", name, "inconsistent cluster counts");
      }
      n += static_cast<double>(k.attempts);
      y += static_cast<double>(k.successes);
    }
    if (!(n > 0)) throw InputError("clustered z-test", name, "no attempts");
    Arm r;
    r.p = y / n;
    double ss = 0;
    for (const ClusterCount& k : c) {
      const double e = static_cast<double>(k.successes) - r.p * static_cast<double>(k.attempts);
      ss += e * e;
    }
    const double kc = static_cast<double>(c.size());
    r.var = kc / (kc - 1.0) * ss / (n * n);
    r.binomial_var = r.p * (1.0 - r.p) / n;
    return r;
  };
  const Arm x = arm(a, "a"), y = arm(b, "b");
  const double var = x.var + y.var;
  if (!(var > 0.0)) throw InputError("clustered z-test", "", "both sets have zero variance; z is undefined");
  ClusteredZTest t;
  t.p_a = x.p;
  t.p_b = y.p;
  t.se_a = std::sqrt(x.var);
  t.se_b = std::sqrt(y.var);
  t.binomial_se_a = std::sqrt(x.binomial_var);
  t.binomial_se_b = std::sqrt(y.binomial_var);
  t.z = (x.p - y.p) / std::sqrt(var);
  t.p_value = normal_cdf(t.z);
  t.p_value_two_sided = 2.0 * std::min(normal_cdf(t.z), normal_cdf(-t.z));
  return t;
}

PairedTest mcnemar_test(const std::vector<std::pair<bool, bool>>& outcomes) {
  PairedTest t;
  for (const auto& [a, b] : outcomes) {
    ++t.pairs;
    if (a && b) ++t.both;
    else if (a) ++t.only_a;
    else if (b) ++t.only_b;
    else ++t.neither;
  }
  if (t.pairs > 0) {
    t.p_a = static_cast<double>(t.both + t.only_a) / static_cast<double>(t.pairs);
    t.p_b = static_cast<double>(t.both + t.only_b) / static_cast<double>(t.pairs);
  }
  const std::int64_t discordant = t.only_a + t.only_b;
  if (discordant > 0) {
    t.z = static_cast<double>(t.only_a - t.only_b) / std::sqrt(static_cast<double>(discordant));
    t.p_value = normal_cdf(t.z);
    t.p_value_two_sided = 2.0 * std::min(normal_cdf(t.z), normal_cdf(-t.z));
  }
  return t;
}

std::vector<double> autocorrelations(const std::vector<bool>& outcomes, int max_lag) {
  const size_t n = outcomes.size();
  std::vector<double> r(static_cast<size_t>(std::max(0, max_lag)), 0.0);
  if (n == 0) return r;
  double mean = 0;
  for (bool o : outcomes) mean += o ? 1.0 : 0.0;
  mean /= static_cast<double>(n);
  std::vector<double> d(n);
  double denom = 0;
  for (size_t t = 0; t < n; ++t) {
    d[t] = (outcomes[t] ? 1.0 : 0.0) - mean;
    denom += d[t] * d[t];
  }
  if (denom == 0.0) return r;
  for (int k = 1; k <= max_lag; ++k) {
    if (static_cast<size_t>(k) >= n) break;
    double num = 0;
    for (size_t t = 0; t + static_cast<size_t>(k) < n; ++t) num += d[t] * d[t + static_cast<size_t>(k)];
    r[static_cast<size_t>(k - 1)] = num / denom;
  }
  return r;
}

LjungBox ljung_box(const std::vector<bool>& outcomes, int lags) {
  const auto n = static_cast<double>(outcomes.size());
  if (lags < 1 || static_cast<size_t>(lags) >= outcomes.size()) {
    throw InputError("Ljung-Box test", "", "needs 1 <= lags < number of outcomes (" + std::to_string(lags) +
                                               " lags, " + std::to_string(outcomes.size()) + " outcomes)");
  }
  const std::vector<double> r = autocorrelations(outcomes, lags);
  LjungBox lb;
  lb.lags = lags;
  for (int k = 1; k <= lags; ++k) lb.q += r[static_cast<size_t>(k - 1)] * r[static_cast<size_t>(k - 1)] / (n - k);
  lb.q *= n * (n + 2.0);
  lb.p_value = chi_square_sf(lb.q, lags);
  return lb;
}

double regularized_gamma_p(double a, double x) {
  check_gamma_args(a, x);
  if (x == 0.0) return 0.0;
  if (std::isinf(x)) return 1.0;
  return x < a + 1.0 ? gamma_p_series(a, x) : 1.0 - gamma_q_fraction(a, x);
}

double regularized_gamma_q(double a, double x) {
  check_gamma_args(a, x);
  if (x == 0.0) return 1.0;
  if (std::isinf(x)) return 0.0;
  return x < a + 1.0 ? 1.0 - gamma_p_series(a, x) : gamma_q_fraction(a, x);
}

double chi_square_cdf(double x, double dof) { return regularized_gamma_p(0.5 * dof, 0.5 * std::max(0.0, x)); }
double chi_square_sf(double x, double dof) { return regularized_gamma_q(0.5 * dof, 0.5 * std::max(0.0, x)); }

HomogeneityTest homogeneity_test(const std::vector<std::pair<std::int64_t, std::int64_t>>& groups) {
  HomogeneityTest t;
  std::int64_t n = 0, s = 0;
  for (const auto& [trials, successes] : groups) {
    if (trials < 0 || successes < 0 || successes > trials) {
      throw std::invalid_argument("homogeneity_test: need 0 <= successes <= trials");
    }
    if (trials == 0) continue;
    ++t.groups;
    n += trials;
    s += successes;
  }
  if (t.groups < 2) return t;
  t.dof = t.groups - 1;
  const double p = static_cast<double>(s) / static_cast<double>(n);
  t.min_expected = std::numeric_limits<double>::infinity();
  for (const auto& [trials, successes] : groups) {
    if (trials == 0) continue;
    const double e = static_cast<double>(trials) * p;
    t.min_expected = std::min({t.min_expected, e, static_cast<double>(trials) - e});
    if (p > 0 && p < 1) t.chi2 += (static_cast<double>(successes) - e) * (static_cast<double>(successes) - e) / (e * (1 - p));
  }
  t.p_value = (p > 0 && p < 1) ? chi_square_sf(t.chi2, t.dof) : 1.0;
  return t;
}

std::vector<double> holm_adjust(const std::vector<double>& p_values) {
  const size_t m = p_values.size();
  std::vector<size_t> order(m);
  for (size_t i = 0; i < m; ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return p_values[a] < p_values[b]; });
  std::vector<double> adjusted(m);
  double running = 0;
  for (size_t k = 0; k < m; ++k) {
    running = std::max(running, std::min(1.0, static_cast<double>(m - k) * p_values[order[k]]));
    adjusted[order[k]] = running;
  }
  return adjusted;
}

namespace {
void check_planning(double p_a, double p_b, double alpha) {
  if (!(p_a > 0.0 && p_a < p_b && p_b < 1.0)) {
    throw InputError("sample size", "", "needs 0 < p_a < p_b < 1 (the improvement to detect)");
  }
  if (!(alpha > 0.0 && alpha < 0.5)) throw InputError("sample size", "alpha", "must be in (0, 0.5)");
}
}  // namespace

std::int64_t attempts_to_detect(double p_a, double p_b, double alpha, double power) {
  check_planning(p_a, p_b, alpha);
  if (!(power > alpha && power < 1.0)) throw InputError("sample size", "power", "must be in (alpha, 1)");
  const double z_alpha = normal_quantile(1.0 - alpha);
  const double z_beta = normal_quantile(power);
  const double pbar = 0.5 * (p_a + p_b);
  const double root =
      z_alpha * std::sqrt(2.0 * pbar * (1.0 - pbar)) + z_beta * std::sqrt(p_a * (1.0 - p_a) + p_b * (1.0 - p_b));
  const double n = root * root / ((p_b - p_a) * (p_b - p_a));
  return static_cast<std::int64_t>(std::ceil(n - 1e-9));
}

double power_to_detect(double p_a, double p_b, std::int64_t n_a, std::int64_t n_b, double alpha) {
  check_planning(p_a, p_b, alpha);
  if (n_a <= 0 || n_b <= 0) throw InputError("power", "", "needs at least one attempt per set");
  const double na = static_cast<double>(n_a), nb = static_cast<double>(n_b);
  const double pbar = (na * p_a + nb * p_b) / (na + nb);
  const double null_sd = std::sqrt(pbar * (1.0 - pbar) * (1.0 / na + 1.0 / nb));
  const double alt_sd = std::sqrt(p_a * (1.0 - p_a) / na + p_b * (1.0 - p_b) / nb);
  return normal_cdf(((p_b - p_a) - normal_quantile(1.0 - alpha) * null_sd) / alt_sd);
}

std::int64_t attempts_for_precision(double p, double half_width, double confidence) {
  if (!(p >= 0.0 && p <= 1.0)) throw InputError("precision", "p", "must be in [0, 1]");
  if (!(half_width > 0.0 && half_width < 1.0)) throw InputError("precision", "half_width", "must be in (0, 1)");
  check_confidence(confidence);
  const double z = normal_quantile(0.5 + 0.5 * confidence);
  // p(1 - p) at its worst (p = 0.5) when p is at an end: an estimate of 0 or 1 says
  // nothing about how wide the interval will be.
  const double var = (p == 0.0 || p == 1.0) ? 0.25 : p * (1.0 - p);
  return static_cast<std::int64_t>(std::ceil(z * z * var / (half_width * half_width) - 1e-9));
}

InterleavedChooser::InterleavedChooser(std::string set_a, std::string set_b, std::uint64_t seed, double p_b)
    : a_(std::move(set_a)), b_(std::move(set_b)), rng_(seed), p_b_(p_b) {
  if (!(p_b > 0.0 && p_b < 1.0)) throw InputError("interleaved A/B", "p_b", "must be in (0, 1)");
}

const std::string& InterleavedChooser::next() {
  if (learning_random::uniform01(rng_) < p_b_) {
    ++picks_b_;
    return b_;
  }
  ++picks_a_;
  return a_;
}

}  // namespace binpick
