// The subdivision matrix and its eigen-structure against closed forms and published values
// (docs/spec/quad-meshes.md §3), and against the quad path it is read from.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <limits>
#include <random>
#include <sstream>

#include <Eigen/Eigenvalues>

#include "nurbsub/analysis/characteristic_map.hpp"
#include "nurbsub/analysis/subdivision_matrix.hpp"
#include "nurbsub/analysis/text.hpp"
#include "nurbsub/kernel/errors.hpp"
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

// The whole 1-ring matrix of Catmull-Clark, entry by entry, against its rational closed form
// (v' = (4n - 7)/(4n) v + 3/(2n^2) sum e + 1/(4n^2) sum f; edge point 3/8 v + 3/8 e_k + (e_k-1 +
// e_k+1 + f_k-1 + f_k)/16; face point (v + e_k + f_k + e_k+1)/4): the double weights are the
// exact rationals to rounding.
TEST(AnalysisMatrix, CatmullClarkMatrixIsTheRationalClosedForm) {
  for (int n = 3; n <= 30; ++n) {
    SCOPED_TRACE("n " + std::to_string(n));
    const SubdivisionMatrix m = matrix(3, n, catmull_clark_rule());
    Eigen::MatrixXd want = Eigen::MatrixXd::Zero(1 + 2 * n, 1 + 2 * n);
    auto e = [&](int k) { return 1 + 2 * ((k % n + n) % n); };
    auto f = [&](int k) { return 2 + 2 * ((k % n + n) % n); };
    want(0, 0) = (4.0 * n - 7) / (4.0 * n);
    for (int k = 0; k < n; ++k) {
      want(0, e(k)) = 3.0 / (2.0 * n * n);
      want(0, f(k)) = 1.0 / (4.0 * n * n);
      want(e(k), 0) = 3.0 / 8;
      want(e(k), e(k)) = 3.0 / 8;
      want(e(k), e(k - 1)) += 1.0 / 16;
      want(e(k), e(k + 1)) += 1.0 / 16;
      want(e(k), f(k - 1)) += 1.0 / 16;
      want(e(k), f(k)) += 1.0 / 16;
      want(f(k), 0) = 0.25;
      want(f(k), e(k)) += 0.25;
      want(f(k), f(k)) += 0.25;
      want(f(k), e(k + 1)) += 0.25;
    }
    // Rounding: the normalising sums run over 4n contributions.
    EXPECT_LE((m.S - want).cwiseAbs().maxCoeff(), (4 + n) * std::numeric_limits<double>::epsilon());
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

// Cashman et al. 2009 Tables 1 and 2 (the bounded-curvature rule) give lambda^2 = mu0 = mu2 to
// the tables' 4-5 digits, and at n = 5 the paper's lambda.
TEST(AnalysisMatrix, BoundedCurvatureTablesGiveLambdaSquared) {
  const std::array<double, 4> lambda5{0.626192, 0.591807, 0.584576, 0.580875};
  for (int d : {3, 5, 7, 9})
    for (int n : {3, 5, 6, 8, 20}) {
      SCOPED_TRACE("d " + std::to_string(d) + ", n " + std::to_string(n));
      const SubdivisionMatrix m = matrix(d, n, bounded_curvature_rule());
      EXPECT_LE(m.outside_weight, 1e-14);
      EXPECT_LE(m.row_sum_error, 1e-13);
      const EvSpectrum sp = ev_spectrum(m);
      const double l2 = sp.lambda * sp.lambda;
      EXPECT_NEAR(sp.mu0, l2, 6e-4 * l2);
      EXPECT_NEAR(sp.mu2, l2, 6e-4 * l2);
      // Nothing but 1 and lambda above lambda^2 (up to the tables' precision).
      for (const auto& z : sp.values)
        if (std::abs(z) < sp.lambda * (1 - 1e-9)) {
          EXPECT_LE(std::abs(z), l2 * (1 + 6e-4));
        }
      if (n == 5) {
        EXPECT_NEAR(sp.lambda, lambda5[std::size_t((d - 3) / 2)], 6e-7);
      }
    }
}

// The unmodified per-face rules at n = 5, d = 5: lambda 0.555160 (docs/spec/quad-meshes.md §4,
// against 0.560247 for the uniform primal scheme), and no bounded curvature.
TEST(AnalysisMatrix, UnmodifiedIsNotBoundedCurvature) {
  const EvSpectrum sp = ev_spectrum(matrix(5, 5, unmodified_rule()));
  EXPECT_NEAR(sp.lambda, 0.555160, 6e-7);
  EXPECT_GT(std::abs(sp.residual0()) + std::abs(sp.residual2()), 1e-2 * sp.lambda * sp.lambda);
}

TEST(AnalysisMatrix, SizesRowSumsAndRotation) {
  struct Case {
    int d, n, rings;
    std::shared_ptr<const EvRule> rule;
    Index size;
  };
  const std::vector<Case> cases{
      {3, 3, 0, catmull_clark_rule(), 7},        {3, 3, 0, bounded_curvature_rule(), 19},
      {5, 7, 0, unmodified_rule(), 1 + 7 * 6},   {7, 5, 0, bounded_curvature_rule(), 1 + 5 * 12},
      {3, 5, 3, catmull_clark_rule(), 1 + 5 * 12}, {15, 4, 0, unmodified_rule(), 1 + 4 * 56},
      {4, 5, 0, unmodified_rule(), 20},          {8, 6, 0, unmodified_rule(), 6 * 16},
      {6, 3, 2, unmodified_rule(), 3 * 9}};
  for (const auto& c : cases) {
    SCOPED_TRACE("d " + std::to_string(c.d) + ", n " + std::to_string(c.n) + ", " + c.rule->name());
    const SubdivisionMatrix m = matrix(c.d, c.n, c.rule, c.rings);
    EXPECT_EQ(m.size(), c.size);
    EXPECT_LE(m.outside_weight, 1e-14);
    EXPECT_LE(m.row_sum_error, 1e-13);
    const Eigen::MatrixXd Q = rotation_matrix(m);
    EXPECT_LE((m.S * Q - Q * m.S).cwiseAbs().maxCoeff(), 1e-14);
    EXPECT_GE(m.S.minCoeff(), -1e-15);  // the per-face rules are convex
  }
}

// Too few rings: the neighbourhood's rows read points outside it, which is found, not assumed.
TEST(AnalysisMatrix, NonInvariantNeighbourhoodIsRefused) {
  EXPECT_THROW(matrix(5, 5, unmodified_rule(), 1), InputError);
  EXPECT_THROW(matrix(3, 3, bounded_curvature_rule(), 1), InputError);
  EXPECT_THROW(matrix(3, 2, unmodified_rule()), InputError);
  // Neighbourhoods too large for a dense analysis: refused before anything is built.
  EXPECT_THROW(matrix(63, 64, unmodified_rule()), ResourceError);
}

// The blocks hold every eigenvalue of the whole matrix, with multiplicity.
TEST(AnalysisMatrix, BlocksGiveTheWholeSpectrum) {
  for (const auto& [d, n] : std::vector<std::pair<int, int>>{{5, 5}, {3, 6}, {4, 5}, {7, 3}}) {
    SCOPED_TRACE("d " + std::to_string(d) + ", n " + std::to_string(n));
    const SubdivisionMatrix m = matrix(d, n, d % 2 ? bounded_curvature_rule() : unmodified_rule());
    const EvSpectrum sp = ev_spectrum(m);
    Eigen::EigenSolver<Eigen::MatrixXd> es(m.S);
    std::vector<std::complex<double>> all(es.eigenvalues().begin(), es.eigenvalues().end());
    ASSERT_EQ(all.size(), sp.values.size());
    // Every block eigenvalue is matched by a distinct eigenvalue of S.
    std::vector<char> used(all.size(), 0);
    for (const auto& z : sp.values) {
      std::size_t best = 0;
      double bd = 1e300;
      for (std::size_t i = 0; i < all.size(); ++i)
        if (!used[i] && std::abs(all[i] - z) < bd) {
          bd = std::abs(all[i] - z);
          best = i;
        }
      used[best] = 1;
      EXPECT_LE(bd, 1e-6) << z;  // defective eigenvalues (0) are sensitive
    }
  }
}

// The matrix is the quad path's level: on the sector mesh with random points, S times the
// neighbourhood's points are points of subdivide_quad_mesh's output (found by position).
TEST(AnalysisMatrix, EqualsTheQuadPathLevel) {
  struct Case {
    int d, n;
    std::shared_ptr<const EvRule> rule;
  };
  for (const auto& c : std::vector<Case>{{3, 5, catmull_clark_rule()},
                                         {5, 6, bounded_curvature_rule()},
                                         {3, 3, bounded_curvature_rule()},
                                         {7, 7, unmodified_rule()},
                                         {4, 5, unmodified_rule()}}) {
    SCOPED_TRACE("d " + std::to_string(c.d) + ", n " + std::to_string(c.n));
    const SubdivisionMatrix ref = matrix(c.d, c.n, c.rule);
    SectorMesh sm = sector_mesh(c.n, ref.spread_levels);
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(-0.05, 0.05);
    for (auto& p : sm.points)
      for (auto& x : p) x += u(rng);
    const SubdivisionMatrix m = subdivision_matrix(sm, {.degree = c.d, .valence = c.n, .rule = c.rule});
    ASSERT_LE(m.outside_weight, 1e-14);
    Mesh coarse = mesh_from_topology(sm.topology, sm.points);
    std::vector<Index> nb;
    if (c.d % 2) {
      nb = ev_neighbourhood(sm.topology, sm.topology.vertex_halfedge[std::size_t(sm.ev)], m.rings);
    } else {
      // Even degree: the matrix reads the neighbourhood of the n-gon after one level.
      coarse = subdivide_quad_mesh(coarse, {.levels = 1, .degree = c.d, .ev_rule = c.rule, .boundary = std::nullopt});
      const PolyTopology t1 = topology_from_mesh(coarse);
      Index first = -1;
      for (Index f = 0; f < t1.face_count(); ++f)
        if (t1.face_size(f) == c.n) first = t1.first_halfedge(f);
      ASSERT_GE(first, 0);
      nb = face_neighbourhood(t1, first, m.rings);
    }
    const Mesh fine = subdivide_quad_mesh(coarse, {.levels = 1, .degree = c.d, .ev_rule = c.rule, .boundary = std::nullopt});
    Eigen::MatrixXd P(m.size(), 3);
    for (Index a = 0; a < m.size(); ++a)
      for (int k = 0; k < 3; ++k) P(a, k) = coarse.point(Mesh::VertexHandle(int(nb[std::size_t(a)])))[k];
    const Eigen::MatrixXd F = m.S * P;
    double worst = 0;
    for (Index a = 0; a < F.rows(); ++a) {
      double best = 1e300;
      for (auto v : fine.vertices()) {
        const auto& q = fine.point(v);
        best = std::min(best, std::hypot(q[0] - F(a, 0), q[1] - F(a, 1), q[2] - F(a, 2)));
      }
      worst = std::max(worst, best);
    }
    EXPECT_LE(worst, 1e-13);
  }
}

// Convergence over levels of the quad path, towards the limit point given by the stencil
// (Catmull-Clark: the closed form; bounded curvature d = 5: the library's left eigenvector).
// The neighbourhood's distance to the limit decays like lambda^L; the EV's own point like
// mu0^L (the eigenvectors of lambda vanish at the centre), which for bounded curvature is
// lambda^(2L).
struct Decay {
  std::vector<double> ev, ring;
};
Decay decay(int d, int n, const std::shared_ptr<const EvRule>& rule, const Eigen::VectorXd& stencil,
            int rings, int spread, int levels) {
  SectorMesh sm = sector_mesh(n, spread);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-0.1, 0.1);
  for (auto& p : sm.points)
    for (auto& x : p) x += u(rng);
  const std::vector<Index> nb = ev_neighbourhood(sm.topology, sm.topology.vertex_halfedge[std::size_t(sm.ev)], rings);
  Eigen::Vector3d limit = Eigen::Vector3d::Zero();
  for (std::size_t a = 0; a < nb.size(); ++a)
    limit += stencil[Index(a)] * Eigen::Map<const Eigen::Vector3d>(sm.points[std::size_t(nb[a])].data());
  Mesh mesh = mesh_from_topology(sm.topology, sm.points);
  Decay out;
  for (int L = 0; L <= levels; ++L) {
    auto at = [&](Index v) {
      const auto& q = mesh.point(Mesh::VertexHandle(int(v)));
      return (Eigen::Vector3d(q[0], q[1], q[2]) - limit).norm();
    };
    out.ev.push_back(at(sm.ev));
    const PolyTopology t = topology_from_mesh(mesh);
    double far = 0;
    for (Index v : ev_neighbourhood(t, t.vertex_halfedge[std::size_t(sm.ev)], 1)) far = std::max(far, at(v));
    out.ring.push_back(far);
    if (L < levels) mesh = subdivide_quad_mesh(mesh, {.levels = 1, .degree = d, .ev_rule = rule, .boundary = std::nullopt});
  }
  return out;
}

TEST(AnalysisMatrix, ConvergenceOverLevelsOfTheQuadPath) {
  const int n = 5;
  const double den = double(n) * (n + 5);
  Eigen::VectorXd cc(1 + 2 * n);
  cc[0] = n * n / den;
  for (int k = 0; k < n; ++k) {
    cc[1 + 2 * k] = 4 / den;
    cc[2 + 2 * k] = 1 / den;
  }
  const EvSpectrum ccs = ev_spectrum(matrix(3, n, catmull_clark_rule()));
  const Decay a = decay(3, n, catmull_clark_rule(), cc, 1, 2, 6);
  for (int L = 4; L <= 6; ++L) {
    SCOPED_TRACE("catmull-clark, level " + std::to_string(L));
    EXPECT_NEAR(a.ring[std::size_t(L)] / a.ring[std::size_t(L - 1)], cc_lambda(n), 0.03);
    EXPECT_NEAR(a.ev[std::size_t(L)] / a.ev[std::size_t(L - 1)], ccs.mu0, 0.03);
  }
  const SubdivisionMatrix m = matrix(5, n, bounded_curvature_rule());
  const double lam = ev_spectrum(m).lambda;
  const Decay b = decay(5, n, bounded_curvature_rule(), limit_stencil(m).full, m.rings, m.spread_levels, 4);
  for (int L = 3; L <= 4; ++L) {
    SCOPED_TRACE("bounded-curvature d 5, level " + std::to_string(L));
    EXPECT_NEAR(b.ring[std::size_t(L)] / b.ring[std::size_t(L - 1)], lam, 0.05);
    EXPECT_NEAR(b.ev[std::size_t(L)] / b.ev[std::size_t(L - 1)], lam * lam, 0.03);
  }
}

// Catmull-Clark's tangent stencils: edge weights proportional to cos(2 pi k/n), face weights to
// cos(2 pi k/n) + cos(2 pi (k+1)/n), with ratio edge/face = A_n =
// 1 + cos(2 pi/n) + cos(pi/n) sqrt(2 (9 + cos(2 pi/n))) (Halstead et al. 1993).
TEST(AnalysisMatrix, CatmullClarkTangentStencil) {
  for (int n : {3, 5, 6, 8, 13}) {
    SCOPED_TRACE("n " + std::to_string(n));
    const SubdivisionMatrix m = matrix(3, n, catmull_clark_rule());
    const LimitStencil ls = limit_stencil(m);
    const double c = std::cos(2 * kPi / n);
    const double A = 1 + c + std::cos(kPi / n) * std::sqrt(2 * (9 + c));
    // A real combination of the two tangents that is the cosine one: fit by least squares.
    Eigen::MatrixXd T(m.size(), 2);
    T.col(0) = ls.tangent1;
    T.col(1) = ls.tangent2;
    Eigen::VectorXd want = Eigen::VectorXd::Zero(m.size());
    for (int k = 0; k < n; ++k) {
      want[1 + 2 * k] = A * std::cos(2 * kPi * k / n);
      want[2 + 2 * k] = std::cos(2 * kPi * k / n) + std::cos(2 * kPi * (k + 1) / n);
    }
    const Eigen::Vector2d coef = T.colPivHouseholderQr().solve(want);
    EXPECT_LE((T * coef - want).norm(), 1e-11 * want.norm());
    EXPECT_NEAR(ls.tangent1[0], 0.0, 1e-15);
  }
}

// Limit positions of a whole mesh. Catmull-Clark on a cube: the closed-form stencil (n^2, 4, 1)
// / (n (n + 5)) at every vertex of the input (valid at level 0: Catmull-Clark's 1-ring maps
// onto itself whatever the neighbours' valences).
TEST(AnalysisLimit, CatmullClarkCube) {
  std::vector<std::array<double, 3>> pts;
  for (int i = 0; i < 8; ++i) pts.push_back({double(i & 1) + 0.01 * i, double((i >> 1) & 1), double((i >> 2) & 1) - 0.02 * i});
  const Mesh cube = mesh_from_polygons(pts, {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}});
  const auto lp = limit_positions(cube, {.degree = 3, .rule = catmull_clark_rule()});
  auto P = [&](Mesh::VertexHandle h) { return Eigen::Vector3d(pts[std::size_t(h.idx())].data()); };
  for (auto vh : cube.vertices()) {
    const int v = vh.idx();
    // The 1-ring from OpenMesh: edge neighbours, and each face's corner opposite v.
    Eigen::Vector3d want = 9.0 / 24 * P(vh);
    for (auto e : cube.vv_range(vh)) want += 4.0 / 24 * P(e);
    for (auto f : cube.vf_range(vh)) {
      std::vector<Mesh::VertexHandle> c;
      for (auto fv : cube.fv_range(f)) c.push_back(fv);
      const std::size_t at = std::size_t(std::find(c.begin(), c.end(), vh) - c.begin());
      want += 1.0 / 24 * P(c[(at + 2) % 4]);
    }
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(lp[std::size_t(v)][std::size_t(c)], want[c], 1e-13) << "vertex " << v;
    EXPECT_GT((want - P(vh)).norm(), 0.05);  // the limit is not the control point
  }
}

// At valence 4 the stencil is the tensor product of the uniform B-spline's values at the knots:
// cubic (1, 4, 1)/6, quintic (1, 26, 66, 26, 1)/120, septic (1, 120, 1191, 2416, 1191, 120, 1)/5040.
TEST(AnalysisLimit, RegularStencilIsTheTensorProductOfBSplineValues) {
  const std::vector<std::vector<double>> w{{1, 4, 1}, {1, 26, 66, 26, 1}, {1, 120, 1191, 2416, 1191, 120, 1}};
  const std::vector<double> den{6, 120, 5040};
  for (std::size_t c = 0; c < 3; ++c) {
    const int d = 3 + 2 * int(c), m = (d - 1) / 2;
    const SubdivisionMatrix mat = matrix(d, 4, unmodified_rule());
    const LimitStencil ls = limit_stencil(mat);
    auto u = [&](int i) { return w[c][std::size_t(i + m)] / den[c]; };
    EXPECT_NEAR(ls.centre, u(0) * u(0), 1e-13);
    for (int k = 0; k < 4; ++k)
      for (std::size_t p = 0; p < mat.positions.size(); ++p) {
        const auto [i, j] = mat.positions[p];
        EXPECT_NEAR(ls.full[1 + k * mat.per_sector + Index(p)], u(i) * u(j), 1e-13) << "d " << d;
      }
  }
}

// Bounded curvature, d = 5, on a spinning top (valences 3, 4, 5): the quad path's points of the
// input vertices approach the computed limit positions level by level.
TEST(AnalysisLimit, QuadPathConvergesToTheLimitPositions) {
  std::vector<std::array<double, 3>> pts;
  std::vector<std::vector<int>> faces;
  const int n = 5, k = 2 * n;
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-0.1, 0.1);
  for (int r = 0; r < 3; ++r)
    for (int i = 0; i < k; ++i)
      pts.push_back({std::cos(2 * kPi * i / k) + u(rng), std::sin(2 * kPi * i / k) + u(rng), r - 1.0 + u(rng)});
  auto id = [&](int r, int i) { return r * k + (i % k); };
  for (int r = 0; r < 2; ++r)
    for (int i = 0; i < k; ++i) faces.push_back({id(r, i), id(r, i + 1), id(r + 1, i + 1), id(r + 1, i)});
  pts.push_back({0, 0, -1.8});
  pts.push_back({0, 0, 1.8});
  for (int i = 0; i < n; ++i) {
    faces.push_back({3 * k, id(0, 2 * i + 2), id(0, 2 * i + 1), id(0, 2 * i)});
    faces.push_back({3 * k + 1, id(2, 2 * i), id(2, 2 * i + 1), id(2, 2 * i + 2)});
  }
  Mesh mesh = mesh_from_polygons(pts, faces);
  const auto lp = limit_positions(mesh, {.degree = 5, .rule = bounded_curvature_rule()});
  std::vector<double> worst;
  for (int L = 0; L <= 4; ++L) {
    double far = 0;
    for (std::size_t v = 0; v < pts.size(); ++v) {
      const auto& q = mesh.point(Mesh::VertexHandle(int(v)));
      far = std::max(far, std::hypot(q[0] - lp[v][0], q[1] - lp[v][1], q[2] - lp[v][2]));
    }
    worst.push_back(far);
    if (L < 4) mesh = subdivide_quad_mesh(mesh, {.levels = 1, .degree = 5, .ev_rule = bounded_curvature_rule(), .boundary = std::nullopt});
  }
  for (int L = 1; L <= 4; ++L) EXPECT_LT(worst[std::size_t(L)], 0.75 * worst[std::size_t(L - 1)]) << "level " << L;
  EXPECT_LT(worst[4], 0.05 * worst[0]);
  EXPECT_THROW(limit_positions(mesh, {.degree = 4, .rule = nullptr}), InputError);
}

TEST(AnalysisCharacteristicMap, RegularAndInjective) {
  for (int n = 3; n <= 30; ++n) {
    const CharacteristicMap cm = characteristic_map(matrix(3, n, catmull_clark_rule()));
    EXPECT_TRUE(cm.regular && cm.injective) << "catmull-clark n " << n;
  }
  for (int d : {3, 5, 7, 9})
    for (int n : {3, 5, 6, 8, 20}) {
      const CharacteristicMap cm = characteristic_map(matrix(d, n, bounded_curvature_rule()));
      EXPECT_TRUE(cm.regular && cm.injective) << "bounded-curvature d " << d << " n " << n;
    }
  for (int d : {2, 4, 6, 8})
    for (int n : {3, 5, 7}) {
      const CharacteristicMap cm = characteristic_map(matrix(d, n, unmodified_rule()));
      EXPECT_TRUE(cm.regular && cm.injective) << "dual d " << d << " n " << n;
    }
  // Larger nets of the same eigenvectors (more rings): still regular and injective.
  for (int n : {3, 5, 12, 30}) {
    const CharacteristicMap cc = characteristic_map(matrix(3, n, catmull_clark_rule(), 4));
    EXPECT_TRUE(cc.regular && cc.injective) << "catmull-clark, 4 rings, n " << n;
    const CharacteristicMap bc = characteristic_map(matrix(5, n, bounded_curvature_rule(), 5));
    EXPECT_TRUE(bc.regular && bc.injective) << "bounded-curvature d 5, 5 rings, n " << n;
  }
}

// The map itself, from its B-spline patches (characteristic_map_patches).
TEST(AnalysisCharacteristicMap, PatchesRegularAndInjective) {
  for (int n : {3, 5, 6, 8, 12, 20, 30}) {
    const PatchCheck cc = characteristic_map_patches({.degree = 3, .valence = n, .rule = catmull_clark_rule(), .rings = 0});
    EXPECT_TRUE(cc.regular && cc.injective) << "catmull-clark n " << n << " winding " << cc.winding;
    EXPECT_EQ(cc.rings, 5);
    for (int d : {3, 5, 7}) {
      const PatchCheck bc = characteristic_map_patches({.degree = d, .valence = n, .rule = bounded_curvature_rule(), .rings = 0});
      EXPECT_TRUE(bc.regular && bc.injective) << "bounded-curvature d " << d << " n " << n << " winding " << bc.winding;
    }
  }
}

// A case the patch check rejects: valence 3 with beta = gamma = 10 (alpha 1) folds the map
// (the control net alone looks fine there, which is why the map itself is checked).
TEST(AnalysisCharacteristicMap, PatchCheckRejectsAFoldedMap) {
  const auto rule = multiplier_rule({{.valence = 3, .alpha = 1, .beta = 10, .gamma = 10}});
  const PatchCheck pc = characteristic_map_patches({.degree = 3, .valence = 3, .rule = rule, .rings = 0});
  EXPECT_FALSE(pc.regular);
  EXPECT_FALSE(pc.injective);
  EXPECT_GT(pc.samples, 0);
}

// The checks themselves: a folded cell is not regular; a net whose boundary runs round twice
// is regular but not injective.
TEST(AnalysisCharacteristicMap, ChecksCatchFoldsAndDoubleCovers) {
  CharacteristicMap cm = characteristic_map(matrix(3, 5, catmull_clark_rule()));
  ASSERT_TRUE(cm.regular && cm.injective);
  CharacteristicMap folded = cm;
  folded.points[2] = -0.2 * folded.points[2];  // a face point pulled through the centre
  check_characteristic_net(folded);
  EXPECT_FALSE(folded.regular);
  EXPECT_FALSE(folded.injective);
  // A ring of 10 quads around the origin that turns twice: each cell is fine, the boundary is
  // not simple.
  CharacteristicMap twice;
  const int q = 10;
  for (int k = 0; k < q; ++k) {
    twice.points.push_back(std::polar(1.0, 4 * kPi * k / q));
    twice.points.push_back(std::polar(2.0, 4 * kPi * k / q));
  }
  for (int k = 0; k < q; ++k) {
    const int a = 2 * k, b = 2 * ((k + 1) % q);
    twice.cells.push_back({a, b, b + 1, a + 1});
    twice.boundary.push_back(a + 1);
  }
  check_characteristic_net(twice);
  EXPECT_TRUE(twice.regular);
  EXPECT_FALSE(twice.injective);
}

// The MatrixMarket text lists every nonzero (1-based) and reads back to the same matrix.
TEST(AnalysisText, MatrixMarketRoundTrip) {
  const SubdivisionMatrix m = matrix(5, 5, bounded_curvature_rule());
  std::istringstream in(matrix_market(m));
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "%%MatrixMarket matrix coordinate real general");
  while (in.peek() == '%') std::getline(in, line);
  Index r = 0, c = 0, nnz = 0;
  in >> r >> c >> nnz;
  ASSERT_EQ(r, m.size());
  Eigen::MatrixXd back = Eigen::MatrixXd::Zero(r, c);
  for (Index k = 0; k < nnz; ++k) {
    Index i, j;
    double w;
    in >> i >> j >> w;
    back(i - 1, j - 1) = w;
  }
  EXPECT_EQ((back - m.S).cwiseAbs().maxCoeff(), 0.0);
}

}  // namespace
}  // namespace nurbsub
