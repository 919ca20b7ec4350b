// Regular meshes (tori: closed grids) through the quad path, against two independent
// references: tensor-product exact knot insertion (the GMP oracle, unwrapped periodically) and
// the grid path (subdivide on the Surface). Random interval and ratio per strip, odd degrees
// 1 .. 9, two levels (the first at the random ratios, the second at midpoints). Points are
// compared as sets (nearest point, bijection), so neither side's numbering is relied on.
#include <gmpxx.h>

#include "bspline_oracle.hpp"
#include "nurbsub/surface/surface.hpp"
#include "quad_support.hpp"

namespace nurbsub::test {
namespace {

using Q = mpq_class;

// Rows of one period of the periodic refinement: refined point K (K = 0 .. levels' count - 1,
// point 0 at the knot of input point 0) = sum_a M[K][a] P_a. `ratios[l]` are the ratios of the
// intervals at level l (empty: midpoint). Computed by exact knot insertion on the curve
// unwrapped over enough periods, its points being unit vectors.
std::vector<std::vector<Q>> periodic_rows(const std::vector<double>& h0, int d,
                                          const std::vector<std::vector<double>>& ratios) {
  const int n = int(h0.size()), m = (d - 1) / 2;
  const int reach = (d + 2 + n - 1) / n + 1;  // periods on each side
  const int W = 2 * reach + 1, N = W * n;
  // Exact intervals per level (one period) and the new knots per interval.
  std::vector<Q> h;
  for (double x : h0) h.push_back(oracle::to_mpq(x));
  std::vector<std::vector<Q>> split_at;  // per level: offset of the new knot in each interval
  for (std::size_t l = 0; l < ratios.size(); ++l) {
    std::vector<Q> at, nh;
    for (std::size_t c = 0; c < h.size(); ++c) {
      const Q r = ratios[l].empty() ? Q(1, 2) : oracle::to_mpq(ratios[l][c]);
      at.push_back(r * h[c]);
      nh.push_back(r * h[c]);
      nh.push_back(h[c] - r * h[c]);
    }
    split_at.push_back(at);
    h = nh;
  }
  auto hh = [&](int c) { return oracle::to_mpq(h0[std::size_t(((c % n) + n) % n)]); };
  // Standard knots: t_k is the knot of unwrapped point k - m - 1 (odd degree: a point sits on
  // its knot), unwrapped point `base` (input point 0 of the middle period) at 0.
  const int base = reach * n;
  std::vector<Q> t(std::size_t(N + d + 1));
  t[std::size_t(base + m + 1)] = 0;
  for (int k = base + m + 2; k <= N + d; ++k) t[std::size_t(k)] = t[std::size_t(k - 1)] + hh(k - 1 - m - 1);
  for (int k = base + m; k >= 0; --k) t[std::size_t(k)] = t[std::size_t(k + 1)] - hh(k - m - 1);
  oracle::Curve<Q> c;
  c.degree = d;
  c.knots = t;
  for (int i = 0; i < N; ++i) {
    oracle::Point<Q> e(std::size_t(n), Q(0));
    e[std::size_t(i % n)] = 1;
    c.points.push_back(e);
  }
  // Every level's new knots, in every period inside the domain.
  Q period = 0;
  for (int a = 0; a < n; ++a) period += hh(a);
  std::vector<Q> cur;  // knots of one period at the current level, from 0
  {
    Q x = 0;
    for (int a = 0; a < n; ++a) {
      cur.push_back(x);
      x += hh(a);
    }
  }
  std::vector<Q> cur_h;
  for (int a = 0; a < n; ++a) cur_h.push_back(hh(a));
  for (std::size_t l = 0; l < split_at.size(); ++l) {
    std::vector<Q> ins, next, next_h;
    for (std::size_t q = 0; q < cur.size(); ++q) {
      ins.push_back(cur[q] + split_at[l][q]);
      next.push_back(cur[q]);
      next.push_back(cur[q] + split_at[l][q]);
      next_h.push_back(split_at[l][q]);
      next_h.push_back(cur_h[q] - split_at[l][q]);
    }
    std::vector<Q> all;
    for (int w = -reach; w <= reach; ++w)
      for (const Q& s : ins) {
        const Q x = s + w * period;
        if (x >= c.knots[std::size_t(d)] && x <= c.knots[std::size_t(int(c.points.size()))]) all.push_back(x);
      }
    c = oracle::insert_knots(c, all);
    cur = next;
    cur_h = next_h;
  }
  // Refined point I is centred on knot t'_{I+m+1}; one period from knot 0.
  std::vector<std::vector<Q>> rows(cur.size());
  for (std::size_t I = 0; I < c.points.size(); ++I) {
    const Q& centre = c.knots[I + std::size_t(m) + 1];
    for (std::size_t K = 0; K < cur.size(); ++K)
      if (centre == cur[K]) rows[K] = c.points[I];
  }
  for (auto& r : rows) EXPECT_EQ(int(r.size()), n) << "a refined point of the period is missing";
  return rows;
}

struct Case {
  int nu = 7, nv = 8, degree = 3;
  std::vector<double> iu, iv, ru, rv;
  Poly poly;
};

Case random_case(int d, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  Case c;
  c.degree = d;
  c.poly = torus(c.nu, c.nv, seed);
  auto interval = [&] { return std::exp(std::log(0.1) + unit(rng) * std::log(100.0)); };
  for (int i = 0; i < c.nu; ++i) c.iu.push_back(interval());
  for (int j = 0; j < c.nv; ++j) c.iv.push_back(interval());
  for (int i = 0; i < c.nu; ++i) c.ru.push_back(0.2 + 0.6 * unit(rng));
  for (int j = 0; j < c.nv; ++j) c.rv.push_back(0.2 + 0.6 * unit(rng));
  return c;
}

// The torus as a mesh with its knot data: the u edge from (i, j) to (i+1, j) carries iu[i]
// with ratio ru[i] from (i, j); likewise v.
Mesh case_mesh(const Case& c) {
  Mesh mesh = to_mesh(c.poly);
  auto vh = [&](int i, int j) {
    return Mesh::VertexHandle(((i % c.nu) + c.nu) % c.nu * c.nv + ((j % c.nv) + c.nv) % c.nv);
  };
  std::vector<double> iv(mesh.n_edges(), -1.0);
  for (int i = 0; i < c.nu; ++i)
    for (int j = 0; j < c.nv; ++j) {
      iv[std::size_t(mesh.edge_handle(mesh.find_halfedge(vh(i, j), vh(i + 1, j))).idx())] = c.iu[std::size_t(i)];
      iv[std::size_t(mesh.edge_handle(mesh.find_halfedge(vh(i, j), vh(i, j + 1))).idx())] = c.iv[std::size_t(j)];
    }
  set_edge_intervals(mesh, iv);
  for (int i = 0; i < c.nu; ++i) set_strip_ratio(mesh, mesh.find_halfedge(vh(i, 0), vh(i + 1, 0)), c.ru[std::size_t(i)]);
  for (int j = 0; j < c.nv; ++j) set_strip_ratio(mesh, mesh.find_halfedge(vh(0, j), vh(0, j + 1)), c.rv[std::size_t(j)]);
  set_degree(mesh, c.degree);
  return mesh;
}

TEST(QuadRegular, TorusRandomStrips_EqualsExactTensorKnotInsertion) {
  for (int d : {1, 3, 5, 7, 9}) {
    SCOPED_TRACE("degree " + std::to_string(d));
    const Case c = random_case(d, 100 + std::uint64_t(d));
    QuadOptions opt;
    opt.levels = 2;
    opt.ev_rule = unmodified_rule();
    const Mesh out = subdivide_quad_mesh(case_mesh(c), opt);
    const auto Mu = periodic_rows(c.iu, d, {c.ru, {}});
    const auto Mv = periodic_rows(c.iv, d, {c.rv, {}});
    ASSERT_EQ(Mu.size(), std::size_t(4 * c.nu));
    ASSERT_EQ(Mv.size(), std::size_t(4 * c.nv));
    std::vector<P3> expected;
    for (std::size_t I = 0; I < Mu.size(); ++I)
      for (std::size_t J = 0; J < Mv.size(); ++J) {
        std::array<Q, 3> acc{Q(0), Q(0), Q(0)};
        for (int a = 0; a < c.nu; ++a) {
          if (Mu[I][std::size_t(a)] == 0) continue;
          for (int b = 0; b < c.nv; ++b) {
            const Q w = Mu[I][std::size_t(a)] * Mv[J][std::size_t(b)];
            if (w == 0) continue;
            for (std::size_t k = 0; k < 3; ++k) acc[k] += w * oracle::to_mpq(c.poly.points[std::size_t(a * c.nv + b)][k]);
          }
        }
        expected.push_back({acc[0].get_d(), acc[1].get_d(), acc[2].get_d()});
      }
    const double size = bbox_diagonal(c.poly.points);
    const MatchResult r = match_points(points_of(out), expected, 1e-13 * size);
    EXPECT_TRUE(r.ok) << r.why;
    EXPECT_LE(r.max_dist, 1e-13 * size);
  }
}

TEST(QuadRegular, TorusRandomStrips_EqualsGridPath) {
  for (int d : {1, 3, 5, 7, 9}) {
    SCOPED_TRACE("degree " + std::to_string(d));
    const Case c = random_case(d, 200 + std::uint64_t(d));
    Surface s;
    s.u = Direction::periodic_from_intervals(d, c.iu);
    s.v = Direction::periodic_from_intervals(d, c.iv);
    s.points = Grid(c.nu, c.nv, 3);
    for (int i = 0; i < c.nu; ++i)
      for (int j = 0; j < c.nv; ++j)
        for (int k = 0; k < 3; ++k) s.points.point(i, j)[k] = c.poly.points[std::size_t(i * c.nv + j)][std::size_t(k)];
    // Level 1 at the strips' ratios (rows along u use the u ratios), level 2 at midpoints.
    SubdivideOptions o1;
    // The grid path takes one ratio list for both directions only when they coincide, so the
    // two directions are refined with their own ratios by planning them separately.
    const LevelPlan pu = plan_level(s.u, {.ratio = 0.5, .ratios = c.ru});
    const LevelPlan pv = plan_level(s.v, {.ratio = 0.5, .ratios = c.rv});
    Surface s1;
    s1.u = pu.output;
    s1.v = pv.output;
    s1.points = apply_tensor(compile_stencil(pu), compile_stencil(pv), s.points);
    const Surface s2 = subdivide(s1, o1);
    std::vector<P3> grid;
    for (Index i = 0; i < s2.points.nu; ++i)
      for (Index j = 0; j < s2.points.nv; ++j) grid.push_back({s2.points.point(i, j)[0], s2.points.point(i, j)[1], s2.points.point(i, j)[2]});
    QuadOptions opt;
    opt.levels = 2;
    opt.ev_rule = unmodified_rule();
    const Mesh out = subdivide_quad_mesh(case_mesh(c), opt);
    const double size = bbox_diagonal(c.poly.points);
    const MatchResult r = match_points(points_of(out), grid, 1e-15 * size);
    EXPECT_TRUE(r.ok) << r.why << " (largest distance " << r.max_dist / size << " of the size)";
    // The output's intervals are the grid path's (to rounding: the strip's split is computed
    // from its ratio as seen from either side, r h or h - (1 - r) h).
    const std::vector<double> iv = edge_intervals(out);
    std::vector<double> got(iv.begin(), iv.end()), want;
    for (double h : s2.u.intervals)
      for (Index j = 0; j < s2.points.nv; ++j) want.push_back(h);
    for (double h : s2.v.intervals)
      for (Index i = 0; i < s2.points.nu; ++i) want.push_back(h);
    std::sort(got.begin(), got.end());
    std::sort(want.begin(), want.end());
    ASSERT_EQ(got.size(), want.size());
    for (std::size_t k = 0; k < got.size(); ++k) EXPECT_NEAR(got[k], want[k], 1e-15 * want[k]);
  }
}

}  // namespace
}  // namespace nurbsub::test
