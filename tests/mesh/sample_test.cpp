// Sampling the limit surface: corners of Bezier patches, exact circles of a NURBS cylinder,
// agreement with curve evaluation along v then u, periodic sampling, plain meshes of grids.
#include <cmath>

#include "nurbsub/kernel/evaluate.hpp"
#include "nurbsub/mesh/sample.hpp"
#include "sample_meshes.hpp"
#include "support.hpp"

namespace nurbsub::test {
namespace {

void expect_point(const double* got, const double* want, int dim, double tol) {
  for (int c = 0; c < dim; ++c) EXPECT_NEAR(got[c], want[c], tol) << "coordinate " << c;
}

TEST(SampleSurface, BilinearPatch_CornersAndCentre) {
  Surface s;
  s.u = Direction::uniform(1, 2, false);
  s.v = Direction::uniform(1, 2, false);
  s.points = Grid(2, 2, 3);
  const double p[4][3] = {{0, 0, 0}, {0, 2, 1}, {3, 0, 2}, {3, 2, 7}};
  for (int k = 0; k < 4; ++k)
    for (int c = 0; c < 3; ++c) s.points.coords[std::size_t(3 * k + c)] = p[k][c];
  const Grid g = sample_surface(s, 3, 5);
  ASSERT_EQ(g.nu, 3);
  ASSERT_EQ(g.nv, 5);
  for (Index i : {0, 1})
    for (Index j : {0, 1}) EXPECT_EQ(std::vector<double>(g.point(2 * i, 4 * j), g.point(2 * i, 4 * j) + 3),
                                     std::vector<double>(s.points.point(i, j), s.points.point(i, j) + 3));
  const double centre[3] = {1.5, 1.0, 2.5};
  expect_point(g.point(1, 2), centre, 3, 1e-15);
}

TEST(SampleSurface, BicubicBezierAndNonUniformClamped_CornersInterpolated) {
  for (unsigned seed = 0; seed < 5; ++seed) {
    const Surface s = random_surface(3, 2 + int(seed % 3), 4 + seed, 5, false, false, seed % 2 == 1, 70 + seed);
    const Grid g = sample_surface(s, 7, 6);
    const Index nu = s.points.nu, nv = s.points.nv;
    expect_point(g.point(0, 0), s.points.point(0, 0), 3, 1e-12);
    expect_point(g.point(6, 0), s.points.point(nu - 1, 0), 3, 1e-12);
    expect_point(g.point(0, 5), s.points.point(0, nv - 1), 3, 1e-12);
    expect_point(g.point(6, 5), s.points.point(nu - 1, nv - 1), 3, 1e-12);
  }
}

// The surface point by curve evaluation: along v in each control row (homogeneous), then u.
std::vector<double> by_curves(const Surface& s, double tu, double tv) {
  const Grid h = s.rational() ? to_homogeneous(s.points, s.weights) : s.points;
  Curve across;
  across.knots = s.u;
  across.points = PointArray(h.nu, h.dim);
  for (Index i = 0; i < h.nu; ++i) {
    Curve row;
    row.knots = s.v;
    row.points = PointArray(h.nv, h.dim);
    for (Index j = 0; j < h.nv; ++j)
      std::copy(h.point(i, j), h.point(i, j) + h.dim, row.points.point(j));
    const std::vector<double> q = evaluate(row, tv);
    std::copy(q.begin(), q.end(), across.points.point(i));
  }
  std::vector<double> p = evaluate(across, tu);
  if (s.rational()) {
    for (int c = 0; c < s.points.dim; ++c) p[std::size_t(c)] /= p.back();
    p.pop_back();
  }
  return p;
}

TEST(SampleSurface, MatchesCurveEvaluation_OpenPeriodicRational) {
  struct Case {
    int du, dv;
    bool pu, pv, rational;
  } cases[] = {{3, 3, false, false, false}, {2, 3, true, false, true}, {3, 2, false, true, false},
               {3, 3, true, true, true},    {4, 1, true, false, false}, {2, 2, true, true, false}};
  unsigned seed = 80;
  for (const Case& c : cases) {
    const Surface s = random_surface(c.du, c.dv, 7, 6, c.pu, c.pv, c.rational, ++seed);
    const Index su = 9, sv = 8;
    const Grid g = sample_surface(s, su, sv);
    const auto [au, bu] = domain(s.u);
    const auto [av, bv] = domain(s.v);
    for (Index k = 0; k < su; ++k)
      for (Index l = 0; l < sv; ++l) {
        const double tu = c.pu ? au + (bu - au) * double(k) / double(su)
                               : au + (bu - au) * double(k) / double(su - 1);
        const double tv = c.pv ? av + (bv - av) * double(l) / double(sv)
                               : av + (bv - av) * double(l) / double(sv - 1);
        const std::vector<double> want = by_curves(s, k == su - 1 && !c.pu ? bu : tu,
                                                   l == sv - 1 && !c.pv ? bv : tv);
        expect_point(g.point(k, l), want.data(), 3, 1e-10);
      }
  }
}

TEST(SampleSurface, NurbsCylinder_PointsOnTheUnitCircle) {
  const Surface s = samples::nurbs_cylinder();
  const Grid g = sample_surface(s, 41, 5);
  for (Index k = 0; k < g.nu; ++k)
    for (Index l = 0; l < g.nv; ++l) {
      const double* p = g.point(k, l);
      EXPECT_NEAR(std::hypot(p[0], p[1]), 1.0, 1e-14);
      EXPECT_NEAR(p[2], 2.0 * double(l) / 4.0, 1e-14);
    }
}

TEST(SampleSurface, TooFewSamples) {
  const Surface s = random_surface(3, 3, 4, 4, false, true, false, 90);
  EXPECT_CONTAINS(input_error([&] { sample_surface(s, 1, 4); }), "at least 2 samples along u");
  EXPECT_CONTAINS(input_error([&] { sample_surface(s, 4, 0); }), "at least 1 samples along v");
  EXPECT_NO_THROW(sample_surface(s, 2, 1));
}

TEST(GridToPlainMesh, CountsAndErrors) {
  const Grid g(5, 4, 3);
  EXPECT_EQ(grid_to_plain_mesh(g, false, false).n_faces(), 12u);
  EXPECT_EQ(grid_to_plain_mesh(g, true, false).n_faces(), 15u);
  EXPECT_EQ(grid_to_plain_mesh(g, false, true).n_faces(), 16u);
  const Mesh torus = grid_to_plain_mesh(g, true, true);
  EXPECT_EQ(torus.n_faces(), 20u);
  EXPECT_EQ(torus.n_edges(), 40u);
  EXPECT_CONTAINS(input_error([&] { grid_to_plain_mesh(Grid(2, 2, 4), false, false); }),
                  "3D points");
  EXPECT_CONTAINS(input_error([&] { grid_to_plain_mesh(Grid(1, 5, 3), false, false); }),
                  "at least 2 points along u");
}

}  // namespace
}  // namespace nurbsub::test
