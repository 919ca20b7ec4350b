// Known masks, reversal symmetry and shape preservation.
#include <gtest/gtest.h>

#include <map>

#include "nurbsub/kernel/evaluate.hpp"
#include "support.hpp"

namespace nurbsub::test {
namespace {

std::vector<std::vector<std::pair<Index, double>>> uniform_rows(int d, bool periodic) {
  return combined_terms(plan_level(Direction::uniform(d, 12, periodic, false)));
}

TEST(KernelMasks, UniformCubic_ReproducesVertexAndEdgeMasks) {
  for (bool periodic : {false, true}) {
    auto rows = uniform_rows(3, periodic);
    // Away from the ends: vertex points (1, 6, 1) / 8, edge points (1, 1) / 2.
    for (std::size_t r = 4; r + 4 < rows.size(); ++r) {
      std::vector<double> w;
      for (auto [c, x] : rows[r]) w.push_back(x);
      if (w.size() == 3) {
        EXPECT_EQ(w, (std::vector<double>{0.125, 0.75, 0.125}));
      } else {
        EXPECT_EQ(w, (std::vector<double>{0.5, 0.5}));
      }
    }
  }
}

TEST(KernelMasks, UniformQuadratic_ReproducesChaikin) {
  auto rows = uniform_rows(2, true);
  const Index n = 12;
  ASSERT_EQ(Index(rows.size()), 2 * n);
  for (Index r = 0; r < 2 * n; ++r) {
    // Point r sits on a quarter of point k's interval: 3/4 of P_k, 1/4 of its neighbour.
    Index k = r / 2, neighbour = (r % 2 == 0 ? k - 1 + n : k + 1) % n;
    std::map<Index, double> w(rows[std::size_t(r)].begin(), rows[std::size_t(r)].end());
    EXPECT_EQ(w.size(), 2u);
    EXPECT_EQ(w[k], 0.75) << r;
    EXPECT_EQ(w[neighbour], 0.25) << r;
  }
}

TEST(KernelMasks, UniformOpenCounts_AreTwiceNPlusTwoMinusD) {
  for (int d = 1; d <= 9; ++d) {
    Index points = d + 5;  // paper's n = points - 1
    auto plan = plan_level(Direction::uniform(d, points, false, false));
    EXPECT_EQ(plan.output_points(), 2 * (points - 1) + 2 - d);
  }
}

TEST(KernelSymmetry, ReversedInput_GivesReversedOutput) {
  std::mt19937_64 rng(2);
  for (int d = 1; d <= 10; ++d)
    for (auto pol : {Multiplicity::preserve, Multiplicity::grow, Multiplicity::filter})
      for (auto var : {Variant::three_point, Variant::two_point, Variant::in_place, Variant::two_stage}) {
        RandomKnots rk;
        rk.degree = d;
        rk.points = d + 6;
        rk.clamped = rng() % 2;
        rk.max_multiplicity = d;
        rk.min_interval = 0.01;
        Curve c;
        c.knots = random_direction(rng, rk);
        c.points = random_points(rng, c.knots.point_count(), 2);
        Curve r = c;
        std::reverse(r.knots.intervals.begin(), r.knots.intervals.end());
        for (Index i = 0; i < c.points.count; ++i)
          for (int k = 0; k < 2; ++k) r.points.point(i)[k] = c.points.point(c.points.count - 1 - i)[k];
        SubdivideOptions opt;  // ratio 0.5 is symmetric
        opt.level.multiplicity = pol;
        opt.level.variant = var;
        Curve a = subdivide(c, opt), b = subdivide(r, opt);
        ASSERT_EQ(a.points.count, b.points.count);
        const double size = polygon_size(c.points);
        for (Index i = 0; i < a.points.count; ++i)
          for (int k = 0; k < 2; ++k)
            EXPECT_NEAR(b.points.point(i)[k], a.points.point(a.points.count - 1 - i)[k], 1e-13 * size);
        auto ia = a.knots.intervals, ib = b.knots.intervals;
        std::reverse(ib.begin(), ib.end());
        EXPECT_EQ(ia, ib);
      }
}

// The weaker oracle: the refined curve, evaluated by the oracle's de Boor, is the original.
TEST(KernelShape, RefinedCurve_EqualsOriginalAtManyParameters) {
  std::mt19937_64 rng(8);
  for (int d = 1; d <= 12; ++d)
    for (auto pol : {Multiplicity::preserve, Multiplicity::grow, Multiplicity::filter}) {
      RandomKnots rk;
      rk.degree = d;
      rk.points = d + 7;
      rk.clamped = d % 2;
      rk.max_multiplicity = d;
      rk.min_interval = 0.05;
      rk.max_interval = 5;
      Curve c;
      c.knots = random_direction(rng, rk);
      c.points = random_points(rng, c.knots.point_count(), 2);
      SubdivideOptions opt;
      opt.levels = 2;
      opt.level.multiplicity = pol;
      Curve out = subdivide(c, opt);
      auto to_oracle = [](const Curve& x) {
        oracle::Curve<double> o;
        o.degree = x.knots.degree;
        o.knots = x.knots.knots();
        for (Index i = 0; i < x.points.count; ++i)
          o.points.push_back({x.points.point(i)[0], x.points.point(i)[1]});
        return o;
      };
      auto a = to_oracle(c), b = to_oracle(out);
      double lo = a.knots[std::size_t(d)], hi = a.knots[std::size_t(c.points.count)];
      for (int s = 0; s <= 200; ++s) {
        double t = std::min(hi, lo + (hi - lo) * s / 200.0);
        // The refined domain is the same up to the rounding of its absolute knots.
        double tb = std::clamp(t, b.knots[std::size_t(d)], b.knots[b.points.size()]);
        auto p = oracle::evaluate(a, t), q = oracle::evaluate(b, tb);
        EXPECT_NEAR(p[0], q[0], 1e-11 * polygon_size(c.points));
        EXPECT_NEAR(p[1], q[1], 1e-11 * polygon_size(c.points));
      }
    }
}

TEST(KernelShape, ClampedEnds_StayClampedAndInterpolated) {
  for (int d = 1; d <= 8; ++d)
    for (auto pol : {Multiplicity::preserve, Multiplicity::grow, Multiplicity::filter}) {
      Curve c;
      c.knots = Direction::uniform(d, d + 4, false, true);
      c.points = PointArray(d + 4, 1);
      for (Index i = 0; i < c.points.count; ++i) c.points.coords[std::size_t(i)] = double(i * i);
      SubdivideOptions opt;
      opt.levels = 3;
      opt.level.multiplicity = pol;
      Curve out = subdivide(c, opt);
      EXPECT_EQ(out.points.coords.front(), c.points.coords.front());
      EXPECT_NEAR(out.points.coords.back(), c.points.coords.back(), 1e-12);
      for (int k = 0; k < d; ++k) {
        EXPECT_EQ(out.knots.intervals[std::size_t(k)], 0.0);
        EXPECT_EQ(out.knots.intervals[out.knots.intervals.size() - 1 - std::size_t(k)], 0.0);
      }
    }
}

}  // namespace
}  // namespace nurbsub::test
