#include "binpick/learning/statistics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "binpick/core/error.h"

namespace binpick {
namespace {

// Section V-B and V-C, Tables I and II: the paper prints z to 5 decimals and p to 5
// decimals; both are reproduced to the last printed digit.
TEST(PaperTables, TableIZTest) {
  const auto base = summarize_proportion(449, 234, "baseline");
  const auto upd = summarize_proportion(469, 298, "updated");
  const ZTest t = two_proportion_z_test(base, upd);
  EXPECT_NEAR(t.z, -3.50498, 5e-6);
  EXPECT_NEAR(t.p_value, 0.00023, 5e-6);
  EXPECT_NEAR(t.pooled, 532.0 / 918.0, 1e-15);
}

TEST(PaperTables, TableIIZTest) {
  const auto base = summarize_proportion(1137, 896, "baseline");
  const auto upd = summarize_proportion(1119, 937, "updated");
  const ZTest t = two_proportion_z_test(base, upd);
  EXPECT_NEAR(t.z, -3.00056, 5e-6);
  EXPECT_NEAR(t.p_value, 0.00135, 5e-6);
}

// P-hat and the normal-approximation intervals of the tables, to their 3 printed
// decimals. One bound does not match: Table I prints the baseline interval as
// [0.478; 0.567], but 0.521 -/+ 1.96 sqrt(0.521 * 0.479 / 449) is [0.475; 0.567]
// (the printed interval is not even symmetric about 0.521; a typo in the paper).
TEST(PaperTables, IntervalsToThreeDecimals) {
  struct Row {
    int n, k;
    double p, lo, hi;
  };
  const Row rows[] = {{449, 234, 0.521, 0.475 /* paper: 0.478 */, 0.567},
                      {469, 298, 0.635, 0.592, 0.679},
                      {1137, 896, 0.788, 0.764, 0.812},
                      {1119, 937, 0.837, 0.816, 0.859}};
  for (const Row& r : rows) {
    const auto s = summarize_proportion(r.n, r.k, "set");
    EXPECT_NEAR(s.p_hat, r.p, 5e-4) << r.n;
    EXPECT_NEAR(s.ci95_normal.lo, r.lo, 5e-4) << r.n;
    EXPECT_NEAR(s.ci95_normal.hi, r.hi, 5e-4) << r.n;
    // Wilson is close to the normal interval at these sizes, but not equal.
    EXPECT_NEAR(s.ci95_wilson.lo, r.lo, 3e-3) << r.n;
    EXPECT_NE(s.ci95_wilson.lo, s.ci95_normal.lo);
  }
  const auto paper_typo = summarize_proportion(449, 234, "baseline");
  EXPECT_GT(std::abs(paper_typo.ci95_normal.lo - 0.478), 2e-3);
}

TEST(Proportion, WilsonStaysInsideUnitIntervalAndCoversExtremes) {
  const Interval all = wilson_interval(10, 10);
  EXPECT_LE(all.hi, 1.0);
  EXPECT_LT(all.lo, 1.0);
  EXPECT_GT(all.lo, 0.65);  // 10/10 is evidence, but not certainty
  const Interval none = wilson_interval(10, 0);
  EXPECT_EQ(none.lo, 0.0);
  EXPECT_GT(none.hi, 0.2);
  // The normal interval collapses at the extremes; that is why Wilson is offered.
  const Interval normal = normal_interval(10, 10);
  EXPECT_EQ(normal.lo, 1.0);
}

TEST(Proportion, WilsonCoverageByMonteCarlo) {
  std::mt19937_64 rng(7);
  const double p = 0.8;
  const int n = 60, runs = 4000;
  int covered = 0;
  for (int r = 0; r < runs; ++r) {
    int k = 0;
    for (int i = 0; i < n; ++i) k += (rng() >> 11) * 0x1.0p-53 < p ? 1 : 0;
    const Interval w = wilson_interval(n, k);
    covered += (w.lo <= p && p <= w.hi) ? 1 : 0;
  }
  const double coverage = static_cast<double>(covered) / runs;
  EXPECT_GT(coverage, 0.93);
  EXPECT_LT(coverage, 0.975);
}

TEST(Proportion, BadCountsAreInputErrors) {
  EXPECT_THROW(summarize_proportion(0, 0, "empty set"), InputError);
  EXPECT_THROW(summarize_proportion(5, 6, "x"), InputError);
  EXPECT_THROW(summarize_proportion(5, -1, "x"), InputError);
  try {
    summarize_proportion(0, 0, "priority set 'updated-1'");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("priority set 'updated-1'"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("zero trials"), std::string::npos);
  }
  // All successes in both sets: the pooled variance of Eq. (4) is 0.
  EXPECT_THROW(two_proportion_z_test(summarize_proportion(5, 5, "a"), summarize_proportion(7, 7, "b")), InputError);
}

TEST(Normal, CdfAndQuantile) {
  EXPECT_NEAR(normal_cdf(0.0), 0.5, 1e-16);
  EXPECT_NEAR(normal_cdf(1.959963984540054), 0.975, 1e-15);
  EXPECT_NEAR(normal_quantile(0.975), 1.959963984540054, 1e-12);
  EXPECT_NEAR(normal_quantile(0.95), 1.6448536269514722, 1e-12);
  EXPECT_NEAR(normal_quantile(1e-10), -6.361340902404056, 1e-9);
  for (double p : {0.001, 0.2, 0.5, 0.7, 0.999}) EXPECT_NEAR(normal_cdf(normal_quantile(p)), p, 1e-14);
  EXPECT_THROW(normal_quantile(0.0), InputError);
  EXPECT_THROW(normal_quantile(1.0), InputError);
}

// Oracles for the incomplete gamma function: closed forms for integer a,
// Q(n, x) = e^-x sum_{k<n} x^k / k!, and for half-integer a via Q(1/2, x) = erfc(sqrt x)
// and Q(a + 1, x) = Q(a, x) + x^a e^-x / Gamma(a + 1).
TEST(IncompleteGamma, MatchesClosedFormsForIntegerA) {
  for (int n = 1; n <= 30; ++n) {
    for (double x : {0.01, 0.5, 1.0, 2.5, 7.0, 15.0, 30.0, 60.0}) {
      double sum = 0, term = 1;
      for (int k = 0; k < n; ++k) {
        if (k > 0) term *= x / k;
        sum += term;
      }
      const double q = std::exp(-x) * sum;
      EXPECT_NEAR(regularized_gamma_q(n, x), q, 1e-13 + 1e-12 * q) << "a=" << n << " x=" << x;
      EXPECT_NEAR(regularized_gamma_p(n, x) + regularized_gamma_q(n, x), 1.0, 1e-14);
    }
  }
}

TEST(IncompleteGamma, MatchesClosedFormsForHalfIntegerA) {
  for (double x : {0.02, 0.3, 1.0, 3.0, 9.0, 25.0}) {
    double q = std::erfc(std::sqrt(x));
    for (double a = 0.5; a < 20.0; a += 1.0) {
      EXPECT_NEAR(regularized_gamma_q(a, x), q, 1e-13 + 1e-11 * q) << "a=" << a << " x=" << x;
      q += std::exp(a * std::log(x) - x - std::lgamma(a + 1.0));
    }
  }
}

TEST(IncompleteGamma, ChiSquareCriticalValues) {
  // Published 95% and 99% quantiles of chi-square.
  EXPECT_NEAR(chi_square_cdf(3.841458820694124, 1), 0.95, 1e-12);
  EXPECT_NEAR(chi_square_cdf(5.991464547107979, 2), 0.95, 1e-12);
  EXPECT_NEAR(chi_square_cdf(18.307038053275146, 10), 0.95, 1e-12);
  EXPECT_NEAR(chi_square_cdf(23.209251158954356, 10), 0.99, 1e-12);
  EXPECT_NEAR(chi_square_cdf(124.34211340400407, 100), 0.95, 1e-11);
  // Two degrees of freedom: 1 - CDF = e^(-x/2), also far in the tail.
  EXPECT_NEAR(chi_square_sf(80.0, 2) / std::exp(-40.0), 1.0, 1e-12);
  EXPECT_EQ(chi_square_cdf(0.0, 3), 0.0);
  EXPECT_THROW(regularized_gamma_p(0.0, 1.0), InputError);
  EXPECT_THROW(regularized_gamma_p(1.0, -1.0), InputError);
}

std::vector<bool> bernoulli(std::mt19937_64& rng, size_t n, double p) {
  std::vector<bool> v(n);
  for (size_t i = 0; i < n; ++i) v[i] = (rng() >> 11) * 0x1.0p-53 < p;
  return v;
}

TEST(Autocorrelation, HandComputedExample) {
  // x = 1 1 0 1 0 0 1 1, mean 5/8; deviations d; r_1 = sum d_t d_(t+1) / sum d_t^2.
  const std::vector<bool> x = {true, true, false, true, false, false, true, true};
  const double m = 5.0 / 8.0;
  std::vector<double> d;
  for (bool b : x) d.push_back((b ? 1.0 : 0.0) - m);
  double den = 0, num1 = 0, num2 = 0;
  for (size_t t = 0; t < d.size(); ++t) den += d[t] * d[t];
  for (size_t t = 0; t + 1 < d.size(); ++t) num1 += d[t] * d[t + 1];
  for (size_t t = 0; t + 2 < d.size(); ++t) num2 += d[t] * d[t + 2];
  const auto r = autocorrelations(x, 2);
  ASSERT_EQ(r.size(), 2u);
  EXPECT_NEAR(r[0], num1 / den, 1e-15);
  EXPECT_NEAR(r[1], num2 / den, 1e-15);
  const LjungBox lb = ljung_box(x, 2);
  const double q = 8.0 * 10.0 * (r[0] * r[0] / 7.0 + r[1] * r[1] / 6.0);
  EXPECT_NEAR(lb.q, q, 1e-13);
  EXPECT_NEAR(lb.p_value, std::exp(-q / 2.0), 1e-13);  // chi-square(2) tail
}

TEST(Autocorrelation, AlternatingSequenceIsDetected) {
  std::vector<bool> x(200);
  for (size_t i = 0; i < x.size(); ++i) x[i] = i % 2 == 0;
  const auto r = autocorrelations(x, 2);
  EXPECT_LT(r[0], -0.98);
  EXPECT_GT(r[1], 0.97);
  EXPECT_LT(ljung_box(x, 5).p_value, 1e-10);
}

TEST(Autocorrelation, PersistentOutcomesAreDetected) {
  // A two-state Markov chain that keeps its last outcome with probability 0.8:
  // outcomes come in runs (e.g. a bin packed badly for a while).
  std::mt19937_64 rng(3);
  std::vector<bool> x(500);
  bool state = true;
  for (auto&& v : x) {
    if ((rng() >> 11) * 0x1.0p-53 > 0.8) state = !state;
    v = state;
  }
  EXPECT_GT(autocorrelations(x, 1)[0], 0.4);
  EXPECT_LT(ljung_box(x, 10).p_value, 1e-6);
}

TEST(Autocorrelation, IndependentOutcomesPassAtTheNominalRate) {
  std::mt19937_64 rng(11);
  int rejected = 0;
  const int runs = 400;
  for (int i = 0; i < runs; ++i) rejected += ljung_box(bernoulli(rng, 400, 0.6), 10).p_value < 0.05 ? 1 : 0;
  const double rate = static_cast<double>(rejected) / runs;
  EXPECT_GT(rate, 0.01);
  EXPECT_LT(rate, 0.10);
}

TEST(Autocorrelation, DegenerateInputs) {
  const std::vector<bool> constant(50, true);
  EXPECT_EQ(autocorrelations(constant, 3), std::vector<double>(3, 0.0));
  EXPECT_EQ(ljung_box(constant, 3).p_value, 1.0);
  EXPECT_THROW(ljung_box(std::vector<bool>(5, true), 5), InputError);
  EXPECT_THROW(ljung_box(std::vector<bool>(5, true), 0), InputError);
}

TEST(SampleSize, TextbookValueAndPower) {
  // p 0.5 -> 0.6, one-sided alpha 0.05, power 0.8: Fleiss' formula gives 304.9 -> 305.
  EXPECT_EQ(attempts_to_detect(0.5, 0.6, 0.05, 0.8), 305);
  EXPECT_NEAR(power_to_detect(0.5, 0.6, 305, 305, 0.05), 0.8, 0.01);
  // Larger effects need fewer attempts; more power needs more.
  EXPECT_LT(attempts_to_detect(0.5, 0.7), attempts_to_detect(0.5, 0.6));
  EXPECT_GT(attempts_to_detect(0.5, 0.6, 0.05, 0.9), attempts_to_detect(0.5, 0.6, 0.05, 0.8));
  // Platform 2's improvement (0.788 -> 0.837) needs far more than platform 1's.
  EXPECT_GT(attempts_to_detect(0.788, 0.837), 3 * attempts_to_detect(0.521, 0.635));
  EXPECT_THROW(attempts_to_detect(0.6, 0.5), InputError);
  EXPECT_THROW(attempts_to_detect(0.5, 0.6, 0.7, 0.8), InputError);
  EXPECT_THROW(attempts_to_detect(0.5, 0.6, 0.05, 1.0), InputError);
}

TEST(SampleSize, PlannedSizeReachesThePowerInSimulation) {
  const double pa = 0.52, pb = 0.635;
  const std::int64_t n = attempts_to_detect(pa, pb, 0.05, 0.8);
  std::mt19937_64 rng(2024);
  int detected = 0;
  const int runs = 1500;
  for (int r = 0; r < runs; ++r) {
    std::int64_t ka = 0, kb = 0;
    for (std::int64_t i = 0; i < n; ++i) {
      ka += (rng() >> 11) * 0x1.0p-53 < pa ? 1 : 0;
      kb += (rng() >> 11) * 0x1.0p-53 < pb ? 1 : 0;
    }
    const ZTest t = two_proportion_z_test(summarize_proportion(n, ka, "a"), summarize_proportion(n, kb, "b"));
    detected += t.p_value < 0.05 ? 1 : 0;
  }
  const double power = static_cast<double>(detected) / runs;
  EXPECT_GT(power, 0.76);
  EXPECT_LT(power, 0.85);
}

TEST(SampleSize, Precision) {
  EXPECT_EQ(attempts_for_precision(0.5, 0.05), 385);  // 1.96^2 / 4 / 0.05^2 = 384.1
  EXPECT_EQ(attempts_for_precision(0.0, 0.05), 385);  // worst case at the ends
  EXPECT_LT(attempts_for_precision(0.9, 0.05), 385);
  EXPECT_THROW(attempts_for_precision(0.5, 0.0), InputError);
}

TEST(Interleaved, SeededAndBalanced) {
  InterleavedChooser c1("baseline", "updated-1", 99), c2("baseline", "updated-1", 99), c3("baseline", "updated-1", 100);
  std::string s1, s2, s3;
  for (int i = 0; i < 2000; ++i) {
    s1 += c1.next()[0];
    s2 += c2.next()[0];
    s3 += c3.next()[0];
  }
  EXPECT_EQ(s1, s2);
  EXPECT_NE(s1, s3);
  EXPECT_EQ(c1.picks_a() + c1.picks_b(), 2000);
  EXPECT_NEAR(c1.picks_b() / 2000.0, 0.5, 0.05);
  // Switching at random: both sets appear in long runs and short ones alike.
  EXPECT_NE(s1.find("bu"), std::string::npos);
  EXPECT_THROW(InterleavedChooser("a", "b", 1, 0.0), InputError);
}

TEST(Percentile, InterpolatesBetweenOrderStatisticsLikeNumPy) {
  // numpy.percentile([4, 1, 3, 2], [0, 25, 50, 95, 100]) = 1, 1.75, 2.5, 3.85, 4
  const std::vector<double> v{4, 1, 3, 2};
  EXPECT_DOUBLE_EQ(percentile(v, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(percentile(v, 0.25), 1.75);
  EXPECT_DOUBLE_EQ(percentile(v, 0.5), 2.5);
  EXPECT_NEAR(percentile(v, 0.95), 3.85, 1e-12);
  EXPECT_DOUBLE_EQ(percentile(v, 1.0), 4.0);
  EXPECT_DOUBLE_EQ(percentile({7.0}, 0.9), 7.0);
  EXPECT_TRUE(std::isnan(percentile({}, 0.5)));
}


// Clusters of one attempt each are independent Bernoulli trials: the cluster-robust
// variance is the binomial one times k / (k - 1).
TEST(ClusteredZTest, SingleAttemptClustersReduceToTheBinomialTest) {
  std::vector<ClusterCount> a, b;
  for (int i = 0; i < 449; ++i) a.push_back({1, i < 234 ? 1 : 0});
  for (int i = 0; i < 469; ++i) b.push_back({1, i < 298 ? 1 : 0});
  const ClusteredZTest t = clustered_z_test(a, b);
  EXPECT_NEAR(t.se_a, t.binomial_se_a * std::sqrt(449.0 / 448.0), 1e-12);
  EXPECT_NEAR(t.se_b, t.binomial_se_b * std::sqrt(469.0 / 468.0), 1e-12);
  // Close to the paper's unpooled-variance z of Table I (Eq. 4 pools: -3.505).
  EXPECT_NEAR(t.z, -3.53, 0.02);
  EXPECT_LT(t.p_value, 0.001);
}

// Attempts that fail together in a pick (a pick's planning failures, then its executed
// grasp) carry less information than as many independent trials: a larger SE.
TEST(ClusteredZTest, CorrelatedClustersWidenTheStandardError) {
  std::vector<ClusterCount> a, b;
  for (int i = 0; i < 200; ++i) {
    a.push_back(i % 2 == 0 ? ClusterCount{3, 0} : ClusterCount{1, 1});  // failures come in threes
    b.push_back(i % 2 == 0 ? ClusterCount{1, 0} : ClusterCount{1, 1});
  }
  const ClusteredZTest t = clustered_z_test(a, b);
  EXPECT_DOUBLE_EQ(t.p_a, 100.0 / 400.0);
  // Residuals y - p n: -0.75 for the triple failures, +0.75 for the single successes.
  EXPECT_NEAR(t.se_a, std::sqrt(200.0 / 199.0 * 200 * 0.5625 / (400.0 * 400.0)), 1e-12);
  EXPECT_GT(t.se_a, 1.2 * t.binomial_se_a);
  EXPECT_THROW(clustered_z_test({{1, 1}}, b), InputError);
  EXPECT_THROW(clustered_z_test({{1, 2}, {1, 0}}, b), InputError);
}

TEST(McNemar, CountsDiscordantPairsInTheSignOfEq4) {
  std::vector<std::pair<bool, bool>> pairs;
  for (int i = 0; i < 50; ++i) pairs.push_back({true, true});
  for (int i = 0; i < 10; ++i) pairs.push_back({true, false});
  for (int i = 0; i < 30; ++i) pairs.push_back({false, true});
  for (int i = 0; i < 10; ++i) pairs.push_back({false, false});
  const PairedTest t = mcnemar_test(pairs);
  EXPECT_EQ(t.pairs, 100);
  EXPECT_EQ(t.both, 50);
  EXPECT_EQ(t.only_a, 10);
  EXPECT_EQ(t.only_b, 30);
  EXPECT_DOUBLE_EQ(t.p_a, 0.6);
  EXPECT_DOUBLE_EQ(t.p_b, 0.8);
  EXPECT_DOUBLE_EQ(t.z, -20.0 / std::sqrt(40.0));
  EXPECT_NEAR(t.p_value, normal_cdf(-20.0 / std::sqrt(40.0)), 1e-15);
  EXPECT_LT(t.p_value, 0.001);
  const PairedTest none = mcnemar_test({{true, true}, {false, false}});
  EXPECT_EQ(none.z, 0);
  EXPECT_EQ(none.p_value, 0.5);
}

}  // namespace
}  // namespace binpick

namespace binpick {
namespace {

// Pearson's test of homogeneity by hand: 50/100 against 70/100, pooled p = 0.6,
// X^2 = 2 * 10^2 / (100 * 0.6 * 0.4) = 8.333, one degree of freedom, p = 0.00389.
TEST(Homogeneity, MatchesTheHandComputedTestAndIgnoresEmptyGroups) {
  const HomogeneityTest t = homogeneity_test({{100, 50}, {100, 70}, {0, 0}});
  EXPECT_EQ(t.groups, 2);
  EXPECT_EQ(t.dof, 1);
  EXPECT_NEAR(t.chi2, 8.3333333, 1e-6);
  EXPECT_NEAR(t.p_value, 0.003892, 2e-6);
  EXPECT_NEAR(t.min_expected, 40, 1e-12);
  const HomogeneityTest same = homogeneity_test({{80, 40}, {40, 20}, {120, 60}});
  EXPECT_EQ(same.dof, 2);
  EXPECT_NEAR(same.chi2, 0, 1e-12);
  EXPECT_NEAR(same.p_value, 1, 1e-12);
  EXPECT_EQ(homogeneity_test({{10, 10}, {20, 20}}).p_value, 1);  // all succeed: nothing to test
  EXPECT_EQ(homogeneity_test({{10, 3}}).dof, 0);                // one group: no test
  EXPECT_THROW(homogeneity_test({{10, 11}, {5, 1}}), std::invalid_argument);
}

// Under H0 the test's p-value is about uniform: at alpha 0.05 about 5% of seeded
// same-probability fleets are called different, and fleets that differ are caught.
TEST(Homogeneity, HoldsItsLevelUnderTheNullAndFindsARealDifference) {
  std::mt19937_64 rng(42);
  int false_alarms = 0, found = 0;
  for (int rep = 0; rep < 2000; ++rep) {
    std::vector<std::pair<std::int64_t, std::int64_t>> same, differ;
    for (int cell = 0; cell < 4; ++cell) {
      std::binomial_distribution<std::int64_t> b(200, 0.6), c(200, cell == 3 ? 0.4 : 0.6);
      same.emplace_back(200, b(rng));
      differ.emplace_back(200, c(rng));
    }
    false_alarms += homogeneity_test(same).p_value <= 0.05 ? 1 : 0;
    found += homogeneity_test(differ).p_value <= 0.05 ? 1 : 0;
  }
  EXPECT_NEAR(false_alarms / 2000.0, 0.05, 0.015);
  EXPECT_GT(found / 2000.0, 0.9);
}

TEST(Holm, AdjustsInStepDownOrderAndKeepsTheGivenOrder) {
  const std::vector<double> a = holm_adjust({0.01, 0.04, 0.03});
  ASSERT_EQ(a.size(), 3u);
  EXPECT_NEAR(a[0], 0.03, 1e-12);
  EXPECT_NEAR(a[1], 0.06, 1e-12);  // step-down: never below the adjusted p before it
  EXPECT_NEAR(a[2], 0.06, 1e-12);
  EXPECT_NEAR(holm_adjust({0.5, 0.9})[1], 1.0, 1e-12);  // capped at 1
  EXPECT_TRUE(holm_adjust({}).empty());
}

}  // namespace
}  // namespace binpick
