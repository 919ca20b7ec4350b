// The tuner against Cashman et al. 2009 Tables 1 and 2: with the published gamma it must give
// the published beta (within 3e-4 relative) and alpha (within 1e-4 relative), and at valence 3
// the published zeta; and its own results must satisfy lambda^2 = mu0 = mu2.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <utility>
#include <vector>

#include "nurbsub/kernel/errors.hpp"

#include "nurbsub/analysis/characteristic_map.hpp"
#include "nurbsub/analysis/subdivision_matrix.hpp"
#include "nurbsub/analysis/tune.hpp"

namespace nurbsub {
namespace {

// Table 1 (alpha, beta, gamma) by valence and degree 3, 5, 7, 9, as printed in the paper.
struct Published {
  int n;
  std::array<double, 4> alpha, beta, gamma;
};
const std::array<Published, 5> kTable1{{
    {3, {4.0 / 3, 4.0 / 3, 4.0 / 3, 4.0 / 3}, {1.2560, 1.1370, 1.1204, 1.1172}, {1.4012, 1.1003, 1.0758, 1.0608}},
    {5, {2.6079, 8.0641, 13.574, 19.510}, {0.6499, 0.7919, 0.8152, 0.8339}, {0.6224, 0.7727, 0.8228, 0.8466}},
    {6, {4.6412, 15.560, 29.347, 45.446}, {0.4364, 0.6048, 0.6417, 0.6770}, {0.4115, 0.5638, 0.6420, 0.6813}},
    {8, {9.9085, 34.571, 68.153, 108.89}, {0.2321, 0.3604, 0.3979, 0.4421}, {0.2164, 0.3098, 0.3870, 0.4289}},
    {20, {73.691, 269.09, 536.37, 866.17}, {0.0343, 0.0578, 0.0664, 0.0790}, {0.0317, 0.0430, 0.0605, 0.0695}},
}};
constexpr std::array<double, 4> kZeta{0.0013, 0.0813, 0.1915, 0.3537};

// Published digits: a relative tolerance, widened to half a unit in the last printed digit
// (0.0343 has three significant digits).
double allowed(double published, double rel, double last_digit) {
  return std::max(rel * std::abs(published), 0.5 * last_digit + 1e-9);
}

TEST(AnalysisTune, PublishedGammaGivesPublishedBetaAndAlpha) {
  for (const auto& row : kTable1)
    for (std::size_t c = 0; c < 4; ++c) {
      const int d = 3 + 2 * int(c);
      SCOPED_TRACE("n " + std::to_string(row.n) + ", d " + std::to_string(d));
      const TuneResult r = tune_multipliers({.degree = d, .valence = row.n, .gamma = row.gamma[c]});
      EXPECT_EQ(r.gamma, row.gamma[c]);
      EXPECT_NEAR(r.beta, row.beta[c], allowed(row.beta[c], 3e-4, 1e-4));
      // Alpha: 5 significant digits in the table.
      const double alpha_digit = row.alpha[c] >= 100 ? 1e-2 : row.alpha[c] >= 10 ? 1e-3 : 1e-4;
      EXPECT_NEAR(r.alpha, row.alpha[c], allowed(row.alpha[c], 1e-4, row.n == 3 ? 0 : alpha_digit));
      if (row.n == 3) {
        ASSERT_TRUE(r.zeta.has_value());
        EXPECT_NEAR(*r.zeta, kZeta[c], 1e-4);
      } else {
        EXPECT_FALSE(r.zeta.has_value());
      }
      const double l2 = r.lambda * r.lambda;
      EXPECT_NEAR(r.mu0, l2, 1e-10 * l2);
      EXPECT_NEAR(r.mu2, l2, 1e-10 * l2);
    }
}

// The default criterion beta = gamma: its multipliers give lambda^2 = mu0 = mu2, checked on a
// matrix built afresh from the multipliers.
TEST(AnalysisTune, BetaEqualsGammaSolvesTheConditions) {
  for (const auto& [d, n] : std::vector<std::pair<int, int>>{{3, 7}, {5, 3}, {7, 12}, {11, 5}, {3, 30}}) {
    SCOPED_TRACE("d " + std::to_string(d) + ", n " + std::to_string(n));
    const TuneResult r = tune_multipliers({.degree = d, .valence = n, .gamma = {}});
    EXPECT_EQ(r.beta, r.gamma);
    ValenceMultipliers vm{.valence = n, .alpha = r.alpha, .beta = r.beta, .gamma = r.gamma};
    if (r.zeta) vm.zeta = *r.zeta;
    const EvSpectrum sp = ev_spectrum(subdivision_matrix({.degree = d, .valence = n, .rule = multiplier_rule({vm})}));
    const double l2 = sp.lambda * sp.lambda;
    EXPECT_NEAR(sp.mu0, l2, 1e-9 * l2);
    EXPECT_NEAR(sp.mu2, l2, 1e-9 * l2);
    EXPECT_NEAR(sp.lambda, r.lambda, 1e-14);
  }
}

// The shipped table (bounded_curvature_rule, src/quad/bounded_curvature_table.inc): every odd
// degree 3 .. 15 and valence 3 .. 30 is accepted, gives lambda^2 = mu0 = mu2 (published
// entries to the tables' digits, tuned ones to rounding) and a regular, injective
// characteristic map.
// Under the sanitizers (ten times slower and more) a sample of the entries is checked, the
// smallest and largest degrees and valences among them; the release build checks every one.
#ifdef NURBSUB_SANITIZED_TESTS
constexpr bool kSampleOnly = true;
#else
constexpr bool kSampleOnly = false;
#endif
bool sampled(int d, int n) {
  return (d == 3 || d == 5 || d == 15) && (n == 3 || n == 5 || n == 6 || n == 13 || n == 30);
}

TEST(AnalysisTable, EveryEntryIsBoundedCurvature) {
  for (int d = 3; d <= 15; d += 2)
    for (int n = 3; n <= 30; ++n) {
      if (n == 4 || (kSampleOnly && !sampled(d, n))) continue;
      SCOPED_TRACE("d " + std::to_string(d) + ", n " + std::to_string(n));
      const SubdivisionMatrix m =
          subdivision_matrix({.degree = d, .valence = n, .rule = bounded_curvature_rule(), .rings = 0});
      const EvSpectrum sp = ev_spectrum(m);
      const double l2 = sp.lambda * sp.lambda;
      const double tol = published_multipliers(d, n) ? 6e-4 : 1e-9;
      EXPECT_NEAR(sp.mu0, l2, tol * l2);
      EXPECT_NEAR(sp.mu2, l2, tol * l2);
      const CharacteristicMap cm = characteristic_map(m);
      EXPECT_TRUE(cm.regular && cm.injective);
    }
  // The map itself (B-spline patches): every valence for d = 3, 5, 7; a few for higher degrees
  // (a d = 15 check takes seconds; `nurbsub tune --table` checks every entry).
  for (int d = 3; d <= 15; d += 2)
    for (int n = 3; n <= 30; ++n) {
      if (n == 4 || (d > 7 && n != 3 && n != 7 && !(d == 9 && n == 20))) continue;
      if (kSampleOnly && !(d <= 5 && (n == 3 || n == 5 || n == 7))) continue;
      const PatchCheck pc =
          characteristic_map_patches({.degree = d, .valence = n, .rule = bounded_curvature_rule(), .rings = 0});
      EXPECT_TRUE(pc.regular && pc.injective) << "patches, d " << d << ", n " << n;
    }
  EXPECT_THROW(subdivision_matrix({.degree = 17, .valence = 5, .rule = bounded_curvature_rule(), .rings = 0}),
               InputError);
  EXPECT_THROW(subdivision_matrix({.degree = 5, .valence = 31, .rule = bounded_curvature_rule(), .rings = 0}),
               InputError);
}

TEST(AnalysisTune, Refusals) {
  EXPECT_THROW(tune_multipliers({.degree = 4, .valence = 5, .gamma = {}}), InputError);
  EXPECT_THROW(tune_multipliers({.degree = 3, .valence = 2, .gamma = {}}), InputError);
  EXPECT_THROW(tune_multipliers({.degree = 3, .valence = 5, .gamma = -1.0}), InputError);
  const TuneResult four = tune_multipliers({.degree = 5, .valence = 4, .gamma = {}});
  EXPECT_EQ(four.alpha, 1.0);
  EXPECT_EQ(four.beta, 1.0);
  EXPECT_NEAR(four.lambda, 0.5, 1e-13);  // the regular scheme: 1, 1/2, 1/4
  EXPECT_NEAR(four.mu2, 0.25, 1e-13);
}

}  // namespace
}  // namespace nurbsub
