// One level (and several) of refine-and-smooth against exact knot insertion by the oracle.
#include <gtest/gtest.h>

#include <cstdio>
#include <map>

#include "nurbsub/kernel/evaluate.hpp"
#include "support.hpp"

namespace nurbsub::test {
namespace {

constexpr double kTolerance = 1e-12;

struct Worst {
  std::map<int, double> by_degree;
  void add(int d, double e) { by_degree[d] = std::max(by_degree[d], e); }
  ~Worst() {
    std::printf("max error relative to the control polygon, by degree:\n");
    for (auto [d, e] : by_degree) std::printf("  degree %2d: %.3g\n", d, e);
  }
};

void check_one(std::mt19937_64& rng, const RandomKnots& rk, Multiplicity pol, Variant var,
               Worst& worst, bool rational = false) {
  Direction dir = random_direction(rng, rk);
  Curve c;
  c.knots = dir;
  c.points = random_points(rng, dir.point_count(), 3);
  if (rational) {
    std::uniform_real_distribution<double> w(0.2, 5.0);
    for (Index i = 0; i < c.points.count; ++i) c.weights.push_back(w(rng));
  }
  SubdivideOptions opt;
  std::uniform_real_distribution<double> r(0.05, 0.95);
  opt.level.ratio = rng() % 3 == 0 ? 0.5 : r(rng);
  opt.level.multiplicity = pol;
  opt.level.variant = var;
  Curve out = subdivide(c, opt);
  PointArray in_pts = rational ? to_homogeneous(c.points, c.weights) : c.points;
  PointArray out_pts = rational ? to_homogeneous(out.points, out.weights) : out.points;
  Expected e = expected_level(dir, in_pts, opt.level.ratio,
                              pol == Multiplicity::preserve ? Selection::positive : Selection::all,
                              pol == Multiplicity::filter);
  ASSERT_EQ(out_pts.count, Index(e.points.size()))
      << describe(dir) << " " << to_string(pol) << " " << to_string(var);
  double ke = knot_error(out.knots, e);
  EXPECT_LT(ke, 1e-14) << describe(dir) << " " << to_string(pol) << [&] {
    std::string m = "\n got:";
    for (double k : out.knots.knots()) m += " " + std::to_string(k);
    m += "\n expected:";
    for (auto& k : e.knots) m += " " + std::to_string(oracle::to_double(k));
    return m;
  }();
  double pe = point_error(out_pts, e, polygon_size(in_pts));
  worst.add(rk.degree, pe);
  EXPECT_LT(pe, kTolerance) << describe(dir) << " " << to_string(pol) << " " << to_string(var)
                            << " ratio " << opt.level.ratio;
}

const Multiplicity kPolicies[] = {Multiplicity::preserve, Multiplicity::grow, Multiplicity::filter};
const Variant kVariants[] = {Variant::three_point, Variant::two_point, Variant::in_place,
                             Variant::two_stage};

TEST(KernelOracle, EveryDegreePolicyAndVariant_MatchesExactKnotInsertion) {
  Worst worst;
  std::mt19937_64 rng(20261214);
  for (int d = 1; d <= 15; ++d)
    for (bool clamped : {true, false})
      for (auto pol : kPolicies)
        for (auto var : kVariants)
          for (int rep = 0; rep < 2; ++rep) {
            RandomKnots rk;
            rk.degree = d;
            rk.points = d + 2 + Index(rng() % 7);
            rk.clamped = clamped;
            rk.max_multiplicity = rep == 0 ? 1 : d;
            check_one(rng, rk, pol, var, worst);
          }
}

TEST(KernelOracle, HighDegrees_MatchExactKnotInsertion) {
  Worst worst;
  std::mt19937_64 rng(31);
  for (int d : {20, 25, 31})
    for (auto pol : {Multiplicity::preserve, Multiplicity::grow}) {
      RandomKnots rk;
      rk.degree = d;
      rk.points = d + 4;
      rk.min_interval = 0.5;
      rk.max_interval = 2.0;
      rk.max_multiplicity = 3;
      check_one(rng, rk, pol, Variant::three_point, worst);
    }
}

TEST(KernelOracle, RationalCurves_MatchInHomogeneousForm) {
  Worst worst;
  std::mt19937_64 rng(7);
  for (int d = 1; d <= 9; ++d)
    for (auto pol : kPolicies) {
      RandomKnots rk;
      rk.degree = d;
      rk.points = d + 5;
      rk.max_multiplicity = d;
      check_one(rng, rk, pol, Variant::three_point, worst, true);
    }
}

TEST(KernelOracle, SeveralLevels_MatchRepeatedExactInsertion) {
  std::mt19937_64 rng(99);
  for (int d = 1; d <= 8; ++d)
    for (auto pol : kPolicies) {
      RandomKnots rk;
      rk.degree = d;
      rk.points = d + 3;
      rk.max_multiplicity = d;
      rk.min_interval = 0.01;
      rk.max_interval = 10;
      Curve c;
      c.knots = random_direction(rng, rk);
      c.points = random_points(rng, c.knots.point_count(), 2);
      SubdivideOptions one;
      one.level.multiplicity = pol;
      // The expected result of level l + 1 is built from the oracle's result of level l.
      Curve cur = c;
      for (int level = 0; level < 3; ++level) {
        Curve next = subdivide(cur, one);
        Expected e = expected_level(cur.knots, cur.points, 0.5,
                                    pol == Multiplicity::preserve ? Selection::positive : Selection::all,
                                    pol == Multiplicity::filter);
        ASSERT_EQ(next.points.count, Index(e.points.size()));
        EXPECT_LT(point_error(next.points, e, polygon_size(c.points)), kTolerance);
        cur = next;
      }
      SubdivideOptions three = one;
      three.levels = 3;
      Curve direct = subdivide(c, three);
      ASSERT_EQ(direct.points.coords.size(), cur.points.coords.size());
      for (std::size_t i = 0; i < cur.points.coords.size(); ++i)
        EXPECT_EQ(direct.points.coords[i], cur.points.coords[i]);
    }
}

TEST(KernelOracle, PreservePolicy_KeepsEveryMultiplicity) {
  std::mt19937_64 rng(5);
  for (int d = 2; d <= 7; ++d) {
    RandomKnots rk;
    rk.degree = d;
    rk.points = 3 * d;
    rk.max_multiplicity = d;
    Curve c;
    c.knots = random_direction(rng, rk);
    c.points = random_points(rng, c.knots.point_count(), 2);
    SubdivideOptions opt;
    opt.levels = 4;
    Curve out = subdivide(c, opt);
    EXPECT_EQ(max_interior_multiplicity(out.knots), max_interior_multiplicity(c.knots));
    opt.level.multiplicity = Multiplicity::filter;
    EXPECT_LE(max_interior_multiplicity(subdivide(c, opt).knots), d);
  }
}

TEST(KernelOracle, GrowPolicy_MultiplicityBecomesTwiceMinusOne) {
  Direction dir = Direction::uniform(5, 10, false, true);
  dir.intervals[6] = 0;  // knot 7 has multiplicity 2
  dir.intervals[7] = 0;  // now 3
  Curve c;
  c.knots = dir;
  c.points = PointArray(10, 1);
  for (Index i = 0; i < 10; ++i) c.points.coords[std::size_t(i)] = double(i * i);
  SubdivideOptions opt;
  opt.level.multiplicity = Multiplicity::grow;
  EXPECT_EQ(max_interior_multiplicity(subdivide(c, opt).knots), 5);
  opt.level.multiplicity = Multiplicity::preserve;
  EXPECT_EQ(max_interior_multiplicity(subdivide(c, opt).knots), 3);
}

// Far from the origin with tiny intervals: weights come from intervals, so nothing is lost.
TEST(KernelOracle, KnotsFarFromZero_KeepFullAccuracy) {
  Worst worst;
  std::mt19937_64 rng(11);
  for (int d = 1; d <= 7; ++d) {
    RandomKnots rk;
    rk.degree = d;
    rk.points = d + 6;
    rk.min_interval = 1e-7;
    rk.max_interval = 1e-5;
    Curve c;
    c.knots = random_direction(rng, rk);
    c.knots.origin = 1e6;
    c.points = random_points(rng, c.knots.point_count(), 2);
    SubdivideOptions opt;
    opt.levels = 1;
    Curve out = subdivide(c, opt);
    Expected e = expected_level(c.knots, c.points, 0.5, Selection::positive, false);
    double pe = point_error(out.points, e, polygon_size(c.points));
    EXPECT_LT(pe, kTolerance);
    // The refined intervals are exact halves.
    for (double h : out.knots.intervals) {
      bool is_half = false;
      for (double g : c.knots.intervals) is_half |= h == g / 2 || h == 0;
      EXPECT_TRUE(is_half) << h;
    }
  }
}

}  // namespace
}  // namespace nurbsub::test
