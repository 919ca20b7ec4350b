// Quad meshes with boundary (and zero intervals) on the quad path: open grids and tubes against
// the grid path (tensor-product surfaces through the curve kernel, an independent code path),
// meshes with an extraordinary vertex inside against the same neighbourhood in a closed mesh,
// and the refusals.
#include <gtest/gtest.h>

#include <cstring>
#include <functional>
#include <map>

#include "nurbsub/kernel/errors.hpp"
#include "nurbsub/mesh/grid_mesh.hpp"
#include "nurbsub/mesh/knot_properties.hpp"
#include "nurbsub/surface/surface.hpp"
#include "quad_support.hpp"

namespace nurbsub {
namespace {

// These tests are about clamped boundaries (the charted level): every level asks for them, as
// the default is now edge-only for a mesh without knot data.
QuadOptions clamped_options() {
  QuadOptions o;
  o.boundary = BoundaryRule::clamped;
  return o;
}


using test::bbox_diagonal;
using test::error_of;
using test::grid_points;
using test::match_points;
using test::MatchResult;
using test::P3;
using test::points_of;
using test::Poly;
using test::to_mesh;
using test::unit;

::testing::AssertionResult Has(const std::string& text, const std::string& part) {
  if (text.find(part) != std::string::npos) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "'" << part << "' not in: " << text;
}


// A grid nu x nv, periodic along u (a tube) or not (a rectangle): vertex i * nv + j.
Poly grid(int nu, int nv, bool tube, std::uint64_t seed) {
  Poly m;
  std::mt19937_64 rng(seed);
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      const double a = 2 * test::kPi * i / nu;
      m.points.push_back(tube ? P3{std::cos(a), std::sin(a), 0.4 * j} : P3{0.5 * i, 0.5 * j, 0.0});
      for (auto& c : m.points.back()) c += 0.2 * (unit(rng) - 0.5);
    }
  const int cu = tube ? nu : nu - 1;
  for (int i = 0; i < cu; ++i)
    for (int j = 0; j + 1 < nv; ++j) {
      const int i1 = (i + 1) % nu;
      m.faces.push_back({i * nv + j, i1 * nv + j, i1 * nv + j + 1, i * nv + j + 1});
    }
  return m;
}

// Random edge intervals of an open direction of n points, degree d: the m edges at each end 0
// (clamped), the others in [0.5, 2), with some zero intervals (double knots) inside, apart
// from each other and from the ends.
std::vector<double> open_edges(int n, int d, std::mt19937_64& rng, bool zeros) {
  const int m = (d - 1) / 2;
  std::vector<double> e(std::size_t(n - 1));
  for (auto& h : e) h = 0.5 + 1.5 * unit(rng);
  for (int k = 0; k < m; ++k) e[std::size_t(k)] = e[e.size() - 1 - std::size_t(k)] = 0.0;
  if (zeros && d >= 3)
    for (int k = m + 2; k + m + 2 < n - 1; k += 3)
      if (unit(rng) < 0.6) e[std::size_t(k)] = 0.0;
  return e;
}

std::vector<double> full_open(const std::vector<double>& edges, int d) {
  const int m = (d - 1) / 2;
  std::vector<double> iv(std::size_t(m + 1), 0.0);
  iv.insert(iv.end(), edges.begin(), edges.end());
  iv.insert(iv.end(), std::size_t(m + 1), 0.0);
  return iv;
}

// The grid or tube with per-strip intervals eu (along u) and ev (along v), as a quad mesh.
Mesh quad_mesh_of(const Poly& p, int nu, int nv, const std::vector<double>& eu,
                  const std::vector<double>& ev, int d) {
  Mesh m = to_mesh(p);
  std::vector<double> iv(m.n_edges());
  for (auto e : m.edges()) {
    const auto h = m.halfedge_handle(e, 0);
    const int a = m.from_vertex_handle(h).idx(), b = m.to_vertex_handle(h).idx();
    const int ia = a / nv, ja = a % nv, ib = b / nv, jb = b % nv;
    if (ja == jb) {  // along u: the edge from min to next
      const int i = (ib == (ia + 1) % nu) ? ia : ib;
      iv[std::size_t(e.idx())] = eu[std::size_t(i)];
    } else {
      const int j = (jb == (ja + 1) % nv) ? ja : jb;
      iv[std::size_t(e.idx())] = ev[std::size_t(j)];
    }
  }
  set_edge_intervals(m, iv);
  set_degree(m, d);
  return m;
}

Surface surface_of(const Poly& p, int nu, int nv, Direction u, Direction v) {
  Surface s;
  s.u = std::move(u);
  s.v = std::move(v);
  s.points = Grid(nu, nv, 3);
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j)
      for (int k = 0; k < 3; ++k) s.points.point(i, j)[k] = p.points[std::size_t(i * nv + j)][std::size_t(k)];
  return s;
}

// (a) Rectangles and tubes with random per-strip intervals (zero strips inside) equal the grid
// path over one and two levels, with the grid path's vertex and face counts. One level to
// 1e-15 of the size; two to 2e-15: each charted row is the whole level's product of stage
// weights (rounded once more than the grid path's stage-by-stage sums), and the second level
// starts from the first one's rounding.
TEST(QuadBoundary, OpenGridsAndTubes_EqualTheGridPath) {
  for (int levels : {1, 2})
  for (bool tube : {false, true})
    for (int d : {1, 3, 5, 7}) {
      SCOPED_TRACE(std::string(tube ? "tube" : "rectangle") + ", degree " + std::to_string(d) +
                   ", levels " + std::to_string(levels));
      const int nu = tube ? 9 + d : 8 + 2 * d, nv = 7 + 2 * d;
      std::mt19937_64 rng(1000 + std::uint64_t(d) + (tube ? 50 : 0));
      const Poly p = grid(nu, nv, tube, 7 + std::uint64_t(d));
      std::vector<double> eu;
      if (tube) {
        for (int i = 0; i < nu; ++i) eu.push_back(0.5 + 1.5 * unit(rng));
        if (d >= 3) eu[2] = eu[6] = 0.0;
      } else {
        eu = open_edges(nu, d, rng, true);
      }
      const std::vector<double> ev = open_edges(nv, d, rng, true);
      const Direction du = tube ? Direction::periodic_from_intervals(d, eu) : Direction{d, false, 0.0, full_open(eu, d)};
      const Direction dv{d, false, 0.0, full_open(ev, d)};
      SubdivideOptions so;
      so.levels = levels;
      const Surface want = subdivide(surface_of(p, nu, nv, du, dv), so);
      QuadOptions qo = clamped_options();
      qo.levels = levels;
      const Mesh got = subdivide_quad_mesh(quad_mesh_of(p, nu, nv, eu, ev, d), qo);
      EXPECT_EQ(Index(got.n_vertices()), want.points.nu * want.points.nv);
      const Index cells_u = tube ? want.points.nu : want.points.nu - 1;
      EXPECT_EQ(Index(got.n_faces()), cells_u * (want.points.nv - 1));
      const double size = bbox_diagonal(p.points);
      const MatchResult r = match_points(points_of(got), grid_points(want), 1e-15 * levels * size);
      EXPECT_TRUE(r.ok) << r.why << " (largest distance " << r.max_dist / size << " of the size)";
      // The output's intervals are the grid path's, zero strips included.
      std::vector<double> gi = edge_intervals(got), wi;
      const auto& ou = want.u.intervals;
      const auto& ov = want.v.intervals;
      const std::size_t mu = tube ? 0 : std::size_t((d - 1) / 2 + 1), mv = std::size_t((d - 1) / 2 + 1);
      for (std::size_t k = mu; k + mu < ou.size(); ++k)
        for (Index j = 0; j < want.points.nv; ++j) wi.push_back(ou[k]);
      for (std::size_t k = mv; k + mv < ov.size(); ++k)
        for (Index i = 0; i < want.points.nu; ++i) wi.push_back(ov[k]);
      std::sort(gi.begin(), gi.end());
      std::sort(wi.begin(), wi.end());
      ASSERT_EQ(gi.size(), wi.size());
      for (std::size_t k = 0; k < gi.size(); ++k) EXPECT_NEAR(gi[k], wi[k], 1e-15 * std::max(1.0, wi[k]));
    }
}

// New knots off the midpoint (a ratio per strip) on a rectangle with zero strips: one level
// against the grid path planned with the same ratios per direction.
TEST(QuadBoundary, RectangleWithStripRatios_EqualsTheGridPath) {
  for (int d : {3, 5}) {
    SCOPED_TRACE("degree " + std::to_string(d));
    const int nu = 9 + 2 * d, nv = 8 + 2 * d, m = (d - 1) / 2;
    std::mt19937_64 rng(90 + std::uint64_t(d));
    const Poly p = grid(nu, nv, false, 91 + std::uint64_t(d));
    const std::vector<double> eu = open_edges(nu, d, rng, true), ev = open_edges(nv, d, rng, true);
    Mesh mesh = quad_mesh_of(p, nu, nv, eu, ev, d);
    std::vector<double> ru(std::size_t(nu + d), 0.5), rv(std::size_t(nv + d), 0.5);
    for (int i = 0; i + 1 < nu; ++i) {
      if (eu[std::size_t(i)] == 0) continue;
      const double r = 0.2 + 0.6 * unit(rng);
      ru[std::size_t(m + 1 + i)] = r;
      set_strip_ratio(mesh, mesh.find_halfedge(Mesh::VertexHandle(i * nv), Mesh::VertexHandle((i + 1) * nv)), r);
    }
    for (int j = 0; j + 1 < nv; ++j) {
      if (ev[std::size_t(j)] == 0) continue;
      const double r = 0.2 + 0.6 * unit(rng);
      rv[std::size_t(m + 1 + j)] = r;
      set_strip_ratio(mesh, mesh.find_halfedge(Mesh::VertexHandle(j), Mesh::VertexHandle(j + 1)), r);
    }
    const Surface s = surface_of(p, nu, nv, Direction{d, false, 0.0, full_open(eu, d)},
                                 Direction{d, false, 0.0, full_open(ev, d)});
    const LevelPlan pu = plan_level(s.u, {.ratio = 0.5, .ratios = ru});
    const LevelPlan pv = plan_level(s.v, {.ratio = 0.5, .ratios = rv});
    Surface want;
    want.u = pu.output;
    want.v = pv.output;
    want.points = apply_tensor(compile_stencil(pu), compile_stencil(pv), s.points);
    const Mesh got = subdivide_quad_mesh(mesh, clamped_options());
    const double size = bbox_diagonal(p.points);
    const MatchResult r = match_points(points_of(got), grid_points(want), 1e-15 * size);
    EXPECT_TRUE(r.ok) << r.why << " (largest distance " << r.max_dist / size << " of the size)";
  }
}

// A closed mesh with zero strips (double knots) away from extraordinary vertices: a torus,
// against the periodic grid path.
TEST(QuadBoundary, TorusWithZeroStrips_EqualsTheGridPath) {
  for (int d : {3, 5, 7}) {
    SCOPED_TRACE("degree " + std::to_string(d));
    const int nu = 10 + d, nv = 9 + d;
    const Poly p = test::torus(nu, nv, 60 + std::uint64_t(d));
    std::mt19937_64 rng(70 + std::uint64_t(d));
    std::vector<double> eu, ev;
    for (int i = 0; i < nu; ++i) eu.push_back(0.5 + 1.5 * unit(rng));
    for (int j = 0; j < nv; ++j) ev.push_back(0.5 + 1.5 * unit(rng));
    eu[1] = eu[5] = ev[3] = 0.0;
    SubdivideOptions so;
    so.levels = 2;
    const Surface want = subdivide(surface_of(p, nu, nv, Direction::periodic_from_intervals(d, eu),
                                              Direction::periodic_from_intervals(d, ev)),
                                   so);
    QuadOptions qo = clamped_options();
    qo.levels = 2;
    const Mesh got = subdivide_quad_mesh(quad_mesh_of(p, nu, nv, eu, ev, d), qo);
    EXPECT_EQ(Index(got.n_vertices()), want.points.nu * want.points.nv);
    EXPECT_EQ(Index(got.n_faces()), want.points.nu * want.points.nv);
    const double size = bbox_diagonal(p.points);
    const MatchResult r = match_points(points_of(got), grid_points(want), 2e-15 * size);
    EXPECT_TRUE(r.ok) << r.why << " (largest distance " << r.max_dist / size << " of the size)";
  }
}

// Without knot data a mesh with boundary has the grid path's defaults: uniform intervals and
// clamped ends (the strips along the boundary zero), so a grid gives subdivide_mesh's points.
TEST(QuadBoundary, DefaultKnotsAreTheGridPathDefaults) {
  for (int d : {1, 3, 5, 7}) {
    SCOPED_TRACE("degree " + std::to_string(d));
    const int nu = 6 + 2 * d, nv = 5 + 2 * d;
    const Poly p = grid(nu, nv, false, 40 + std::uint64_t(d));
    Mesh m = to_mesh(p);
    SubdivideOptions so;
    const Mesh want = subdivide_mesh(m, so, MeshDefaults{d, d});
    QuadOptions qo = clamped_options();
    qo.degree = d;
    const Mesh got = subdivide_quad_mesh(m, qo);
    EXPECT_EQ(got.n_vertices(), want.n_vertices());
    EXPECT_EQ(got.n_faces(), want.n_faces());
    const double size = bbox_diagonal(p.points);
    const MatchResult r = match_points(points_of(got), points_of(want), 1e-15 * size);
    EXPECT_TRUE(r.ok) << r.why;
  }
}

// A cup: an open cylinder of 2n vertices around and `rings` rings (ring 0 the boundary),
// capped at the top by a pole of valence n (the cap ring's odd vertices have valence 3): the
// spinning top of quad_support.hpp without its bottom cap. Vertex numbering as there, the top
// pole at index rings * 2n.
Poly cup(int n, int rings, std::uint64_t seed) {
  Poly top = test::spinning_top(n, rings, seed);
  const int k = 2 * n, bottom = rings * k;
  Poly c;
  c.points.assign(top.points.begin(), top.points.begin() + bottom);
  c.points.push_back(top.points[std::size_t(bottom + 1)]);
  for (const auto& f : top.faces) {
    if (std::find(f.begin(), f.end(), bottom) != f.end()) continue;
    std::vector<int> g;
    for (int v : f) g.push_back(v == bottom + 1 ? bottom : v);
    c.faces.push_back(g);
  }
  return c;
}

using SparseRows = Eigen::SparseMatrix<double, Eigen::RowMajor>;

std::vector<P3> apply_rows(const SparseRows& M, const std::vector<P3>& pts) {
  std::vector<P3> out(std::size_t(M.rows()), P3{0, 0, 0});
  for (Index r = 0; r < M.rows(); ++r)
    for (SparseRows::InnerIterator it(M, r); it; ++it)
      for (int c = 0; c < 3; ++c) out[std::size_t(r)][std::size_t(c)] += it.value() * pts[std::size_t(it.col())][std::size_t(c)];
  return out;
}

// Every row sums to 1 and has no negative weight.
void expect_convex_rows(const SparseRows& M) {
  for (Index r = 0; r < M.rows(); ++r) {
    double sum = 0;
    for (SparseRows::InnerIterator it(M, r); it; ++it) {
      EXPECT_GE(it.value(), 0.0) << "row " << r;
      sum += it.value();
    }
    EXPECT_NEAR(sum, 1.0, 1e-14) << "row " << r;
  }
}

// The rows of a level of `open` (a mesh with boundary) against those of `closed` (the same mesh
// closed off beyond its boundary): every closed row whose sources all lie `far` rings or more
// from the boundary (ring_of: a closed vertex's ring, -1 for vertices the open mesh lacks) has
// an open row at the same place with the same weights (open_of: a closed vertex's open index).
// Returns how many rows were compared, and counts those reading `watched` (a closed vertex).
int expect_local_rows(const Poly& open, const Poly& closed, const QuadOptions& qopt,
                      const std::function<Index(Index)>& open_of, const std::function<int(Index)>& ring_of,
                      int far, Index watched, int& reading_watched) {
  const SparseRows Mo = quad_level_matrix(plan_quad_level(to_mesh(open), qopt));
  const SparseRows Mc = quad_level_matrix(plan_quad_level(to_mesh(closed), qopt));
  if (qopt.ev_rule && qopt.ev_rule->name() == "unmodified") expect_convex_rows(Mo);
  // Output points of both levels, matched by position (the points of the two meshes agree).
  const std::vector<P3> po = apply_rows(Mo, open.points), pc = apply_rows(Mc, closed.points);
  int compared = 0;
  reading_watched = 0;
  for (Index r = 0; r < Mc.rows(); ++r) {
    bool inside = true;
    for (SparseRows::InnerIterator it(Mc, r); it; ++it) inside = inside && ring_of(it.col()) >= far;
    if (!inside) continue;
    // The open output point at the same place.
    Index best = -1;
    double bd = 1e300;
    for (Index q = 0; q < Mo.rows(); ++q) {
      const double dd = test::dist(po[std::size_t(q)], pc[std::size_t(r)]);
      if (dd < bd) {
        bd = dd;
        best = q;
      }
    }
    EXPECT_LT(bd, 1e-12) << "closed output point " << r;
    if (bd >= 1e-12) return compared;
    std::map<Index, double> a, b;
    for (SparseRows::InnerIterator it(Mc, r); it; ++it) a[open_of(it.col())] += it.value();
    for (SparseRows::InnerIterator it(Mo, best); it; ++it) b[it.col()] += it.value();
    EXPECT_EQ(a.size(), b.size()) << "closed output point " << r;
    for (const auto& [src, w] : a) EXPECT_NEAR(b[src], w, 1e-15) << "closed output point " << r;
    ++compared;
    for (SparseRows::InnerIterator it(Mc, r); it; ++it) reading_watched += it.col() == watched ? 1 : 0;
  }
  return compared;
}

// (b) Extraordinary vertices inside a mesh with boundary: every row sums to 1 and has no
// negative weight (unmodified rule), and away from the boundary the rows are those of the
// closed mesh (the rules are local).
TEST(QuadBoundary, CupRowsAreConvexAndLocal) {
  for (int d : {3, 5}) {
    for (const auto& rule : {unmodified_rule(), catmull_clark_rule()}) {
      if (rule->name() == "catmull-clark" && d != 3) continue;
      SCOPED_TRACE("degree " + std::to_string(d) + ", " + rule->name());
      const int n = 5, k = 2 * n, rings = 8 + 3 * d;
      QuadOptions qopt = clamped_options();
      qopt.degree = d;
      qopt.ev_rule = rule;
      // Closed vertex -> open vertex (the bottom pole has none), and the ring of each vertex.
      const int bottom = rings * k;
      auto open_of = [&](Index v) -> Index { return v < bottom ? v : v == bottom ? -1 : bottom; };
      auto ring_of = [&](Index v) -> int { return v < bottom ? int(v / k) : v == bottom ? -1 : rings; };
      int near_pole = 0;
      const int compared = expect_local_rows(cup(n, rings, 3), test::spinning_top(n, rings, 3), qopt, open_of,
                                             ring_of, 2 * d + 2, bottom + 1, near_pole);
      EXPECT_GT(compared, 100);
      EXPECT_GT(near_pole, 0);
    }
  }
}

// A tube of k vertices around and `rings` rings (ring 0 the bottom), its top closed by one
// k-gon (a triangle, a pentagon: a face that is not a quad, its corners of valence 3), and
// its bottom too if `closed`: vertex r * k + i, the same vertices either way.
Poly capped_tube(int k, int rings, bool closed, std::uint64_t seed) {
  Poly m;
  for (int r = 0; r < rings; ++r)
    for (int i = 0; i < k; ++i) {
      const double a = 2 * test::kPi * i / k;
      m.points.push_back({std::cos(a), std::sin(a), 0.6 * r});
    }
  for (int r = 0; r + 1 < rings; ++r)
    for (int i = 0; i < k; ++i) {
      const int i1 = (i + 1) % k;
      m.faces.push_back({r * k + i, r * k + i1, (r + 1) * k + i1, (r + 1) * k + i});
    }
  std::vector<int> top, bottom;
  for (int i = 0; i < k; ++i) {
    top.push_back((rings - 1) * k + i);
    bottom.push_back(k - 1 - i);
  }
  m.faces.push_back(top);
  if (closed) m.faces.push_back(bottom);
  test::jitter(m, seed, 0.15);
  return m;
}

// (b') A face that is not a quad inside a mesh with boundary (through the charted level):
// at degree 1 the plain linear split (vertices kept, edge midpoints, face centroids, computed
// here); at degree 3 rows that sum to 1 with no negative weight, and away from the boundary
// the rows of the closed mesh with the same neighbourhood (the tube capped at both ends).
TEST(QuadBoundary, NonQuadFaceWithBoundary_LinearSplitAndClosedRows) {
  for (int k : {3, 5}) {
    SCOPED_TRACE(std::to_string(k) + "-gon");
    const int rings = 12;
    const Poly open = capped_tube(k, rings, false, 20 + std::uint64_t(k));
    {
      QuadOptions o = clamped_options();
      o.degree = 1;
      o.ev_rule = unmodified_rule();
      const Mesh got = subdivide_quad_mesh(to_mesh(open), o);
      std::vector<P3> want = open.points;
      std::map<std::pair<int, int>, int> seen;
      for (const auto& f : open.faces) {
        P3 c{0, 0, 0};
        for (std::size_t j = 0; j < f.size(); ++j) {
          const int a = f[j], b = f[(j + 1) % f.size()];
          for (int x = 0; x < 3; ++x) c[std::size_t(x)] += open.points[std::size_t(a)][std::size_t(x)] / double(f.size());
          if (seen.emplace(std::pair(std::min(a, b), std::max(a, b)), 0).second) {
            P3 mid;
            for (int x = 0; x < 3; ++x)
              mid[std::size_t(x)] = 0.5 * (open.points[std::size_t(a)][std::size_t(x)] + open.points[std::size_t(b)][std::size_t(x)]);
            want.push_back(mid);
          }
        }
        want.push_back(c);
      }
      const double size = bbox_diagonal(open.points);
      const MatchResult r = match_points(points_of(got), want, 1e-15 * size);
      EXPECT_TRUE(r.ok) << r.why;
      std::size_t corners = 0;
      for (const auto& f : open.faces) corners += f.size();
      EXPECT_EQ(got.n_faces(), corners);  // a quad per corner
    }
    for (const auto& rule : {unmodified_rule(), catmull_clark_rule()}) {
      SCOPED_TRACE(rule->name());
      QuadOptions qopt = clamped_options();
      qopt.degree = 3;
      qopt.ev_rule = rule;
      auto same = [](Index v) { return v; };
      auto ring_of = [&](Index v) { return int(v / k); };
      int near_cap = 0;
      const int compared = expect_local_rows(open, capped_tube(k, rings, true, 20 + std::uint64_t(k)), qopt, same,
                                             ring_of, 6, (rings - 1) * k, near_cap);
      EXPECT_GT(compared, 10 * k);
      EXPECT_GT(near_cap, 0);
    }
  }
}

// Symmetry on meshes with boundary: reversing every face's orientation, or starting every face
// list at another corner, gives the same points (rows are rounded in another order: to 1e-15).
TEST(QuadBoundary, ReversedAndRotatedFaces_GiveTheSamePoints) {
  struct Case {
    std::string name;
    Poly poly;
    int degree;
  };
  std::vector<Case> cases{{"cup, degree 3", cup(5, 9, 6), 3},
                          {"cup, degree 5", cup(5, 13, 6), 5},
                          {"pentagon-capped tube, degree 3", capped_tube(5, 9, false, 7), 3},
                          {"rectangle, degree 5", grid(14, 13, false, 8), 5}};
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    QuadOptions o = clamped_options();
    o.degree = c.degree;
    const Mesh want = subdivide_quad_mesh(to_mesh(c.poly), o);
    for (int variant : {0, 1}) {
      Poly p = c.poly;
      for (auto& f : p.faces) {
        if (variant == 0) std::reverse(f.begin(), f.end());
        else std::rotate(f.begin(), f.begin() + 1 + std::ptrdiff_t(f.size() % 3), f.end());
      }
      const Mesh got = subdivide_quad_mesh(to_mesh(p), o);
      EXPECT_EQ(got.n_faces(), want.n_faces());
      const double size = bbox_diagonal(c.poly.points);
      const MatchResult r = match_points(points_of(got), points_of(want), 1e-15 * size);
      EXPECT_TRUE(r.ok) << (variant == 0 ? "reversed: " : "rotated: ") << r.why;
    }
  }
}

// Subdivided twice through the CLI-level API; the result has the input's boundary loop and
// Euler characteristic, and its knot data subdivides again.
TEST(QuadBoundary, CupTwoLevels_KeepsTopology) {
  const Mesh m = to_mesh(cup(5, 14, 9));
  QuadOptions o = clamped_options();
  o.levels = 2;
  const Mesh out = subdivide_quad_mesh(m, o);
  auto euler = [](const Mesh& x) { return int(x.n_vertices()) - int(x.n_edges()) + int(x.n_faces()); };
  EXPECT_EQ(euler(out), euler(m));
  int bnd_in = 0, bnd_out = 0;
  for (auto e : m.edges()) bnd_in += m.is_boundary(e) ? 1 : 0;
  for (auto e : out.edges()) bnd_out += out.is_boundary(e) ? 1 : 0;
  // The boundary ring: its edges are split (uniform strips across it) each level.
  EXPECT_EQ(bnd_out, 4 * bnd_in);
  for (auto f : out.faces()) EXPECT_EQ(out.valence(f), 4u);
  const Mesh again = subdivide_quad_mesh(out, clamped_options());
  EXPECT_GT(again.n_vertices(), out.n_vertices());
}

// Rational data on a mesh with boundary: the level's rows applied to (w x, w y, w z, w), then
// divided, with the weights carried.
TEST(QuadBoundary, RationalCup_IsSubdividedHomogeneously) {
  const Poly c = cup(5, 8, 4);
  Mesh m = to_mesh(c);
  std::mt19937_64 rng(8);
  std::vector<double> w(m.n_vertices());
  for (auto& x : w) x = 0.5 + unit(rng);
  set_weights(m, w);
  const Mesh out = subdivide_quad_mesh(m, clamped_options());
  const auto M = quad_level_matrix(plan_quad_level(m, clamped_options()));
  const std::vector<double> wo = vertex_weights(out);
  ASSERT_EQ(Index(wo.size()), M.rows());
  const double size = bbox_diagonal(c.points);
  for (Index r = 0; r < M.rows(); ++r) {
    double h[4] = {0, 0, 0, 0};
    for (decltype(M)::InnerIterator it(M, r); it; ++it) {
      const double wi = w[std::size_t(it.col())];
      for (int k = 0; k < 3; ++k) h[k] += it.value() * wi * c.points[std::size_t(it.col())][std::size_t(k)];
      h[3] += it.value() * wi;
    }
    EXPECT_NEAR(wo[std::size_t(r)], h[3], 1e-15 * h[3]);
    const auto& q = out.point(Mesh::VertexHandle(int(r)));
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(q[k], h[k] / h[3], 1e-14 * size);
  }
}

// (c) Refusals, each naming the element.
TEST(QuadBoundary, Refusals_NameTheElement) {
  // Extraordinary vertices next to the boundary: the cube without a face.
  {
    Poly c = test::cube(1);
    c.faces.erase(c.faces.begin());
    const std::string e = error_of([&] { subdivide_quad_mesh(to_mesh(c), clamped_options()); });
    EXPECT_TRUE(Has(e, "extraordinary vertex "));
    EXPECT_TRUE(Has(e, "too close to the boundary"));
  }
  // A cup too shallow for its degree.
  {
    const std::string e = error_of([&] {
      QuadOptions o = clamped_options();
      o.degree = 5;
      subdivide_quad_mesh(to_mesh(cup(5, 4, 2)), o);
    });
    EXPECT_TRUE(Has(e, "vertex "));
    EXPECT_TRUE(Has(e, "too close to the boundary"));
  }
  // A boundary vertex of valence 4 (an L of three quads: the inner corner).
  {
    const Poly l{{{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {0, 1, 0}, {1, 1, 0}, {2, 1, 0}, {0, 2, 0}, {1, 2, 0}},
                 {{0, 1, 4, 3}, {1, 2, 5, 4}, {3, 4, 7, 6}}};
    const std::string e = error_of([&] { subdivide_quad_mesh(to_mesh(l), clamped_options()); });
    EXPECT_TRUE(Has(e, "vertex 4 is on the boundary with 4 edges"));
  }
  // Even degree with boundary.
  {
    QuadOptions o = clamped_options();
    o.degree = 2;
    const std::string e = error_of([&] { subdivide_quad_mesh(to_mesh(grid(6, 6, false, 1)), o); });
    EXPECT_TRUE(Has(e, "degree 2 on a mesh with boundary"));
    EXPECT_TRUE(Has(e, "not published"));
  }
  // A strip along the boundary that is not clamped.
  {
    std::mt19937_64 rng(5);
    const Poly p = grid(9, 8, false, 1);
    std::vector<double> eu = open_edges(9, 3, rng, false), ev = open_edges(8, 3, rng, false);
    eu[0] = 1.0;
    const std::string e = error_of([&] { subdivide_quad_mesh(quad_mesh_of(p, 9, 8, eu, ev, 3)); });
    EXPECT_TRUE(Has(e, "strips along the boundary"));
    EXPECT_TRUE(Has(e, "must be 0"));
  }
}

}  // namespace
}  // namespace nurbsub

namespace nurbsub {
namespace {

// How far inside the extraordinary vertices must be: docs/quad-meshes.md's table (edges from the
// boundary to the nearest extraordinary vertex, on a cup whose cap ring has valence-3
// vertices), accepted at the distance and refused one ring closer, naming the vertex.
TEST(QuadBoundary, ReachOfTheStencils_AsDocumented) {
  const std::map<int, int> reach{{1, 2}, {3, 5}, {5, 10}, {7, 14}};
  for (const auto& [d, edges] : reach) {
    SCOPED_TRACE("degree " + std::to_string(d));
    QuadOptions o = clamped_options();
    o.degree = d;
    o.ev_rule = unmodified_rule();
    // Ring 0 is the boundary, the cap ring (with the extraordinary vertices) is rings - 1.
    EXPECT_EQ(error_of([&o, n = edges + 1] { subdivide_quad_mesh(to_mesh(cup(5, n, 2)), o); }), "(no error)");
    const std::string e = error_of([&o, n = edges] { subdivide_quad_mesh(to_mesh(cup(5, n, 2)), o); });
    EXPECT_TRUE(Has(e, "extraordinary vertex "));
    EXPECT_TRUE(Has(e, "too close to the boundary"));
  }
}

}  // namespace
}  // namespace nurbsub

namespace nurbsub {
namespace {

// The charted level's rows are split among QuadOptions::threads: the same bits for any number,
// on a cup (extraordinary vertices: rows from the per-face planner too) and on a rectangle with
// zero strips and random intervals, over two levels; and the same refusal.
TEST(QuadBoundary, Threads_GiveTheSameBits) {
  std::mt19937_64 rng(31);
  const int nu = 70, nv = 60, d = 3;
  const std::vector<double> eu = open_edges(nu, d, rng, true), ev = open_edges(nv, d, rng, true);
  const std::vector<Mesh> meshes{to_mesh(cup(30, 50, 5)), quad_mesh_of(grid(nu, nv, false, 32), nu, nv, eu, ev, d)};
  for (const Mesh& m : meshes) {
    // Large enough to be split among threads from the first level on (4096 refined points).
    ASSERT_GT(m.n_vertices() + m.n_edges() + m.n_faces(), 4096u);
    QuadOptions o = clamped_options();
    o.levels = 2;
    const Mesh want = subdivide_quad_mesh(m, o);
    for (int threads : {2, 3, 7}) {
      SCOPED_TRACE(std::to_string(threads) + " threads");
      o.threads = threads;
      const Mesh got = subdivide_quad_mesh(m, o);
      ASSERT_EQ(got.n_vertices(), want.n_vertices());
      ASSERT_EQ(got.n_faces(), want.n_faces());
      const std::vector<P3> a = points_of(got), b = points_of(want);
      EXPECT_TRUE(std::memcmp(a.data(), b.data(), a.size() * sizeof(P3)) == 0);
      EXPECT_EQ(edge_intervals(got), edge_intervals(want));
      for (auto f : want.faces()) {
        std::vector<int> fa, fb;
        for (auto v : want.fv_range(f)) fa.push_back(v.idx());
        for (auto v : got.fv_range(Mesh::FaceHandle(f.idx()))) fb.push_back(v.idx());
        ASSERT_EQ(fa, fb) << "face " << f.idx();
      }
    }
  }
  // A cup too shallow for degree 5, large enough to be split among threads.
  QuadOptions o = clamped_options();
  o.degree = 5;
  const Mesh shallow = to_mesh(cup(60, 10, 2));
  ASSERT_GT(shallow.n_vertices() + shallow.n_edges() + shallow.n_faces(), 4096u);
  const std::string want = error_of([&] { subdivide_quad_mesh(shallow, o); });
  EXPECT_TRUE(Has(want, "too close to the boundary"));
  for (int threads : {2, 5}) {
    o.threads = threads;
    EXPECT_EQ(error_of([&] { subdivide_quad_mesh(shallow, o); }), want);
  }
}

// The level's output topology is numbered as reading the mesh of its faces (mesh_from_polygons,
// face by face with OpenMesh's add_face) numbers it, and the subdivided mesh (written by the
// level's own writer) reads back to it, with OpenMesh's boundary links.
TEST(QuadBoundary, OutputTopology_IsTheMeshOfItsFaces) {
  std::mt19937_64 rng(41);
  const int nu = 16, nv = 14, d = 5;
  const std::vector<double> eu = open_edges(nu, d, rng, true), ev = open_edges(nv, d, rng, true);
  const std::vector<Mesh> meshes{to_mesh(cup(5, 9, 1)), quad_mesh_of(grid(nu, nv, false, 42), nu, nv, eu, ev, d),
                                 to_mesh(capped_tube(5, 9, false, 43))};
  for (const Mesh& m : meshes) {
    const QuadLevel L = plan_quad_level(m, clamped_options());
    const PolyTopology& t = L.output;
    ASSERT_TRUE(t.all_quads());
    std::vector<std::vector<int>> faces;
    for (Index f = 0; f < t.face_count(); ++f)
      faces.push_back({int(t.from[4 * f]), int(t.from[4 * f + 1]), int(t.from[4 * f + 2]), int(t.from[4 * f + 3])});
    const std::vector<P3> origin(std::size_t(t.vertex_count), P3{0, 0, 0});
    const Mesh built = subdivide_quad_mesh(m, clamped_options());
    for (const PolyTopology& u : {topology_from_mesh(mesh_from_polygons(origin, faces)), topology_from_mesh(built)}) {
      EXPECT_EQ(u.vertex_count, t.vertex_count);
      EXPECT_EQ(u.edge_count, t.edge_count);
      EXPECT_TRUE(u.face_start.empty());
      EXPECT_TRUE(std::equal(u.from.begin(), u.from.end(), t.from.begin(), t.from.end()));
      EXPECT_TRUE(std::equal(u.twin.begin(), u.twin.end(), t.twin.begin(), t.twin.end()));
      EXPECT_TRUE(std::equal(u.edge.begin(), u.edge.end(), t.edge.begin(), t.edge.end()));
      EXPECT_TRUE(std::equal(u.edge_halfedge.begin(), u.edge_halfedge.end(), t.edge_halfedge.begin(), t.edge_halfedge.end()));
      EXPECT_TRUE(std::equal(u.vertex_halfedge.begin(), u.vertex_halfedge.end(), t.vertex_halfedge.begin(), t.vertex_halfedge.end()));
      EXPECT_EQ(u.valence, t.valence);
    }
    // OpenMesh's own view of the written mesh: boundary vertices hold a boundary halfedge, each
    // boundary halfedge runs on to the next one, every vertex's ring closes with its valence.
    std::vector<char> on_boundary(std::size_t(t.vertex_count), 0);
    for (Index h = 0; h < t.halfedge_count(); ++h)
      if (t.twin[h] < 0) on_boundary[std::size_t(t.from[h])] = 1;
    for (auto v : built.vertices()) {
      EXPECT_EQ(built.is_boundary(v), on_boundary[std::size_t(v.idx())] != 0) << "vertex " << v.idx();
      std::size_t ring = 0;
      for (auto w : built.vv_range(v)) ring += w.is_valid() ? 1 : 0;
      EXPECT_EQ(int(ring), t.valence[std::size_t(v.idx())]) << "vertex " << v.idx();
    }
    for (auto h : built.halfedges())
      if (built.is_boundary(h)) {
        EXPECT_TRUE(built.is_boundary(built.next_halfedge_handle(h)));
        EXPECT_EQ(built.to_vertex_handle(h), built.from_vertex_handle(built.next_halfedge_handle(h)));
        EXPECT_EQ(built.prev_halfedge_handle(built.next_halfedge_handle(h)), h);
      }
  }
}

// Refusals name an element of the input (kept as a MeshElementError, so a file reader can add
// its line), never a refined point.
TEST(QuadBoundary, Refusals_NameInputElementsOnly) {
  Poly c = test::cube(1);
  c.faces.erase(c.faces.begin());
  try {
    subdivide_quad_mesh(to_mesh(c), clamped_options());
    ADD_FAILURE() << "accepted";
  } catch (const MeshElementError& e) {
    const std::string what = e.what();
    EXPECT_EQ(e.element, MeshElementError::Element::vertex);
    EXPECT_TRUE(Has(what, "extraordinary vertex " + std::to_string(e.index) + " "));
    EXPECT_TRUE(what.find("refined point") == std::string::npos) << what;
    EXPECT_TRUE(Has(what, "the point of vertex ") || Has(what, "the new point on edge ") ||
                Has(what, "the new point in face "));
  }
  // A face that is not a quad too near the boundary: the capped tube, too short for degree 3.
  try {
    QuadOptions o = clamped_options();
    o.ev_rule = unmodified_rule();
    subdivide_quad_mesh(to_mesh(capped_tube(5, 3, false, 1)), o);
    ADD_FAILURE() << "accepted";
  } catch (const MeshElementError& e) {
    const std::string what = e.what();
    EXPECT_TRUE(what.find("refined point") == std::string::npos) << what;
    EXPECT_TRUE(Has(what, "too close to the boundary"));
  }
  // A boundary vertex of valence 4.
  const Poly l{{{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {0, 1, 0}, {1, 1, 0}, {2, 1, 0}, {0, 2, 0}, {1, 2, 0}},
               {{0, 1, 4, 3}, {1, 2, 5, 4}, {3, 4, 7, 6}}};
  try {
    subdivide_quad_mesh(to_mesh(l), clamped_options());
    ADD_FAILURE() << "accepted";
  } catch (const MeshElementError& e) {
    EXPECT_EQ(e.element, MeshElementError::Element::vertex);
    EXPECT_EQ(e.index, 4);
  }
}

}  // namespace
}  // namespace nurbsub
