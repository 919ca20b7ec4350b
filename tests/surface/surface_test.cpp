// Tensor-product surfaces against exact knot insertion done separately along u and v by the
// oracle: every row of the result along v, then every column along u, as blossoms.
#include <gtest/gtest.h>

#include "../kernel/support.hpp"
#include "nurbsub/kernel/errors.hpp"
#include "nurbsub/surface/surface.hpp"

namespace nurbsub::test {
namespace {

// The oracle's one-level result for one line of points (open directions). Periodic lines are
// checked against the curve kernel, which the kernel tests tie to the oracle.
PointArray oracle_level(const Direction& dir, const PointArray& p, Multiplicity pol) {
  Expected e = expected_level(dir, p, 0.5, pol == Multiplicity::preserve ? Selection::positive : Selection::all,
                              pol == Multiplicity::filter);
  PointArray out(Index(e.points.size()), p.dim);
  for (Index i = 0; i < out.count; ++i)
    for (int k = 0; k < p.dim; ++k)
      out.point(i)[k] = e.points[std::size_t(i)] ? oracle::to_double((*e.points[std::size_t(i)])[std::size_t(k)]) : 0.0;
  return out;
}

// Along one direction of a grid, using `level` on each line.
template <class F>
Grid along_v(const Grid& g, F level) {
  Grid out;
  for (Index i = 0; i < g.nu; ++i) {
    PointArray row(g.nv, g.dim);
    std::copy(g.point(i, 0), g.point(i, 0) + g.nv * g.dim, row.coords.begin());
    PointArray r = level(row);
    if (i == 0) out = Grid(g.nu, r.count, g.dim);
    std::copy(r.coords.begin(), r.coords.end(), out.point(i, 0));
  }
  return out;
}
Grid transpose(const Grid& g) {
  Grid t(g.nv, g.nu, g.dim);
  for (Index i = 0; i < g.nu; ++i)
    for (Index j = 0; j < g.nv; ++j) std::copy(g.point(i, j), g.point(i, j) + g.dim, t.point(j, i));
  return t;
}

struct SurfaceCase {
  int du, dv;
  bool periodic_u, periodic_v, rational;
  Multiplicity pol;
};

void run_case(const SurfaceCase& sc, std::mt19937_64& rng, bool use_oracle) {
  RandomKnots ku, kv;
  ku.degree = sc.du;
  kv.degree = sc.dv;
  ku.periodic = sc.periodic_u;
  kv.periodic = sc.periodic_v;
  ku.points = sc.du + 3 + Index(rng() % 3);
  kv.points = sc.dv + 4 + Index(rng() % 3);
  ku.max_multiplicity = sc.du;
  kv.max_multiplicity = sc.dv;
  ku.clamped = rng() % 2;
  ku.min_interval = kv.min_interval = 0.01;
  ku.max_interval = kv.max_interval = 10;
  Surface s;
  s.u = random_direction(rng, ku);
  s.v = random_direction(rng, kv);
  s.points = Grid(s.u.point_count(), s.v.point_count(), 3);
  std::uniform_real_distribution<double> x(-5, 5), w(0.3, 3);
  for (auto& c : s.points.coords) c = x(rng);
  if (sc.rational)
    for (Index i = 0; i < s.points.nu * s.points.nv; ++i) s.weights.push_back(w(rng));
  SubdivideOptions opt;
  opt.level.multiplicity = sc.pol;
  Surface out = subdivide(s, opt);
  // Reference: the curve algorithm (or the oracle) along v on every row, then along u.
  Grid h = sc.rational ? to_homogeneous(s.points, s.weights) : s.points;
  auto level_for = [&](const Direction& dir) {
    return [&, dir](const PointArray& line) {
      if (use_oracle && !dir.periodic) return oracle_level(dir, line, sc.pol);
      SubdivideOptions one;
      one.level.multiplicity = sc.pol;
      Curve c;
      c.knots = dir;
      c.points = line;
      return subdivide(c, one).points;
    };
  };
  Grid ref = transpose(along_v(transpose(along_v(h, level_for(s.v))), level_for(s.u)));
  Grid got = sc.rational ? to_homogeneous(out.points, out.weights) : out.points;
  ASSERT_EQ(got.nu, ref.nu);
  ASSERT_EQ(got.nv, ref.nv);
  double size = 0;
  for (double c : h.coords) size = std::max(size, std::abs(c));
  double err = 0;
  for (std::size_t k = 0; k < got.coords.size(); ++k) err = std::max(err, std::abs(got.coords[k] - ref.coords[k]));
  EXPECT_LT(err / size, 1e-12) << "degrees " << sc.du << "," << sc.dv << " periodic " << sc.periodic_u
                               << sc.periodic_v << " rational " << sc.rational << " " << to_string(sc.pol);
  EXPECT_EQ(out.u.point_count(), got.nu);
  EXPECT_EQ(out.v.point_count(), got.nv);
}

TEST(Surface, OpenClampedAndUnclamped_MatchOracleAlongUThenV) {
  std::mt19937_64 rng(1);
  for (int du = 1; du <= 5; ++du)
    for (int dv = 1; dv <= 5; ++dv)
      for (auto pol : {Multiplicity::preserve, Multiplicity::grow, Multiplicity::filter})
        run_case({du, dv, false, false, (du + dv) % 3 == 0, pol}, rng, true);
}

TEST(Surface, TubesAndTori_MatchTheCurveKernelOnEveryRowAndColumn) {
  std::mt19937_64 rng(2);
  for (int du = 1; du <= 4; ++du)
    for (int dv = 1; dv <= 4; ++dv)
      for (auto per : {std::pair{true, false}, std::pair{false, true}, std::pair{true, true}})
        for (auto pol : {Multiplicity::preserve, Multiplicity::grow})
          run_case({du, dv, per.first, per.second, du == dv, pol}, rng, true);
}

TEST(Surface, OrderOfDirections_DoesNotMatter) {
  std::mt19937_64 rng(3);
  Surface s;
  RandomKnots k;
  k.degree = 3;
  k.points = 7;
  s.u = random_direction(rng, k);
  k.degree = 2;
  k.points = 6;
  s.v = random_direction(rng, k);
  s.points = Grid(7, 6, 3);
  for (auto& c : s.points.coords) c = double(rng() % 1000) / 100;
  Surface t;
  t.u = s.v;
  t.v = s.u;
  t.points = transpose(s.points);
  Surface a = subdivide(s), b = subdivide(t);
  Grid bt = transpose(b.points);
  for (std::size_t i = 0; i < a.points.coords.size(); ++i)
    EXPECT_NEAR(a.points.coords[i], bt.coords[i], 1e-12);
}

TEST(Surface, Threads_SameResultBitForBit) {
  std::mt19937_64 rng(4);
  for (int case_no = 0; case_no < 12; ++case_no) {
    Surface s;
    RandomKnots k;
    k.degree = 1 + case_no % 5;
    k.points = 40 + case_no;
    k.periodic = case_no % 3 == 1;
    s.u = random_direction(rng, k);
    k.degree = 1 + (case_no + 2) % 5;
    k.points = 33;
    k.periodic = case_no % 4 == 2;
    s.v = random_direction(rng, k);
    s.points = Grid(40 + case_no, 33, 3);
    for (auto& c : s.points.coords) c = double(rng() % 100000) / 1000;
    if (case_no % 2) s.weights.assign(s.points.coords.size() / 3, 1.25);
    SubdivideOptions one;
    one.levels = 2;
    const Surface a = subdivide(s, one);
    for (int t : {2, 3, 8}) {
      SubdivideOptions many = one;
      many.threads = t;
      const Surface b = subdivide(s, many);
      ASSERT_EQ(a.points.coords, b.points.coords) << "case " << case_no << ", " << t << " threads";
      EXPECT_EQ(a.weights, b.weights);
      EXPECT_EQ(a.u.intervals, b.u.intervals);
      EXPECT_EQ(a.v.intervals, b.v.intervals);
    }
    const TensorLevel p1 = plan_tensor_level(s.u, s.v, {}, 1), p2 = plan_tensor_level(s.u, s.v, {}, 2);
    EXPECT_EQ(p1.su.band_weight, p2.su.band_weight);
    EXPECT_EQ(p1.sv.band_weight, p2.sv.band_weight);
  }
  // An error in the direction planned on the second thread reaches the caller.
  Direction bad;
  bad.degree = 3;
  bad.intervals = {1.0, -1.0, 1.0, 1.0, 1.0, 1.0};
  EXPECT_THROW(plan_tensor_level(Direction::uniform(3, 8, false, true), bad, {}, 2), InputError);
}

TEST(Surface, BadGrids_AreRejectedWithTheElement) {
  Surface s;
  s.u = Direction::uniform(3, 5, false);
  s.v = Direction::uniform(3, 5, false);
  s.points = Grid(5, 4, 3);
  EXPECT_THROW(subdivide(s), InputError);
  s.points = Grid(5, 5, 3);
  s.weights.assign(25, 1.0);
  s.weights[7] = 0;
  try {
    subdivide(s);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("weight [1][2]"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace nurbsub::test
