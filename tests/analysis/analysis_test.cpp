// The subdivision matrix and its eigen-structure against closed forms and published values
// (EXTRAORDINARY.md Section 3), and against the quad path it is read from.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "nurbsub/analysis/characteristic_map.hpp"
#include "nurbsub/analysis/subdivision_matrix.hpp"
#include "nurbsub/analysis/text.hpp"
#include "nurbsub/quad/quad_level.hpp"

namespace nurbsub {
namespace {

constexpr double kPi = std::numbers::pi;

double cc_lambda(int n) {
  const double c2 = std::cos(2 * kPi / n), c1 = std::cos(kPi / n);
  return (5 + c2 + c1 * std::sqrt(18 + 2 * c2)) / 16;
}

SubdivisionMatrix matrix(int d, int n, std::shared_ptr<const EvRule> rule, int rings = 0) {
  return subdivision_matrix(SchemeOptions{.degree = d, .valence = n, .rule = std::move(rule), .rings = rings});
}

TEST(AnalysisMatrix, CatmullClarkLambdaIsTheClosedForm_n3to30) {
  for (int n = 3; n <= 30; ++n) {
    SCOPED_TRACE("n " + std::to_string(n));
    const SubdivisionMatrix m = matrix(3, n, catmull_clark_rule());
    EXPECT_EQ(m.size(), 1 + 2 * n);
    EXPECT_LE(m.outside_weight, 1e-14);
    EXPECT_LE(m.row_sum_error, 1e-14);
    const EvSpectrum sp = ev_spectrum(m);
    EXPECT_NEAR(std::abs(sp.values[0]), 1.0, 1e-13);
    EXPECT_NEAR(sp.lambda, cc_lambda(n), 1e-12);
    EXPECT_NEAR(sp.values[1].real(), cc_lambda(n), 1e-12);
    EXPECT_NEAR(sp.values[2].real(), cc_lambda(n), 1e-12);
  }
}

// Limit position of Catmull-Clark: EV n^2, edge neighbours 4, face neighbours 1, over n (n + 5).
TEST(AnalysisMatrix, CatmullClarkLimitStencil_n3to30) {
  for (int n = 3; n <= 30; ++n) {
    SCOPED_TRACE("n " + std::to_string(n));
    const SubdivisionMatrix m = matrix(3, n, catmull_clark_rule());
    const LimitStencil ls = limit_stencil(m);
    const double den = double(n) * (n + 5);
    EXPECT_NEAR(ls.centre, n * n / den, 1e-12);
    ASSERT_EQ(m.positions.size(), 2u);
    for (int k = 0; k < n; ++k) {
      EXPECT_NEAR(ls.full[1 + 2 * k], 4 / den, 1e-12);  // (1, 0): edge neighbour
      EXPECT_NEAR(ls.full[2 + 2 * k], 1 / den, 1e-12);  // (1, 1): face neighbour
    }
    // It is a left eigenvector of the eigenvalue 1.
    EXPECT_LE((ls.full.transpose() * m.S - ls.full.transpose()).cwiseAbs().maxCoeff(), 1e-13);
  }
}

TEST(AnalysisMatrix, DualDegree2LambdaIsTheClosedForm) {
  for (int n = 3; n <= 12; ++n) {
    SCOPED_TRACE("n " + std::to_string(n));
    const SubdivisionMatrix m = matrix(2, n, unmodified_rule());
    EXPECT_TRUE(m.face_centred);
    EXPECT_EQ(m.size(), n);
    EXPECT_LE(m.outside_weight, 1e-14);
    EXPECT_NEAR(ev_spectrum(m).lambda, 0.5 + std::cos(2 * kPi / n) / 4, 1e-13);
  }
}

TEST(AnalysisMatrix, Explore) {
  for (int d : {3, 5, 7, 9})
    for (int n : {3, 5, 6, 8}) {
      const SubdivisionMatrix m = matrix(d, n, bounded_curvature_rule());
      const EvSpectrum sp = ev_spectrum(m);
      std::printf("d %d n %d size %ld spread %d out %g lambda %.7f l2 %.7f mu0 %.7f mu2 %.7f\n", d, n, long(m.size()), m.spread_levels, m.outside_weight, sp.lambda, sp.lambda*sp.lambda, sp.mu0, sp.mu2);
    }
  for (int d : {2, 4, 6, 8})
    for (int n : {3, 5}) {
      const SubdivisionMatrix m = matrix(d, n, unmodified_rule());
      const EvSpectrum sp = ev_spectrum(m);
      const CharacteristicMap cm = characteristic_map(m);
      std::printf("d %d n %d size %ld spread %d out %g lambda %.7f mu0 %.7f mu2 %.7f reg %d inj %d\n", d, n, long(m.size()), m.spread_levels, m.outside_weight, sp.lambda, sp.mu0, sp.mu2, cm.regular, cm.injective);
    }
}

}  // namespace
}  // namespace nurbsub
