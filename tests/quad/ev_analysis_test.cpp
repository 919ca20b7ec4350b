// Eigen-analysis of the subdivision matrix around an isolated extraordinary vertex (EXTRAORDINARY.md
// Section 3), uniform knots: the map from the R-ring neighbourhood (1 + n R (R + 1) points, read off
// by position, sector by sector) to the same neighbourhood one level finer.
// - catmull-clark: lambda equals the closed form (5 + cos(2 pi/n) + cos(pi/n) sqrt(18 + 2 cos(2 pi/n))) / 16;
// - bounded-curvature (Table 1/2, with the valence-3 stage): lambda^2 = mu0 = mu2 to the tables'
//   precision, i.e. lambda^2 appears among the eigenvalues 3 times, once in block 0 (rotation-
//   invariant eigenvectors), and at n = 5 lambda is the paper's value;
// - unmodified: it does not (negative control).
#include <Eigen/Dense>

#include "quad_support.hpp"

namespace nurbsub::test {
namespace {

// Vertex at position (i, j) of sector k around vertex x: sector k is the quad block between the
// k-th and (k+1)-th edge out of x (rotation order from x's vertex halfedge), (i, 0) along the k-th.
// The vertex at position (i, j) is the first vertex of the block's cell halfedge b(i, j):
// b(0, 0) = the k-th halfedge out of x, b(i + 1, j) = the straight continuation of b(i, j),
// b(i, j + 1) = the bottom halfedge of the cell above.
std::vector<Index> neighbourhood(const PolyTopology& t, Index x, int R) {
  std::vector<Index> out{x};
  Index h0 = t.vertex_halfedge[x], x_k = h0;
  do {
    for (int i = 1; i <= R; ++i)
      for (int j = 0; j <= R; ++j) {
        Index b = x_k;
        for (int a = 0; a < i; ++a) b = t.next(t.twin[t.next(b)]);
        for (int a = 0; a < j; ++a) b = t.twin[t.next(t.next(b))];
        out.push_back(t.from[b]);
      }
    x_k = t.rotate(x_k);
  } while (x_k != h0);
  return out;
}

struct Spectrum {
  bool closed = false;  // every row of the neighbourhood reads only the neighbourhood
  std::vector<double> values;  // real parts, by decreasing modulus
  std::vector<double> block0;  // real eigenvalues whose eigenvector is invariant under rotation
};

// `mesh`'s vertex x must have its R-ring regular apart from x itself.
Spectrum spectrum(const Mesh& mesh, Index x, int degree, const std::shared_ptr<const EvRule>& rule, int R) {
  const PolyTopology t = topology_from_mesh(mesh);
  const QuadLevel L = plan_quad_level(mesh, {.levels = 1, .degree = degree, .ev_rule = rule});
  const auto M = quad_level_matrix(L);
  const std::vector<Index> coarse = neighbourhood(t, x, R), fine = neighbourhood(L.output, x, R);
  const Index s = Index(coarse.size());
  EXPECT_EQ(s, 1 + t.valence[std::size_t(x)] * R * (R + 1));
  Eigen::MatrixXd S = Eigen::MatrixXd::Zero(s, s);
  Spectrum sp;
  sp.closed = true;
  for (Index a = 0; a < s; ++a) {
    double inside = 0;
    for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(M, fine[std::size_t(a)]); it; ++it) {
      const auto at = std::find(coarse.begin(), coarse.end(), Index(it.col()));
      if (at == coarse.end()) {
        if (std::abs(it.value()) > 1e-15) sp.closed = false;
        continue;
      }
      S(a, at - coarse.begin()) += it.value();
      inside += it.value();
    }
  }
  Eigen::EigenSolver<Eigen::MatrixXd> es(S);
  std::vector<std::complex<double>> ev(es.eigenvalues().begin(), es.eigenvalues().end());
  std::sort(ev.begin(), ev.end(), [](auto a, auto b) { return std::abs(a) > std::abs(b); });
  for (auto z : ev) sp.values.push_back(z.real());
  // Block 0 (frequency 0): the eigenvector is unchanged by turning the sectors one step.
  const int n = t.valence[std::size_t(x)];
  const Index per = R * (R + 1);
  for (Index q = 0; q < s; ++q) {
    const auto z = es.eigenvalues()[q];
    if (std::abs(z.imag()) > 1e-12) continue;
    const Eigen::VectorXcd v = es.eigenvectors().col(q);
    Eigen::VectorXcd w(s);
    w[0] = v[0];
    for (Index k = 0; k < n; ++k)
      for (Index i = 0; i < per; ++i) w[1 + ((k + 1) % n) * per + i] = v[1 + k * per + i];
    if ((w - v).norm() <= 1e-8 * v.norm()) sp.block0.push_back(z.real());
  }
  return sp;
}

// Linear subdivision spreads extraordinary vertices apart: after `levels` of it they are
// 2^levels edges from each other.
Mesh spread(const Poly& p, int levels) {
  return subdivide_quad_mesh(to_mesh(p), {.levels = levels, .degree = 1, .ev_rule = unmodified_rule()});
}

Index vertex_of_valence(const Mesh& m, int n) {
  for (auto v : m.vertices())
    if (int(m.valence(v)) == n) return v.idx();
  return -1;
}

int count_near(const std::vector<double>& v, double target, double rel) {
  int c = 0;
  for (double x : v) c += std::abs(x - target) <= rel * target;
  return c;
}

TEST(QuadEvAnalysis, CatmullClark_SubdominantEigenvalueIsTheClosedForm) {
  for (int n : {3, 5, 6, 8}) {
    const Mesh m = n == 3 ? spread(cube(1), 3) : spread(spinning_top(n, 3, 1), 3);
    const Index x = vertex_of_valence(m, n);
    ASSERT_GE(x, 0);
    const Spectrum sp = spectrum(m, x, 3, catmull_clark_rule(), 2);
    ASSERT_TRUE(sp.closed);
    const double c2 = std::cos(2 * kPi / n), c1 = std::cos(kPi / n);
    const double lambda = (5 + c2 + c1 * std::sqrt(18 + 2 * c2)) / 16;
    EXPECT_NEAR(sp.values[0], 1.0, 1e-12) << "n " << n;
    EXPECT_NEAR(sp.values[1], lambda, 1e-12) << "n " << n;
    EXPECT_NEAR(sp.values[2], lambda, 1e-12) << "n " << n;
  }
}

TEST(QuadEvAnalysis, BoundedCurvature_LambdaSquaredIsMu0AndMu2) {
  const std::vector<double> lambda5{0.626192, 0.591807, 0.584576, 0.580875};  // d = 3, 5, 7, 9
  for (int n : {3, 5, 6, 8})
    for (int d : {3, 5, 7, 9}) {
      SCOPED_TRACE("n " + std::to_string(n) + ", d " + std::to_string(d));
      const Mesh m = n == 3 ? spread(cube(1), 4) : spread(spinning_top(n, 3, 1), 4);
      const Index x = vertex_of_valence(m, n);
      const int R = std::max(2, (d - 1) / 2);
      const Spectrum sp = spectrum(m, x, d, bounded_curvature_rule(), R);
      ASSERT_TRUE(sp.closed);
      EXPECT_NEAR(sp.values[0], 1.0, 1e-12);
      const double lambda = sp.values[1];
      EXPECT_NEAR(sp.values[2], lambda, 1e-9);
      if (n == 5) {
        EXPECT_NEAR(lambda, lambda5[std::size_t((d - 3) / 2)], 2e-5);
      }
      // mu0 (in block 0) and mu2 (frequencies 2 and n - 2, a pair) equal lambda^2: three
      // eigenvalues at lambda^2, one of them in block 0. Nothing else in block 0 lies between
      // lambda^2 and 1.
      const double l2 = lambda * lambda;
      EXPECT_GE(count_near(sp.values, l2, 2e-3), 3)
          << "lambda " << lambda << ", next " << sp.values[3] << " " << sp.values[4] << " " << sp.values[5];
      EXPECT_GE(count_near(sp.block0, l2, 2e-3), 1) << "mu0";
      for (double b : sp.block0) {
        if (b < 1 - 1e-9) {
          EXPECT_LE(b, l2 * (1 + 2e-3)) << "block 0 eigenvalue above lambda^2";
        }
      }
    }
}

TEST(QuadEvAnalysis, Unmodified_IsNotBoundedCurvature) {
  const Mesh m = spread(spinning_top(5, 3, 1), 3);
  const Spectrum sp = spectrum(m, vertex_of_valence(m, 5), 3, unmodified_rule(), 2);
  ASSERT_TRUE(sp.closed);
  EXPECT_LT(count_near(sp.values, sp.values[1] * sp.values[1], 2e-3), 3);
}

}  // namespace
}  // namespace nurbsub::test
