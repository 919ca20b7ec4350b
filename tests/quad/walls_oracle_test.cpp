// Walls (boundaries under edge-only and edge-and-corner, sharp edges: src/quad/walls.hpp)
// against oracles that share no code with the engine:
// - every boundary loop of the output against exact knot insertion in rationals
//   (tests/oracle/bspline_oracle.hpp) on the loop polygon, closed (periodic) or, between the
//   corners edge-and-corner makes, open with point-reflected ghost ends;
// - open grids and a creased torus against the tensor product of the same 1D oracle;
// - the rows of the walled levels (convex with the unmodified rule), from the internals and
//   from the level as a black box (subdivide_quad_mesh applied to unit points).
// Points are compared by numbering: output vertices keep refine_topology's numbering (input
// vertices first, then one per input edge, then one per face), so a vertex of the input keeps
// its index and a boundary loop is walked from it.
#include <gmpxx.h>
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <map>
#include <sstream>

#include "bspline_oracle.hpp"
#include "nurbsub/mesh/sharp_features.hpp"
#include "nurbsub/quad/ev_rule.hpp"
#include "nurbsub/quad/quad_level.hpp"
#include "nurbsub/quad/quad_mesh.hpp"
#include "nurbsub/quad/topology.hpp"
#include "quad/point_rules.hpp"
#include "quad/walls.hpp"
#include "quad_support.hpp"
#include <Eigen/Dense>

namespace nurbsub {
namespace {

using Q = mpq_class;
using QP = std::vector<Q>;
using test::P3;
using test::Poly;

// ---------------------------------------------------------------------------------------------
// The 1D oracle: one level of a degree-d line by exact knot insertion.
// ---------------------------------------------------------------------------------------------

// A control polygon with knot intervals. Closed: n points, edge j from point j to j + 1 (mod n).
// Open: n + 1 points whose ends are corners, the line beyond each end point-reflected there
// (ghost G_k = 2 P_0 - P_k, intervals mirrored): the end condition of a wall's corner.
struct Polyline {
  std::vector<QP> p;
  std::vector<Q> h, r;  // per edge: interval, new knot as a fraction of it from point j
  bool closed = true;
  long edges() const { return long(h.size()); }
};

QP reflect(const QP& centre, const QP& q) {
  QP out(q.size());
  for (std::size_t k = 0; k < q.size(); ++k) out[k] = Q(2 * centre[k] - q[k]);
  return out;
}

long mod(long a, long n) { return ((a % n) + n) % n; }

// Point j of the unfolded line, any integer j.
QP point_at(const Polyline& L, long j) {
  const long n = L.edges();
  if (L.closed) return L.p[std::size_t(mod(j, n))];
  if (j >= 0 && j <= n) return L.p[std::size_t(j)];
  if (j < 0) return reflect(L.p[0], point_at(L, -j));
  return reflect(L.p[std::size_t(n)], point_at(L, 2 * n - j));
}

// Edge (j, j + 1) of the unfolded line: interval and ratio from j.
std::pair<Q, Q> edge_at(const Polyline& L, long j) {
  const long n = L.edges();
  if (L.closed) return {L.h[std::size_t(mod(j, n))], L.r[std::size_t(mod(j, n))]};
  if (j >= 0 && j < n) return {L.h[std::size_t(j)], L.r[std::size_t(j)]};
  const auto e = j < 0 ? edge_at(L, -j - 1) : edge_at(L, 2 * n - j - 1);
  return {e.first, Q(1 - e.second)};
}

// One level at odd degree d: a new knot in every nonzero span, by Boehm's insertion on a long
// enough stretch of the unfolded line; the new polygon (vertex point j, then the point of edge
// j when its interval is not 0), its intervals split at the new knots, ratios inherited.
Polyline refine_line(const Polyline& L, int d) {
  const int m = (d - 1) / 2;
  const long n = L.edges(), W = 2 * d + 2;
  const long count = n + 2 * W + 1;  // points -W .. n + W
  const long kmin = -W - m - 1, kmax = n + W + m + 1;
  std::vector<Q> T(std::size_t(kmax - kmin + 1));
  auto Tk = [&](long k) -> Q& { return T[std::size_t(k - kmin)]; };
  // T(0) = 0.
  Tk(0) = 0;
  for (long k = 0; k < kmax; ++k) Tk(k + 1) = Q(Tk(k) + edge_at(L, k).first);
  for (long k = -1; k >= kmin; --k) Tk(k) = Q(Tk(k + 1) - edge_at(L, k).first);
  oracle::Curve<Q> c;
  c.degree = d;
  for (long j = -W; j <= n + W; ++j) c.points.push_back(point_at(L, j));
  for (long a = 0; a <= count + d; ++a) c.knots.push_back(Tk(a - W - m - 1));
  // Spans inside the domain [u_d, u_count]: T(kmin + d) .. T(n + W - m).
  std::vector<Q> extra;
  std::vector<long> inserted_before(std::size_t(n + 2), 0);  // per j in 0 .. n
  long before_zero = 0;
  for (long j = kmin + d; j + 1 <= n + W - m; ++j) {
    const auto [hj, rj] = edge_at(L, j);
    if (hj == 0) continue;
    extra.push_back(Q(Tk(j) + rj * hj));
    if (j < 0) ++before_zero;
  }
  const oracle::Curve<Q> rc = oracle::insert_knots(c, extra);
  // Vertex point of j: array index W + j plus the knots inserted below T(j).
  Polyline out;
  out.closed = L.closed;
  long idx = W + before_zero;
  for (long j = 0; j <= n; ++j) {
    if (L.closed && j == n) break;
    out.p.push_back(rc.points[std::size_t(idx)]);
    if (j == n) break;
    const auto [hj, rj] = edge_at(L, j);
    if (hj == 0) {
      out.h.push_back(Q(0));
      out.r.push_back(Q(1, 2));
      ++idx;
      continue;
    }
    out.p.push_back(rc.points[std::size_t(idx + 1)]);
    out.h.push_back(Q(rj * hj));
    out.h.push_back(Q(hj - rj * hj));
    out.r.push_back(rj);
    out.r.push_back(rj);
    idx += 2;
  }
  return out;
}

Polyline refine_line(Polyline L, int d, int levels) {
  for (int l = 0; l < levels; ++l) L = refine_line(L, d);
  return L;
}

QP qpoint(const Mesh::Point& p) { return {oracle::to_mpq(p[0]), oracle::to_mpq(p[1]), oracle::to_mpq(p[2])}; }
P3 dpoint(const QP& p) { return {p[0].get_d(), p[1].get_d(), p[2].get_d()}; }
P3 dpoint(const Mesh::Point& p) { return {p[0], p[1], p[2]}; }

// The oracle checked on itself: a uniform closed cubic is the Lane-Riesenfeld rule
// (1/8, 6/8, 1/8) and midpoints; a reflected open end keeps its corner; a closed line and the
// same line unrolled far agree.
TEST(WallsOracle, OneDimensionalOracle_KnownMasks) {
  Polyline L;
  for (int k = 0; k < 6; ++k) L.p.push_back({Q(k * k), Q(k % 3), Q(1)});
  L.h.assign(6, Q(1));
  L.r.assign(6, Q(1, 2));
  const Polyline R = refine_line(L, 3);
  ASSERT_EQ(R.p.size(), 12u);
  for (int j = 0; j < 6; ++j) {
    const QP &a = L.p[std::size_t((j + 5) % 6)], &b = L.p[std::size_t(j)], &c = L.p[std::size_t((j + 1) % 6)];
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(R.p[std::size_t(2 * j)][std::size_t(k)], Q((a[std::size_t(k)] + 6 * b[std::size_t(k)] + c[std::size_t(k)]) / 8));
      EXPECT_EQ(R.p[std::size_t(2 * j + 1)][std::size_t(k)], Q((b[std::size_t(k)] + c[std::size_t(k)]) / 2));
    }
  }
  Polyline O = L;
  O.closed = false;
  O.p.push_back({Q(3), Q(-2), Q(7)});
  O.h = {Q(1), Q(2), Q(1, 2), Q(3), Q(1), Q(5, 4)};
  O.r = {Q(1, 2), Q(1, 3), Q(1, 2), Q(2, 3), Q(1, 2), Q(1, 4)};
  for (int d : {3, 5, 7}) {
    const Polyline RO = refine_line(O, d, 2);
    ASSERT_EQ(RO.p.size(), 4 * 6 + 1u);
    EXPECT_EQ(RO.p.front(), O.p.front());
    EXPECT_EQ(RO.p.back(), O.p.back());
  }
}

// ---------------------------------------------------------------------------------------------
// Meshes.
// ---------------------------------------------------------------------------------------------

// An open grid nu x nv (vertex i * nv + j), a little bent and jittered.
Poly open_grid(int nu, int nv, std::uint64_t seed) {
  Poly m;
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) m.points.push_back({0.5 * i, 0.5 * j, 0.05 * (i - 2) * (j - 1)});
  for (int i = 0; i + 1 < nu; ++i)
    for (int j = 0; j + 1 < nv; ++j) m.faces.push_back({i * nv + j, (i + 1) * nv + j, (i + 1) * nv + j + 1, i * nv + j + 1});
  test::jitter(m, seed, 0.15);
  return m;
}

// Drops the vertices no face uses, renumbering the rest in order.
Poly compact(const Poly& in) {
  std::vector<int> used(in.points.size(), -1);
  Poly out;
  for (const auto& f : in.faces)
    for (int v : f)
      if (used[std::size_t(v)] < 0) used[std::size_t(v)] = 0;
  for (std::size_t v = 0; v < in.points.size(); ++v)
    if (used[v] == 0) {
      used[v] = int(out.points.size());
      out.points.push_back(in.points[v]);
    }
  for (auto f : in.faces) {
    for (int& v : f) v = used[std::size_t(v)];
    out.faces.push_back(f);
  }
  return out;
}

// A square annulus: an n x n grid of faces without the faces [a, b) x [a, b): two boundary
// loops, the outer one with four valence-2 corners, the inner one with four valence-4
// (concave) boundary vertices.
Poly square_annulus(int n, int a, int b, std::uint64_t seed) {
  Poly g = open_grid(n + 1, n + 1, seed);
  Poly m;
  m.points = g.points;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      if (!(i >= a && i < b && j >= a && j < b)) m.faces.push_back(g.faces[std::size_t(i * n + j)]);
  return compact(m);
}

// A disc: a centre of valence n with n quads (centre, r_2i, r_2i+1, r_2i+2) and `rings` - 1
// more rings of 2 n quads; interior extraordinary vertices of valence n (the centre) and 3.
Poly disc(int n, int rings, std::uint64_t seed) {
  Poly m;
  const int k = 2 * n;
  m.points.push_back({0, 0, 0.1});
  for (int r = 1; r <= rings; ++r)
    for (int i = 0; i < k; ++i) {
      const double a = 2 * test::kPi * i / k;
      m.points.push_back({r * std::cos(a), r * std::sin(a), 0.05 * r * std::cos(3 * a)});
    }
  auto id = [&](int r, int i) { return 1 + (r - 1) * k + (i % k + k) % k; };
  for (int i = 0; i < n; ++i) m.faces.push_back({0, id(1, 2 * i), id(1, 2 * i + 1), id(1, 2 * i + 2)});
  for (int r = 1; r < rings; ++r)
    for (int i = 0; i < k; ++i) m.faces.push_back({id(r, i), id(r + 1, i), id(r + 1, i + 1), id(r, i + 1)});
  test::jitter(m, seed, 0.15);
  return m;
}

// A half disc around a boundary vertex c with k quads (c, r_2i, r_2i+1, r_2i+2) and `rings` - 1
// more rings of 2 k quads: c is a boundary vertex of valence k + 1 (k = 3: 4, k = 4: 5), the
// outer ring's two ends valence-2 corners, r_2i+1 interior vertices of valence 3.
Poly half_disc(int k, int rings, std::uint64_t seed) {
  Poly m;
  const int nr = 2 * k + 1;
  m.points.push_back({0, 0, 0});
  for (int r = 1; r <= rings; ++r)
    for (int i = 0; i < nr; ++i) {
      const double a = test::kPi * i / (nr - 1);
      m.points.push_back({r * std::cos(a), r * std::sin(a), 0.05 * r * std::sin(2 * a)});
    }
  auto id = [&](int r, int i) { return 1 + (r - 1) * nr + i; };
  for (int i = 0; i < k; ++i) m.faces.push_back({0, id(1, 2 * i), id(1, 2 * i + 1), id(1, 2 * i + 2)});
  for (int r = 1; r < rings; ++r)
    for (int i = 0; i + 1 < nr; ++i) m.faces.push_back({id(r, i), id(r + 1, i), id(r + 1, i + 1), id(r, i + 1)});
  test::jitter(m, seed, 0.15);
  return m;
}

// Random per-strip intervals in [0.5, 2) (every edge of a strip the same).
void set_random_strip_intervals(Mesh& mesh, std::uint64_t seed) {
  const PolyTopology t = topology_from_mesh(mesh);
  const Strips s = find_strips(t);
  std::mt19937_64 rng(seed);
  std::vector<double> per_strip(std::size_t(s.count));
  for (double& h : per_strip) h = std::round(64 * (0.5 + 1.5 * test::unit(rng))) / 64;  // short rationals
  std::vector<double> iv(mesh.n_edges());
  for (std::size_t e = 0; e < iv.size(); ++e) iv[e] = per_strip[std::size_t(s.of_edge[e])];
  set_edge_intervals(mesh, iv);
}

// Ratio r on every strip (from the first edge's halfedge 0, along the strip's orientation).
void set_all_strip_ratios(Mesh& mesh, double r) {
  const PolyTopology t = topology_from_mesh(mesh);
  const Strips s = find_strips(t);
  for (Index k = 0; k < s.count; ++k) {
    ASSERT_TRUE(s.orientable[std::size_t(k)]) << "strip " << k;
    set_strip_ratio(mesh, mesh.halfedge_handle(Mesh::EdgeHandle(int(s.first_edge[std::size_t(k)])), 0), r);
  }
}

// ---------------------------------------------------------------------------------------------
// Property 1: every boundary loop is the degree-d refinement of the input's loop polygon.
// ---------------------------------------------------------------------------------------------

std::vector<std::vector<Mesh::HalfedgeHandle>> boundary_loops(const Mesh& m) {
  std::vector<std::vector<Mesh::HalfedgeHandle>> loops;
  std::vector<char> seen(m.n_halfedges(), 0);
  for (auto h : m.halfedges()) {
    if (!m.is_boundary(h) || seen[std::size_t(h.idx())]) continue;
    std::vector<Mesh::HalfedgeHandle> loop;
    auto g = h;
    do {
      seen[std::size_t(g.idx())] = 1;
      loop.push_back(g);
      g = m.next_halfedge_handle(g);
    } while (g != h && loop.size() <= m.n_halfedges());
    loops.push_back(loop);
  }
  return loops;
}

Mesh::HalfedgeHandle boundary_out(const Mesh& m, int v) {
  for (auto h : m.voh_range(Mesh::VertexHandle(v)))
    if (m.is_boundary(h)) return h;
  return Mesh::HalfedgeHandle();
}

struct LoopReport {
  double max_diff = 0;
  std::string worst;  // where the largest difference is
  bool corners_kept = true;
  std::string topology_problem;
};

// Compares every boundary loop of subdivide_quad_mesh(input, opt) with the oracle: closed
// loops refined as periodic curves; under edge-and-corner, a loop with corners (valence-2
// boundary vertices) is cut there into open lines with reflected ends, each corner kept.
// `oracle_degree` (0: opt.degree) is for checking the harness itself.
LoopReport compare_boundary_loops(const Mesh& input, const QuadOptions& opt, int oracle_degree = 0) {
  LoopReport rep;
  const Mesh out = subdivide_quad_mesh(input, opt);
  const int d = oracle_degree ? oracle_degree : opt.degree;
  const std::vector<double> iv = edge_intervals(input);
  const std::vector<double> ratios = halfedge_ratios(input);
  const bool corners = opt.boundary == BoundaryRule::edge_and_corner;
  const double scale = test::rounding_scale(test::points_of(input));
  int loop_no = 0;
  for (auto loop : boundary_loops(input)) {
    auto valence = [&](Mesh::HalfedgeHandle h) { return input.valence(input.from_vertex_handle(h)); };
    std::size_t start = 0;
    bool has_corner = false;
    if (corners)
      for (std::size_t k = 0; k < loop.size(); ++k)
        if (valence(loop[k]) == 2) {
          start = k;
          has_corner = true;
          break;
        }
    std::rotate(loop.begin(), loop.begin() + long(start), loop.end());
    // Oracle: the refined polygon, from loop[0]'s vertex on.
    std::vector<QP> expect;
    auto edge_of = [&](Mesh::HalfedgeHandle h, Polyline& L) {
      L.h.push_back(oracle::to_mpq(iv[std::size_t(input.edge_handle(h).idx())]));
      const double r = ratios.empty() || std::isnan(ratios[std::size_t(h.idx())]) ? opt.ratio
                                                                                   : ratios[std::size_t(h.idx())];
      L.r.push_back(oracle::to_mpq(r));
    };
    if (!has_corner) {
      Polyline L;
      for (auto h : loop) {
        L.p.push_back(qpoint(input.point(input.from_vertex_handle(h))));
        edge_of(h, L);
      }
      expect = refine_line(L, d, opt.levels).p;
    } else {
      std::size_t k = 0;
      while (k < loop.size()) {
        Polyline L;
        L.closed = false;
        do {
          L.p.push_back(qpoint(input.point(input.from_vertex_handle(loop[k]))));
          edge_of(loop[k], L);
          ++k;
        } while (k < loop.size() && valence(loop[k]) != 2);
        L.p.push_back(qpoint(input.point(input.to_vertex_handle(loop[k - 1]))));
        Polyline R = refine_line(L, d, opt.levels);
        R.p.pop_back();  // the next line's first corner
        expect.insert(expect.end(), R.p.begin(), R.p.end());
      }
    }
    // The output's loop from the same vertex (input vertices keep their indices).
    const int v0 = input.from_vertex_handle(loop[0]).idx();
    auto h = boundary_out(out, v0);
    if (!h.is_valid()) {
      rep.topology_problem = "vertex " + std::to_string(v0) + " is not on the output's boundary";
      return rep;
    }
    std::vector<int> got;
    auto g = h;
    do {
      got.push_back(out.from_vertex_handle(g).idx());
      g = out.next_halfedge_handle(g);
    } while (g != h && got.size() <= out.n_halfedges());
    if (got.size() != expect.size()) {
      rep.topology_problem = "loop " + std::to_string(loop_no) + ": " + std::to_string(got.size()) +
                             " output vertices, the oracle has " + std::to_string(expect.size());
      return rep;
    }
    for (std::size_t k = 0; k < got.size(); ++k) {
      const double diff = test::dist(dpoint(out.point(Mesh::VertexHandle(got[k]))), dpoint(expect[k])) / scale;
      if (diff > rep.max_diff) {
        rep.max_diff = diff;
        std::ostringstream s;
        s << "loop " << loop_no << " position " << k << " (output vertex " << got[k] << ")";
        rep.worst = s.str();
      }
    }
    if (corners)
      for (auto hh : loop) {
        const auto v = input.from_vertex_handle(hh);
        if (input.valence(v) == 2 && !(out.point(v) == input.point(v))) rep.corners_kept = false;
      }
    ++loop_no;
  }
  return rep;
}

struct NamedMesh {
  std::string name;
  Poly poly;
};

std::vector<NamedMesh> boundary_meshes() {
  return {{"open grid 6x5", open_grid(6, 5, 11)},
          {"square annulus", square_annulus(6, 2, 4, 12)},
          {"disc, interior EV of valence 5", disc(5, 3, 13)},
          {"half disc, boundary EV of valence 4", half_disc(3, 3, 14)},
          {"half disc, boundary EV of valence 5", half_disc(4, 3, 15)}};
}

// Relative to the input's size; a level's rows are short sums.
constexpr double kTol = 1e-13;

void check_loops(BoundaryRule rule, bool nonuniform, double ratio) {
  for (const auto& nm : boundary_meshes())
    for (int d : {3, 5, 7, 9})
      for (int levels : {1, 2}) {
        Mesh mesh = test::to_mesh(nm.poly);
        if (nonuniform) set_random_strip_intervals(mesh, 100 + std::uint64_t(d));
        if (ratio != 0.5) set_all_strip_ratios(mesh, ratio);
        QuadOptions opt;
        opt.degree = d;
        opt.levels = levels;
        opt.boundary = rule;
        opt.ratio = ratio;
        opt.ev_rule = unmodified_rule();
        LoopReport rep;
        const std::string err = test::error_of([&] { rep = compare_boundary_loops(mesh, opt); });
        SCOPED_TRACE(nm.name + ", degree " + std::to_string(d) + ", " + std::to_string(levels) + " level(s)");
        ASSERT_EQ(err, "(no error)");
        ASSERT_EQ(rep.topology_problem, "");
        EXPECT_LT(rep.max_diff, kTol) << rep.worst;
        EXPECT_TRUE(rep.corners_kept);
      }
}

TEST(WallsBoundaryLoops, EdgeOnly_Uniform_IsThePeriodicCurveRefinement) {
  check_loops(BoundaryRule::edge_only, false, 0.5);
}
TEST(WallsBoundaryLoops, EdgeOnly_NonUniformStrips_IsThePeriodicCurveRefinement) {
  check_loops(BoundaryRule::edge_only, true, 0.5);
}
TEST(WallsBoundaryLoops, EdgeOnly_NonUniformStripsAndRatio_IsThePeriodicCurveRefinement) {
  check_loops(BoundaryRule::edge_only, true, 0.3);
}
TEST(WallsBoundaryLoops, EdgeAndCorner_Uniform_CornersKeptOpenCurvesBetween) {
  check_loops(BoundaryRule::edge_and_corner, false, 0.5);
}
TEST(WallsBoundaryLoops, EdgeAndCorner_NonUniformStrips_CornersKeptOpenCurvesBetween) {
  check_loops(BoundaryRule::edge_and_corner, true, 0.5);
}
TEST(WallsBoundaryLoops, EdgeAndCorner_NonUniformStripsAndRatio_CornersKeptOpenCurvesBetween) {
  check_loops(BoundaryRule::edge_and_corner, true, 0.3);
}

// The comparison can fail: the wrong degree, or edge-only output against the corner oracle.
TEST(WallsBoundaryLoops, Harness_SeesTheWrongDegreeAndTheWrongRule) {
  Mesh mesh = test::to_mesh(half_disc(4, 3, 22));
  set_random_strip_intervals(mesh, 23);
  QuadOptions opt;
  opt.degree = 5;
  opt.levels = 1;
  opt.boundary = BoundaryRule::edge_only;
  opt.ev_rule = unmodified_rule();
  EXPECT_GT(compare_boundary_loops(mesh, opt, 3).max_diff, 1e-3);
  EXPECT_GT(compare_boundary_loops(mesh, opt, 7).max_diff, 1e-3);
  EXPECT_LT(compare_boundary_loops(mesh, opt, 5).max_diff, kTol);
  // Edge-only output, edge-and-corner oracle: compare_boundary_loops reads the rule from opt,
  // so run the corner oracle on edge-only output by hand.
  QuadOptions corner = opt;
  corner.boundary = BoundaryRule::edge_and_corner;
  const Mesh a = subdivide_quad_mesh(mesh, opt), b = subdivide_quad_mesh(mesh, corner);
  double diff = 0;
  for (auto v : a.vertices()) diff = std::max(diff, (a.point(v) - b.point(v)).norm());
  EXPECT_GT(diff, 1e-3);
}

// The default for a mesh without knot data is edge-only: the same loops without options.
TEST(WallsBoundaryLoops, DefaultRuleWithoutKnotData_IsEdgeOnly) {
  const Mesh mesh = test::to_mesh(half_disc(4, 3, 21));
  QuadOptions opt;
  opt.degree = 5;
  opt.levels = 2;
  opt.ev_rule = unmodified_rule();
  QuadOptions explicit_opt = opt;
  explicit_opt.boundary = BoundaryRule::edge_only;
  const Mesh a = subdivide_quad_mesh(mesh, opt), b = subdivide_quad_mesh(mesh, explicit_opt);
  ASSERT_EQ(a.n_vertices(), b.n_vertices());
  for (auto v : a.vertices()) EXPECT_EQ(a.point(v), b.point(v)) << v.idx();
  LoopReport rep = compare_boundary_loops(mesh, explicit_opt);
  EXPECT_LT(rep.max_diff, kTol) << rep.worst;
}


// ---------------------------------------------------------------------------------------------
// Grids against the tensor product of the 1D oracle.
// ---------------------------------------------------------------------------------------------

using QGrid = std::vector<std::vector<QP>>;  // [i][j]

// A direction of a grid: its intervals (one per edge of a line) and whether its lines are
// closed; an open line has point-reflected ends (both are corners of the line).
struct Dir {
  std::vector<Q> h;
  bool closed = false;
};

// `levels` levels of the tensor product: every line along v, then every line along u.
QGrid refine_grid(QGrid G, Dir u, Dir v, int d, int levels) {
  for (int l = 0; l < levels; ++l) {
    Dir nv;
    for (auto& row : G) {
      Polyline L;
      L.p = row;
      L.h = v.h;
      L.r.assign(v.h.size(), Q(1, 2));
      L.closed = v.closed;
      Polyline R = refine_line(L, d);
      row = R.p;
      nv.h = R.h;
    }
    nv.closed = v.closed;
    v = nv;
    const std::size_t cols = G[0].size();
    QGrid out;
    Dir nu;
    for (std::size_t j = 0; j < cols; ++j) {
      Polyline L;
      for (const auto& row : G) L.p.push_back(row[j]);
      L.h = u.h;
      L.r.assign(u.h.size(), Q(1, 2));
      L.closed = u.closed;
      Polyline R = refine_line(L, d);
      if (out.empty()) out.resize(R.p.size());
      for (std::size_t i = 0; i < R.p.size(); ++i) out[i].push_back(R.p[i]);
      nu.h = R.h;
    }
    nu.closed = u.closed;
    u = nu;
    G = std::move(out);
  }
  return G;
}

// Grid coordinates of every vertex of the output of `levels` levels on `t` (refine_topology's
// numbering), from those of t's vertices, in units of the finest grid: a vertex keeps its
// place, an edge point sits halfway along its edge, a face point at its quad's centre;
// `period` (0: none) per direction for a closed grid.
std::vector<std::array<long, 2>> refined_labels(PolyTopology t, std::vector<std::array<long, 2>> lab,
                                                int levels, std::array<long, 2> period) {
  auto half_way = [&](const std::array<long, 2>& a, const std::array<long, 2>& b) {
    std::array<long, 2> c{};
    for (std::size_t k = 0; k < 2; ++k) {
      long diff = b[k] - a[k];
      if (period[k] > 0) {
        diff = mod(diff, period[k]);
        if (2 * diff > period[k]) diff -= period[k];
      }
      c[k] = a[k] + diff / 2;
      if (period[k] > 0) c[k] = mod(c[k], period[k]);
    }
    return c;
  };
  for (int l = 0; l < levels; ++l) {
    std::vector<std::array<long, 2>> next(lab.begin(), lab.end());
    for (Index e = 0; e < t.edge_count; ++e) {
      const Index c = t.edge_halfedge[e];
      next.push_back(half_way(lab[std::size_t(t.from[c])], lab[std::size_t(t.to(c))]));
    }
    for (Index f = 0; f < t.face_count(); ++f) {
      const Index h = t.first_halfedge(f);
      next.push_back(half_way(lab[std::size_t(t.from[h])], lab[std::size_t(t.from[t.next(t.next(h))])]));
    }
    lab = std::move(next);
    t = refine_topology(t);
  }
  return lab;
}

struct GridReport {
  double max_diff = 0;
  std::array<long, 2> worst{-1, -1};
  double max_diff_away = 0;  // farther than `reach` fine units from every corner of the grid
  std::array<long, 2> worst_away{-1, -1};
  std::string problem;
  std::map<long, double> by_corner_distance;  // open grids: largest difference per distance
  // The largest difference farther than r from every corner.
  double beyond(long r) const {
    double m = 0;
    for (const auto& [dist, diff] : by_corner_distance)
      if (dist > r) m = std::max(m, diff);
    return m;
  }
};

// The output of subdivide_quad_mesh on a grid mesh (vertex i * nv + j) against the oracle grid
// `expect` (indexed by fine grid coordinates, closed directions modulo their period).
GridReport compare_grid(const Mesh& out, const Mesh& input, int nu, int nv, int levels, const QGrid& expect,
                        std::array<long, 2> period, long reach = 0) {
  GridReport rep;
  const long s = 1L << levels;
  std::vector<std::array<long, 2>> lab0;
  for (int v = 0; v < nu * nv; ++v) lab0.push_back({(v / nv) * s, (v % nv) * s});
  const auto lab = refined_labels(topology_from_mesh(input), lab0, levels, period);
  if (lab.size() != out.n_vertices()) {
    std::ostringstream msg;
    msg << out.n_vertices() << " output vertices, " << lab.size() << " labels";
    rep.problem = msg.str();
    return rep;
  }
  const double scale = test::rounding_scale(test::points_of(input));
  const long I = long(expect.size()) - 1, J = long(expect[0].size()) - 1;
  for (std::size_t k = 0; k < lab.size(); ++k) {
    const auto [i, j] = lab[k];
    const double diff = test::dist(dpoint(out.point(Mesh::VertexHandle(int(k)))),
                                   dpoint(expect[std::size_t(i)][std::size_t(j)])) / scale;
    if (diff > rep.max_diff) {
      rep.max_diff = diff;
      rep.worst = {i, j};
    }
    // Chebyshev distance to the nearest corner of the grid.
    const long to_corner = std::max(std::min(i, I - i), std::min(j, J - j));
    double& at = rep.by_corner_distance[to_corner];
    at = std::max(at, diff);
    if (period[0] == 0 && period[1] == 0 && to_corner <= reach) continue;
    if (diff > rep.max_diff_away) {
      rep.max_diff_away = diff;
      rep.worst_away = {i, j};
    }
  }
  return rep;
}

std::string where(const std::array<long, 2>& ij) {
  std::ostringstream s;
  s << "(" << ij[0] << ", " << ij[1] << ")";
  return s.str();
}

// An open grid nu x nv with tensor-product intervals (eu per u strip, ev per v strip).
Mesh grid_mesh(const Poly& p, int nv, const std::vector<double>& eu, const std::vector<double>& ev) {
  Mesh m = test::to_mesh(p);
  std::vector<double> iv(m.n_edges());
  for (auto e : m.edges()) {
    const auto h = m.halfedge_handle(e, 0);
    const int a = m.from_vertex_handle(h).idx(), b = m.to_vertex_handle(h).idx();
    iv[std::size_t(e.idx())] = a % nv == b % nv ? eu[std::size_t(std::min(a, b) / nv)] : ev[std::size_t(std::min(a, b) % nv)];
  }
  set_edge_intervals(m, iv);
  return m;
}

std::vector<Q> qvec(const std::vector<double>& v) {
  std::vector<Q> q;
  for (double x : v) q.push_back(oracle::to_mpq(x));
  return q;
}

QGrid qgrid(const Poly& p, int nu, int nv, bool repeat_first_column) {
  QGrid G;
  G.resize(std::size_t(nu));
  for (int i = 0; i < nu; ++i) {
    for (int j = 0; j < nv; ++j) {
      const P3& x = p.points[std::size_t(i * nv + j)];
      G[std::size_t(i)].push_back({oracle::to_mpq(x[0]), oracle::to_mpq(x[1]), oracle::to_mpq(x[2])});
    }
    if (repeat_first_column) G[std::size_t(i)].push_back(G[std::size_t(i)][0]);
  }
  return G;
}

std::vector<double> random_intervals(int n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<double> v;
  v.resize(std::size_t(n));
  for (double& h : v) h = std::round(64 * (0.5 + 1.5 * test::unit(rng))) / 64;  // short rationals
  return v;
}

// Property 2: an open regular grid is the tensor product of the 1D rule with reflected ghost
// ends, G_k = 2 P_0 - P_k, intervals mirrored (each end of every row and column a corner of
// its line).
GridReport open_grid_vs_tensor(BoundaryRule rule, int d, int levels, bool nonuniform, long reach = 0,
                               int nu = 7, int nv = 6) {
  const Poly p = open_grid(nu, nv, 31);
  const std::vector<double> eu = nonuniform ? random_intervals(nu - 1, 32) : std::vector<double>(nu - 1, 1.0);
  const std::vector<double> ev = nonuniform ? random_intervals(nv - 1, 33) : std::vector<double>(nv - 1, 1.0);
  const Mesh mesh = grid_mesh(p, nv, eu, ev);
  QuadOptions opt;
  opt.degree = d;
  opt.levels = levels;
  opt.boundary = rule;
  opt.ev_rule = unmodified_rule();
  const Mesh out = subdivide_quad_mesh(mesh, opt);
  const QGrid expect = refine_grid(qgrid(p, nu, nv, false), Dir{qvec(eu), false}, Dir{qvec(ev), false}, d, levels);
  return compare_grid(out, mesh, nu, nv, levels, expect, {0, 0}, reach);
}

// Edge-and-corner: the grid's four corners are corners, every boundary row an open line with
// reflected ends: the whole level is the tensor product.
TEST(WallsOpenGrid, EdgeAndCorner_IsTheReflectedTensorProduct) {
  for (int d : {3, 5, 7})
    for (int levels : {1, 2})
      for (bool nonuniform : {false, true}) {
        SCOPED_TRACE("degree " + std::to_string(d) + ", " + std::to_string(levels) + " level(s), " +
                     (nonuniform ? "non-uniform" : "uniform"));
        const GridReport r = open_grid_vs_tensor(BoundaryRule::edge_and_corner, d, levels, nonuniform);
        ASSERT_EQ(r.problem, "");
        EXPECT_LT(r.max_diff, kTol) << "at " << where(r.worst);
      }
}

// Edge-only is not the tensor product at the grid's corners: there a valence-2 boundary vertex
// is a crease vertex of its closed boundary loop (as OpenSubdiv's VTX_BOUNDARY_EDGE_ONLY rounds
// it; WallsBoundaryLoops checks the loop against the periodic curve), where the reflected
// tensor product would keep the corner in place (edge-and-corner, above).
// What does hold under edge-only: the tensor product away from the corners. A corner's
// influence (the rounded corner of the closed boundary loop, carried in by the smoothing
// stages) reaches, in the finest grid's units and Chebyshev distance from the corner, the
// measured radii below (13 x 12 grid, non-uniform; the points at the radius itself still
// differ): beyond them the points equal the tensor product to rounding.
TEST(WallsOpenGrid, EdgeOnly_IsTheReflectedTensorProduct_AwayFromTheCorners) {
  const std::map<std::pair<int, int>, long> reach{{{3, 1}, 2}, {{3, 2}, 6}, {{5, 1}, 5},
                                                  {{5, 2}, 13}, {{7, 1}, 8}, {{7, 2}, 20}};
  for (int d : {3, 5, 7})
    for (int levels : {1, 2})
      for (bool nonuniform : {false, true}) {
        SCOPED_TRACE("degree " + std::to_string(d) + ", " + std::to_string(levels) + " level(s), " +
                     (nonuniform ? "non-uniform" : "uniform"));
        const long r0 = reach.at({d, levels});
        const GridReport r = open_grid_vs_tensor(BoundaryRule::edge_only, d, levels, nonuniform, r0, 13, 12);
        ASSERT_EQ(r.problem, "");
        EXPECT_LT(r.max_diff_away, kTol) << "at " << where(r.worst_away);
        // And the corner's neighbourhood does differ (the rounded corner), as far as measured
        // with non-uniform knots (uniform ones reach less far).
        EXPECT_GT(r.max_diff, 1e-3);
        if (nonuniform) {
          EXPECT_GT(r.beyond(r0 - 1), 1e-9) << "the corner reaches less far than measured";
        }
      }
}


// ---------------------------------------------------------------------------------------------
// Property 3: an infinitely sharp crease along a closed grid line of a torus.
// ---------------------------------------------------------------------------------------------

// The torus grid (test::torus: vertex i * nv + j) with tensor-product intervals, eu[i] on the
// strip between columns i and i + 1, ev[j] between rows j and j + 1 (mod nu, nv).
Mesh torus_mesh(const Poly& p, int nu, int nv, const std::vector<double>& eu, const std::vector<double>& ev) {
  Mesh m = test::to_mesh(p);
  std::vector<double> iv(m.n_edges());
  for (auto e : m.edges()) {
    const auto h = m.halfedge_handle(e, 0);
    const int a = m.from_vertex_handle(h).idx(), b = m.to_vertex_handle(h).idx();
    const int ia = a / nv, ja = a % nv, ib = b / nv, jb = b % nv;
    iv[std::size_t(e.idx())] = ja == jb ? eu[std::size_t(ib == (ia + 1) % nu ? ia : ib)]
                                        : ev[std::size_t(jb == (ja + 1) % nv ? ja : jb)];
  }
  set_edge_intervals(m, iv);
  return m;
}

// Sharpness 10 on the edges of row 0 (between (i, 0) and (i + 1, 0)).
void crease_row_zero(Mesh& m, int nv) {
  SharpFeatures f;
  f.edge.assign(m.n_edges(), 0.0f);
  for (auto e : m.edges()) {
    const auto h = m.halfedge_handle(e, 0);
    if (m.from_vertex_handle(h).idx() % nv == 0 && m.to_vertex_handle(h).idx() % nv == 0)
      f.edge[std::size_t(e.idx())] = kInfiniteSharpness;
  }
  write_sharp_features(m, f);
}

struct CreaseCase {
  int nu = 8, nv = 7;
  Poly p = test::torus(8, 7, 41);
  std::vector<double> eu, ev;
  explicit CreaseCase(bool nonuniform)
      : eu(nonuniform ? random_intervals(8, 42) : std::vector<double>(8, 1.0)),
        ev(nonuniform ? random_intervals(7, 43) : std::vector<double>(7, 1.0)) {}
};

// The creased torus against the tensor product: u closed, v the open line from row 0 round to
// row 0 again with reflected ends (each side of the crease a wall); and its crease row against
// the closed curve of the crease polygon alone.
TEST(WallsCrease, TorusFullCrease_IsTheReflectedTensorProduct_AndTheCreaseTheClosedCurve) {
  for (int d : {3, 5, 7})
    for (int levels : {1, 2})
      for (bool nonuniform : {false, true}) {
        SCOPED_TRACE("degree " + std::to_string(d) + ", " + std::to_string(levels) + " level(s), " +
                     (nonuniform ? "non-uniform" : "uniform"));
        const CreaseCase c(nonuniform);
        Mesh mesh = torus_mesh(c.p, c.nu, c.nv, c.eu, c.ev);
        crease_row_zero(mesh, c.nv);
        QuadOptions opt;
        opt.degree = d;
        opt.levels = levels;
        opt.ev_rule = unmodified_rule();
        const Mesh out = subdivide_quad_mesh(mesh, opt);
        const QGrid expect = refine_grid(qgrid(c.p, c.nu, c.nv, true), Dir{qvec(c.eu), true},
                                         Dir{qvec(c.ev), false}, d, levels);
        const long s = 1L << levels;
        const GridReport r = compare_grid(out, mesh, c.nu, c.nv, levels, expect, {c.nu * s, c.nv * s});
        ASSERT_EQ(r.problem, "");
        EXPECT_LT(r.max_diff, kTol) << "at " << where(r.worst);
        // The crease row alone: the closed degree-d curve of the crease polygon.
        Polyline L;
        for (int i = 0; i < c.nu; ++i) L.p.push_back(qgrid(c.p, c.nu, c.nv, false)[std::size_t(i)][0]);
        L.h = qvec(c.eu);
        L.r.assign(L.h.size(), Q(1, 2));
        const Polyline R = refine_line(L, d, levels);
        std::vector<std::array<long, 2>> lab0;
        for (int v = 0; v < c.nu * c.nv; ++v) lab0.push_back({(v / c.nv) * s, (v % c.nv) * s});
        const auto lab = refined_labels(topology_from_mesh(mesh), lab0, levels, {c.nu * s, c.nv * s});
        const double scale = test::rounding_scale(test::points_of(mesh));
        double worst = 0;
        int on_crease = 0;
        for (std::size_t k = 0; k < lab.size(); ++k) {
          if (lab[k][1] != 0) continue;
          ++on_crease;
          worst = std::max(worst, test::dist(dpoint(out.point(Mesh::VertexHandle(int(k)))),
                                             dpoint(R.p[std::size_t(lab[k][0])])) / scale);
        }
        EXPECT_EQ(on_crease, int(R.p.size()));
        EXPECT_LT(worst, kTol);
      }
}

// Full-multiplicity knots instead of the crease (degree 3: the two strips beside row 0 of
// interval 0, a triple knot there). What holds: the crease row is the same curve (the row of
// a triple knot is the closed curve of its polygon too), and the triple-knot torus is the
// tensor product with that knot (clamped on each side). What does not: the rest. Reflection
// is the "natural" end (second derivative 0 across the crease), the triple knot a clamped
// end; e.g. the vertex points of row 1 differ by the amount this test measures and prints.
TEST(WallsCrease, TorusCreaseVsTripleKnot_SameCreaseCurve_DifferentNeighbours) {
  const int d = 3;
  const CreaseCase c(false);
  Mesh sharp = torus_mesh(c.p, c.nu, c.nv, c.eu, c.ev);
  crease_row_zero(sharp, c.nv);
  std::vector<double> ev0 = c.ev;
  ev0[0] = ev0[std::size_t(c.nv - 1)] = 0.0;
  const Mesh triple = torus_mesh(c.p, c.nu, c.nv, c.eu, ev0);
  QuadOptions opt;
  opt.degree = d;
  opt.ev_rule = unmodified_rule();
  const Mesh out_sharp = subdivide_quad_mesh(sharp, opt), out_triple = subdivide_quad_mesh(triple, opt);
  const double scale = test::rounding_scale(test::points_of(sharp));
  // The triple-knot torus is the tensor product with the zero intervals (zero strips not split).
  const QGrid t_expect = refine_grid(qgrid(c.p, c.nu, c.nv, false), Dir{qvec(c.eu), true}, Dir{qvec(ev0), true}, d, 1);
  std::vector<P3> t_pts;
  for (const auto& row : t_expect)
    for (const auto& q : row) t_pts.push_back(dpoint(q));
  const test::MatchResult mt = test::match_points(t_pts, test::points_of(out_triple), kTol * scale);
  ASSERT_TRUE(mt.ok) << mt.why;
  // Crease rows: the sharp output's row 0 (vertices (i, 0) and the points of the crease edges)
  // against the triple-knot oracle's row 0.
  const QGrid s_expect = refine_grid(qgrid(c.p, c.nu, c.nv, true), Dir{qvec(c.eu), true}, Dir{qvec(c.ev), false}, d, 1);
  double crease_diff = 0, row1_diff = 0;
  for (std::size_t i = 0; i < t_expect.size(); ++i)
    crease_diff = std::max(crease_diff, test::dist(dpoint(s_expect[i][0]), dpoint(t_expect[i][0])) / scale);
  EXPECT_LT(crease_diff, kTol);
  // Row 1's vertex points: (2 i, 2) in the reflected grid, (2 i, 1) in the triple-knot one
  // (its zero strip is not split); both outputs carry them (checked above and in the test
  // before), so the oracles' difference is the outputs' difference.
  for (int i = 0; i < c.nu; ++i) {
    const P3 a = dpoint(out_sharp.point(Mesh::VertexHandle(i * c.nv + 1)));
    EXPECT_LT(test::dist(a, dpoint(s_expect[std::size_t(2 * i)][2])) / scale, kTol);
    row1_diff = std::max(row1_diff, test::dist(a, dpoint(t_expect[std::size_t(2 * i)][1])) / scale);
  }
  std::printf("crease vs triple knot, degree 3, 1 level: crease rows differ by %.3g, row 1's vertex "
              "points by up to %.3g (of the bounding box diagonal)\n", crease_diff, row1_diff);
  EXPECT_GT(row1_diff, 1e-3);
  EXPECT_EQ(out_sharp.n_vertices(), std::size_t(4 * c.nu * c.nv));
  EXPECT_EQ(out_triple.n_vertices(), std::size_t(2 * c.nu * (2 * c.nv - 2)));
}

// ---------------------------------------------------------------------------------------------
// Property 4: the rows of a walled level are convex with the unmodified rule.
// ---------------------------------------------------------------------------------------------

struct RowCheck {
  double most_negative = 0, worst_sum = 0;  // the smallest weight, the largest |sum - 1|
  std::string where_negative, where_sum;
  long rows = 0;
  void check(const Row& row, const std::string& what) {
    double sum = 0;
    ++rows;
    for (const auto& [src, w] : row) {
      sum += w;
      if (w < most_negative) {
        most_negative = w;
        where_negative = what + ", source " + std::to_string(src);
      }
    }
    if (std::abs(sum - 1) > worst_sum) {
      worst_sum = std::abs(sum - 1);
      where_sum = what;
    }
  }
};

// Every stage row of one walled level on `mesh`, as the planner builds them (walls.hpp's rows
// for points on walls, the per-face rows with windows mirrored at walls for the others).
RowCheck stage_rows(const Mesh& mesh, int d, BoundaryRule boundary) {
  const PolyTopology t = topology_from_mesh(mesh);
  const EdgeKnots knots = read_edge_knots(mesh, t, 0.5);
  const SharpFeatures sf = read_sharp_features(mesh);
  const walls::Rules rules{boundary, sf.crease_method, sf.triangles};
  const walls::LevelWalls w = walls::classify(t, sf.edge, sf.vertex, rules);
  per_face::RefinedIntervals<double> ri(t, d, knots.left, knots.right);
  ri.wall = &w.edge_wall;
  ri.has_boundary = true;
  const auto rule = unmodified_rule();
  per_face::Neighbourhood nb;
  per_face::PointScratch<double> sc;
  std::vector<Row> rows;
  RowCheck rc;
  const Index N = t.vertex_count + t.edge_count + t.face_count();
  for (Index p = 0; p < N; ++p) {
    const bool on_wall = walls::takes_wall_rows(t, w, p);
    if (on_wall) {
      walls::wall_rows(t, ri, knots, w, *rule, p, nb, sc, rows);
    } else {
      per_face::neighbourhood(t, p, nb);
      per_face::point_rows<double>(t, ri, *rule, p, nb, sc, rows, &w.on_wall);
    }
    for (std::size_t s = 0; s < rows.size(); ++s)
      rc.check(rows[s], "refined point " + std::to_string(p) + (on_wall ? " (wall)" : "") + ", stage " + std::to_string(s));
  }
  return rc;
}

// The whole level as a matrix, measured from outside: subdivide_quad_mesh on unit points
// (input vertex 3 b + k at 1 in coordinate k, all others 0) gives column 3 b + k.
Eigen::MatrixXd level_matrix_by_probing(const Mesh& mesh, const QuadOptions& opt) {
  const int n = int(mesh.n_vertices());
  Eigen::MatrixXd M;
  for (int b = 0; 3 * b < n; ++b) {
    Mesh probe = mesh;
    for (auto v : probe.vertices()) {
      Mesh::Point q(0, 0, 0);
      const int k = v.idx() - 3 * b;
      if (k >= 0 && k < 3) q[k] = 1;
      probe.set_point(v, q);
    }
    const Mesh out = subdivide_quad_mesh(probe, opt);
    if (M.size() == 0) M = Eigen::MatrixXd::Zero(Eigen::Index(out.n_vertices()), n);
    for (auto v : out.vertices())
      for (int k = 0; k < 3 && 3 * b + k < n; ++k) M(v.idx(), 3 * b + k) = out.point(v)[k];
  }
  return M;
}

std::vector<NamedMesh> row_meshes() {
  std::vector<NamedMesh> m = boundary_meshes();
  m.push_back({"square annulus 8 (wider)", square_annulus(8, 3, 5, 51)});
  return m;
}

TEST(WallsRows, StageRows_NonNegativeAndSumToOne_UnmodifiedRule) {
  for (const auto& nm : row_meshes())
    for (BoundaryRule b : {BoundaryRule::edge_only, BoundaryRule::edge_and_corner})
      for (int d : {3, 5, 7, 9})
        for (bool nonuniform : {false, true}) {
          SCOPED_TRACE(nm.name + ", degree " + std::to_string(d) + ", " + to_string(b) +
                       (nonuniform ? ", non-uniform" : ", uniform"));
          Mesh mesh = test::to_mesh(nm.poly);
          if (nonuniform) set_random_strip_intervals(mesh, 60 + std::uint64_t(d));
          const RowCheck rc = stage_rows(mesh, d, b);
          EXPECT_GT(rc.rows, 0);
          EXPECT_GE(rc.most_negative, 0.0) << rc.where_negative;
          EXPECT_LT(rc.worst_sum, 1e-14) << rc.where_sum;
        }
  // And a creased torus (walls inside, no boundary).
  for (int d : {3, 5, 7}) {
    const CreaseCase c(true);
    Mesh mesh = torus_mesh(c.p, c.nu, c.nv, c.eu, c.ev);
    crease_row_zero(mesh, c.nv);
    const RowCheck rc = stage_rows(mesh, d, BoundaryRule::edge_only);
    EXPECT_GE(rc.most_negative, 0.0) << rc.where_negative;
    EXPECT_LT(rc.worst_sum, 1e-14) << rc.where_sum;
  }
}

TEST(WallsRows, WholeLevelMeasuredFromOutside_NonNegativeAndSumToOne) {
  for (const auto& nm : row_meshes())
    for (BoundaryRule b : {BoundaryRule::edge_only, BoundaryRule::edge_and_corner})
      for (int d : {5, 7}) {
        SCOPED_TRACE(nm.name + ", degree " + std::to_string(d) + ", " + to_string(b));
        Mesh mesh = test::to_mesh(nm.poly);
        set_random_strip_intervals(mesh, 70 + std::uint64_t(d));
        QuadOptions opt;
        opt.degree = d;
        opt.boundary = b;
        opt.ev_rule = unmodified_rule();
        const Eigen::MatrixXd M = level_matrix_by_probing(mesh, opt);
        EXPECT_GE(M.minCoeff(), -1e-15);
        EXPECT_LT((M.rowwise().sum().array() - 1.0).abs().maxCoeff(), 1e-14);
      }
}

// plan_quad_level and quad_level_matrix (the public planning API) against the level
// subdivide_quad_mesh runs, on meshes with boundary under edge-only: the walled level, in full
// tables (it planned the charted, clamped level before, and refused both meshes).
TEST(WallsRows, PlanQuadLevel_OnAMeshWithBoundary_IsTheWalledLevel) {
  for (const auto& nm : {NamedMesh{"open grid 6x5", open_grid(6, 5, 82)},
                         NamedMesh{"half disc, boundary EV of valence 5", half_disc(4, 3, 81)}})
    for (int d : {3, 5}) {
      SCOPED_TRACE(nm.name + ", degree " + std::to_string(d));
      const Mesh mesh = test::to_mesh(nm.poly);
      QuadOptions opt;
      opt.degree = d;
      opt.boundary = BoundaryRule::edge_only;
      opt.ev_rule = unmodified_rule();
      const Eigen::MatrixXd probed = level_matrix_by_probing(mesh, opt);
      QuadLevel level;
      const std::string err = test::error_of([&] { level = plan_quad_level(mesh, opt); });
      ASSERT_EQ(err, "(no error)") << "subdivide_quad_mesh takes this mesh";
      const Eigen::MatrixXd planned = Eigen::MatrixXd(quad_level_matrix(level));
      ASSERT_EQ(planned.rows(), probed.rows());
      ASSERT_EQ(planned.cols(), probed.cols());
      Eigen::Index r = 0, col = 0;
      const double diff = (planned - probed).cwiseAbs().maxCoeff(&r, &col);
      EXPECT_LT(diff, 1e-14) << "output vertex " << r << ", input vertex " << col << ": planned "
                             << planned(r, col) << ", subdivide_quad_mesh " << probed(r, col);
    }
}

}  // namespace
}  // namespace nurbsub
