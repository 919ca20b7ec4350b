// Stage tables on meshes with extraordinary vertices: rows sum to 1, no negative weights,
// symmetry under reversing or rotating the faces, the level as one matrix, and every refusal
// with its message.
#include <OpenMesh/Core/Utils/PropertyManager.hh>
#include <limits>
#include <map>

#include "nurbsub/kernel/errors.hpp"
#include "quad/regular_tiles.hpp"
#include "quad_support.hpp"
#include "tile_checks.hpp"

namespace nurbsub::test {
namespace {

// Whether `text` contains `part`, showing the text when it does not.
::testing::AssertionResult HasSubstr(const std::string& text, const std::string& part) {
  if (text.find(part) != std::string::npos) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "'" << text << "' does not contain '" << part << "'";
}

// Random interval per strip, written by vertex pair so that another mesh on the same vertices
// can get the same data.
std::map<std::pair<int, int>, double> random_strip_intervals(Mesh& mesh, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<char> done(mesh.n_edges(), 0);
  const PolyTopology t = topology_from_mesh(mesh);
  const Strips s = find_strips(t);
  std::vector<double> per_strip(std::size_t(s.count));
  for (auto& h : per_strip) h = std::exp(std::log(0.2) + unit(rng) * std::log(25.0));
  std::vector<double> iv(mesh.n_edges());
  for (std::size_t e = 0; e < iv.size(); ++e) iv[e] = per_strip[std::size_t(s.of_edge[e])];
  set_edge_intervals(mesh, iv);
  std::map<std::pair<int, int>, double> byv;
  for (auto e : mesh.edges()) {
    const auto h = mesh.halfedge_handle(e, 0);
    const int a = mesh.from_vertex_handle(h).idx(), b = mesh.to_vertex_handle(h).idx();
    byv[{std::min(a, b), std::max(a, b)}] = iv[std::size_t(e.idx())];
  }
  return byv;
}

void apply_intervals(Mesh& mesh, const std::map<std::pair<int, int>, double>& byv) {
  std::vector<double> iv(mesh.n_edges());
  for (auto e : mesh.edges()) {
    const auto h = mesh.halfedge_handle(e, 0);
    const int a = mesh.from_vertex_handle(h).idx(), b = mesh.to_vertex_handle(h).idx();
    iv[std::size_t(e.idx())] = byv.at({std::min(a, b), std::max(a, b)});
  }
  set_edge_intervals(mesh, iv);
}


TEST(QuadRules, EveryStageRow_SumsToOneWithoutNegativeWeights) {
  int checked = 0;
  for (int n : {5, 6, 8}) {
    Poly top = spinning_top(n, 3, std::uint64_t(n));
    for (int d : {3, 5, 7})
      for (const auto& rule : {unmodified_rule(), bounded_curvature_rule()}) {
        SCOPED_TRACE("n " + std::to_string(n) + ", d " + std::to_string(d) + ", " + rule->name());
        Mesh mesh = to_mesh(top);
        random_strip_intervals(mesh, std::uint64_t(10 * n + d));
        QuadOptions opt;
        opt.degree = d;
        opt.ev_rule = rule;
        const QuadLevel L = plan_quad_level(mesh, opt);
        ASSERT_EQ(L.stages.size(), std::size_t((d - 1) / 2 + 1 + (rule->name() == "bounded-curvature")));
        for (const Stage& s : L.stages)
          for (Index r = 0; r < s.output_size(); ++r) {
            double sum = 0;
            for (double w : s.weights(r)) {
              EXPECT_GE(w, 0.0) << s.name << " row " << r;
              sum += w;
            }
            EXPECT_NEAR(sum, 1.0, 1e-14) << s.name << " row " << r;
            ++checked;
          }
      }
  }
  EXPECT_GT(checked, 1000);
}

// Reversing every face, or starting every face at another corner, gives the same points
// (matched as sets: the numbering of edges and faces changes).
TEST(QuadRules, ReversedOrRotatedFaces_GiveTheSamePoints) {
  for (int d : {3, 5}) {
    Poly base = cube_ring(21);
    Mesh m0 = to_mesh(base);
    const auto iv = random_strip_intervals(m0, 5 + std::uint64_t(d));
    QuadOptions opt;
    opt.degree = d;
    opt.ev_rule = unmodified_rule();
    opt.levels = 2;
    const auto p0 = points_of(subdivide_quad_mesh(m0, opt));
    Poly rev = base, rot = base;
    for (auto& f : rev.faces) std::reverse(f.begin(), f.end());
    for (std::size_t k = 0; k < rot.faces.size(); ++k)
      std::rotate(rot.faces[k].begin(), rot.faces[k].begin() + long(k % 4), rot.faces[k].end());
    for (const Poly* p : {&rev, &rot}) {
      Mesh m = to_mesh(*p);
      apply_intervals(m, iv);
      const auto p1 = points_of(subdivide_quad_mesh(m, opt));
      const MatchResult r = match_points(p1, p0, 1e-14 * bbox_diagonal(base.points));
      EXPECT_TRUE(r.ok) << "degree " << d << ": " << r.why;
    }
  }
}

TEST(QuadRules, LevelMatrix_TimesPoints_GivesTheLevel) {
  Poly top = spinning_top(5, 3, 4);
  Mesh mesh = to_mesh(top);
  random_strip_intervals(mesh, 9);
  QuadOptions opt;
  opt.degree = 5;
  opt.ev_rule = bounded_curvature_rule();
  const auto M = quad_level_matrix(plan_quad_level(mesh, opt));
  const auto out = points_of(subdivide_quad_mesh(mesh, opt));
  ASSERT_EQ(M.rows(), Index(out.size()));
  ASSERT_EQ(M.cols(), Index(top.points.size()));
  Eigen::MatrixXd P(M.cols(), 3);
  for (Index i = 0; i < M.cols(); ++i)
    for (Index k = 0; k < 3; ++k) P(i, k) = top.points[std::size_t(i)][std::size_t(k)];
  const Eigen::MatrixXd R = M * P;
  for (Index i = 0; i < M.rows(); ++i) {
    EXPECT_NEAR(M.row(i).sum(), 1.0, 1e-13);
    for (Index k = 0; k < 3; ++k) EXPECT_NEAR(R(i, k), out[std::size_t(i)][std::size_t(k)], 1e-13);
  }
}

// With uniform knots subdivide_quad_mesh does not build full tables: regular points take their
// type's row, computed once, and where the mesh is regular far enough around them they come
// from tiles on the grid path's stencils (regular_tiles.hpp), which sum in another order. It
// must give what the full stage tables give, to rounding, for every rule (with and without a
// final stage) and odd degree, around EVs and non-quad faces (RegularTiles_* checks that the
// points no tile owns keep the table rows bit for bit).
TEST(QuadRules, UniformKnots_CompactLevel_EqualsTheFullTables) {
  struct Case {
    Poly poly;
    int degree;
    std::shared_ptr<const EvRule> rule;
  };
  const Poly prism = pentagonal_prism();  // two pentagons, five quads
  const std::vector<Case> cases = {
      {cube(11), 3, catmull_clark_rule()},        {spinning_top(5, 3, 12), 3, catmull_clark_rule()},
      {spinning_top(3, 4, 13), 3, bounded_curvature_rule()},
      {spinning_top(6, 4, 14), 5, bounded_curvature_rule()},
      {spinning_top(8, 5, 15), 7, unmodified_rule()}, {cube_ring(16), 5, unmodified_rule()},
      {prism, 3, catmull_clark_rule()},           {torus(6, 7, 17), 3, unmodified_rule()}};
  for (const Case& c : cases) {
    const Mesh mesh = to_mesh(c.poly);
    for (int levels : {1, 2}) {
      QuadOptions opt{.levels = levels, .degree = c.degree, .ev_rule = c.rule};
      const auto fast = points_of(subdivide_quad_mesh(mesh, opt));
      // The same levels from the full tables.
      Mesh cur = mesh;
      for (int l = 0; l < levels; ++l) {
        const QuadLevel L = plan_quad_level(cur, {.levels = 1, .degree = c.degree, .ev_rule = c.rule});
        const auto pts = apply_stages<P3>(L.stages, points_of(cur));
        cur = mesh_from_topology(L.output, pts);
      }
      const auto full = points_of(cur);
      ASSERT_EQ(fast.size(), full.size());
      const double tol = 4 * std::numeric_limits<double>::epsilon() * rounding_scale(full);
      double worst = 0;
      for (std::size_t i = 0; i < fast.size(); ++i) worst = std::max(worst, dist(fast[i], full[i]));
      const std::string what = std::to_string(c.poly.faces.size()) + " faces, degree " +
                               std::to_string(c.degree) + ", " + c.rule->name() + ", " +
                               std::to_string(levels) + " levels";
      EXPECT_LE(worst, tol) << what;
    }
  }
}

// The tiles of a compact level (regular_tiles.hpp), checked from outside: no tile quad has a
// corner within the stencil's reach of an EV (ring distance by breadth-first search), every
// refined point is written by at most one tile and exactly those it marks as owned, a torus is
// tiled whole, a refined cube mostly; and the level's points are the full tables' to rounding
// (of the coordinates: a torus far from the origin too) where a tile owns them, bit for bit
// elsewhere.
TEST(QuadRules, RegularTiles_StayClearOfEVs_AndGiveTheTablesResult) {
  const Mesh cube3 = subdivide_quad_mesh(to_mesh(cube(31)), {.levels = 3, .degree = 1, .ev_rule = nullptr});
  const Mesh top2 = subdivide_quad_mesh(to_mesh(spinning_top(5, 3, 32)), {.levels = 2, .degree = 1, .ev_rule = nullptr});
  const Mesh ring = to_mesh(torus(12, 10, 33));
  Poly far_poly = torus(12, 10, 34);  // rounding then scales with the coordinates, not the box
  for (auto& q : far_poly.points) q[0] += 1e4;
  const Mesh far_ring = to_mesh(far_poly);
  struct Case {
    const Mesh* mesh;
    const char* name;
    int degree;
    std::shared_ptr<const EvRule> rule;
    double min_owned;  // fraction of refined points owned by tiles
  };
  const std::vector<Case> cases = {
      {&cube3, "cube", 1, unmodified_rule(), 0.8},          {&cube3, "cube", 3, catmull_clark_rule(), 0.6},
      {&cube3, "cube", 5, bounded_curvature_rule(), 0.5},   {&cube3, "cube", 7, unmodified_rule(), 0.3},
      {&top2, "top", 3, bounded_curvature_rule(), 0.3},     {&ring, "torus", 3, unmodified_rule(), 1.0},
      {&ring, "torus", 9, unmodified_rule(), 1.0},          {&far_ring, "far torus", 3, unmodified_rule(), 1.0},
      {&far_ring, "far torus", 15, unmodified_rule(), 1.0}};
  for (const Case& c : cases) {
    const std::string what = std::string(c.name) + ", degree " + std::to_string(c.degree);
    const PolyTopology t = topology_from_mesh(*c.mesh);
    const tiles::Plan plan = tiles::plan(t, c.degree);
    const Index N = t.vertex_count + t.edge_count + t.face_count();
    // Ring distance of every vertex from the nearest EV.
    std::vector<int> ring_distance(std::size_t(t.vertex_count), INT32_MAX);
    std::vector<Index> frontier;
    for (Index v = 0; v < t.vertex_count; ++v)
      if (t.valence[std::size_t(v)] != 4) {
        ring_distance[std::size_t(v)] = 0;
        frontier.push_back(v);
      }
    for (std::size_t i = 0; i < frontier.size(); ++i) {
      const Index v = frontier[i];
      const Index h0 = t.vertex_halfedge[std::size_t(v)];
      Index h = h0;
      do {
        const Index w = t.to(h);
        if (ring_distance[std::size_t(w)] == INT32_MAX) {
          ring_distance[std::size_t(w)] = ring_distance[std::size_t(v)] + 1;
          frontier.push_back(w);
        }
        h = t.rotate(h);
      } while (h != h0);
    }
    for (TopoIndex b : plan.quads)
      for (Index k = 0; k < 4; ++k)
        ASSERT_GT(ring_distance[std::size_t(t.from[std::size_t((b & ~3) | ((b + k) & 3))])],
                  plan.rows.reach)
            << what << ": a tile quad is within reach of an EV";
    // Who writes what.
    const Index owned = check_ownership(t, c.degree, what);
    EXPECT_GE(double(owned), c.min_owned * double(N)) << what << ": " << owned << " of " << N;
    // The level against the full tables.
    const QuadOptions opt{.levels = 1, .degree = c.degree, .ev_rule = c.rule};
    const auto fast = points_of(subdivide_quad_mesh(*c.mesh, opt));
    const auto full = apply_stages<P3>(plan_quad_level(*c.mesh, opt).stages, points_of(*c.mesh));
    ASSERT_EQ(fast.size(), full.size());
    // A convex combination summed in another order: a few ulp of the coordinates, more terms
    // (higher degree) a few more.
    const double tol = (c.degree + 1) * std::numeric_limits<double>::epsilon() * rounding_scale(full);
    for (std::size_t p = 0; p < full.size(); ++p) {
      if (plan.owned[p])
        ASSERT_LE(dist(fast[p], full[p]), tol) << what << ", tiled point " << p;
      else
        ASSERT_EQ(fast[p], full[p]) << what << ", untiled point " << p;
    }
  }
}

// A compact level keeps its output intervals as one number: the output carries intervals only
// when the input stored some, and then every edge's is the input's quartered after two levels.
// Scaling every interval by 2 changes no point (a B-spline does not depend on the knots' scale,
// and the weights' ratios are exact under a power of 2).
TEST(QuadRules, UniformKnots_OutputIntervals_StoredOnlyWhereTheInputHadThem) {
  for (int d : {3, 5}) {
    const Mesh plain = to_mesh(spinning_top(5, 3, 21));
    Mesh scaled = plain;
    set_edge_intervals(scaled, std::vector<double>(scaled.n_edges(), 2.0));
    const QuadOptions opt{.levels = 2, .degree = d, .ev_rule = unmodified_rule()};
    Mesh a = subdivide_quad_mesh(plain, opt);
    Mesh b = subdivide_quad_mesh(scaled, opt);
    EXPECT_FALSE((OpenMesh::hasProperty<OpenMesh::EdgeHandle, double>(a, kQuadIntervalProperty)));
    ASSERT_TRUE((OpenMesh::hasProperty<OpenMesh::EdgeHandle, double>(b, kQuadIntervalProperty)));
    const std::vector<double> iv = edge_intervals(b);
    ASSERT_EQ(iv.size(), b.n_edges());
    for (std::size_t e = 0; e < iv.size(); ++e) ASSERT_EQ(iv[e], 0.5) << "edge " << e;
    EXPECT_EQ(points_of(a), points_of(b)) << "degree " << d;
  }
}

// Rows are split among threads only for large levels: a cube refined to 24576 quads, whose
// next level has about 98000 points.
TEST(QuadRules, Threads_GiveTheSameMesh) {
  const Mesh base = subdivide_quad_mesh(to_mesh(cube(21)), {.levels = 6, .degree = 1, .ev_rule = nullptr});
  for (int d : {3, 5}) {
    const Mesh one = subdivide_quad_mesh(base, {.levels = 1, .degree = d, .ev_rule = nullptr});
    const Mesh two = subdivide_quad_mesh(base, {.levels = 1, .degree = d, .ev_rule = nullptr, .ratio = 0.5, .threads = 2});
    ASSERT_GT(one.n_vertices(), 65536u);
    EXPECT_TRUE(points_of(one) == points_of(two)) << "degree " << d;
    // The same connectivity, link for link.
    ASSERT_EQ(one.n_halfedges(), two.n_halfedges());
    std::size_t differing = 0;
    for (auto h : one.halfedges())
      differing += one.to_vertex_handle(h) != two.to_vertex_handle(h) ||
                   one.next_halfedge_handle(h) != two.next_halfedge_handle(h) ||
                   one.face_handle(h) != two.face_handle(h);
    for (auto v : one.vertices()) differing += one.halfedge_handle(v) != two.halfedge_handle(v);
    for (auto f : one.faces()) differing += one.halfedge_handle(f) != two.halfedge_handle(f);
    EXPECT_EQ(differing, 0u) << "degree " << d;
  }
}

TEST(QuadRules, RationalWeights_AreSubdividedHomogeneously) {
  // Equal weights give the polynomial result and weight 1 everywhere.
  Poly c = cube(3);
  Mesh a = to_mesh(c), b = to_mesh(c);
  set_weights(b, std::vector<double>(8, 2.5));
  const Mesh ra = subdivide_quad_mesh(a), rb = subdivide_quad_mesh(b);
  const auto pa = points_of(ra), pb = points_of(rb);
  ASSERT_EQ(pa.size(), pb.size());
  for (std::size_t i = 0; i < pa.size(); ++i) EXPECT_LE(dist(pa[i], pb[i]), 1e-14);
  for (double w : vertex_weights(rb)) EXPECT_NEAR(w, 2.5, 1e-14);
}

// ---- refusals -------------------------------------------------------------------------------


TEST(QuadRefusals, InconsistentStrip_NamesTheFaceAndBothEdges) {
  Mesh m = to_mesh(torus(5, 6, 1));
  std::vector<double> iv(m.n_edges(), 1.0);
  iv[3] = 2.0;
  set_edge_intervals(m, iv);
  const std::string e = error_of([&] { subdivide_quad_mesh(m); });
  EXPECT_TRUE(HasSubstr(e, "opposite edges"));
  EXPECT_TRUE(HasSubstr(e, "face "));
  EXPECT_TRUE(HasSubstr(e, "edge 3 "));
}

TEST(QuadRefusals, NanNegativeZeroInterval_NameTheEdge) {
  for (double h : {std::nan(""), -1.0, 0.0}) {
    Mesh m = to_mesh(cube(1));
    std::vector<double> iv(m.n_edges(), 1.0);
    iv[5] = h;
    set_edge_intervals(m, iv);
    if (h == 0) set_strip_interval(m, Mesh::EdgeHandle(5), 0.0);  // a strip, to be consistent
    const std::string e = error_of([&] { subdivide_quad_mesh(m); });
    if (h == 0) {
      // Accepted away from extraordinary vertices; on a cube every vertex is one: the zero
      // strip through edge 5 is named (by one of its edges) with the vertex it is too close to.
      EXPECT_TRUE(HasSubstr(e, "too close to a zero interval"));
      EXPECT_TRUE(HasSubstr(e, "extraordinary vertex "));
      EXPECT_TRUE(HasSubstr(e, "edge "));
      continue;
    }
    EXPECT_TRUE(HasSubstr(e, "edge 5 "));
    EXPECT_TRUE(HasSubstr(e, std::isnan(h) ? "not finite" : "negative"));
  }
}

TEST(QuadRefusals, SingleQuad_TooNarrowForClampedEnds_NamesTheEdge) {
  // One quad without knot data: at degree 3 clamped ends need 3 quads from boundary to
  // boundary. The refusal is about the mesh, not about the default intervals (issue 26).
  Mesh m = mesh_from_polygons({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}}, {{0, 1, 2, 3}});
  QuadOptions clamped;
  clamped.boundary = BoundaryRule::clamped;
  const std::string e = error_of([&] { subdivide_quad_mesh(m, clamped); });
  EXPECT_TRUE(HasSubstr(e, "only 1 quad across from edge 0 (vertices 0 - 1)")) << e;
  EXPECT_FALSE(HasSubstr(e, "interval")) << e;
  // Degree 1 clamps nothing.
  QuadOptions o;
  o.degree = 1;
  EXPECT_NO_THROW(subdivide_quad_mesh(m, o));
  // The default rule, edge-only, takes it at every odd degree (as OpenSubdiv takes a single quad):
  // at degree 3 the four corners are crease vertices of the boundary loop, 3/4 V + 1/8 (A + B).
  for (int d : {3, 5, 7}) {
    QuadOptions eo;
    eo.degree = d;
    const Mesh out = subdivide_quad_mesh(m, eo);
    EXPECT_EQ(out.n_vertices(), 9u) << "degree " << d;
  }
  const Mesh out3 = subdivide_quad_mesh(m);
  const auto p0 = out3.point(Mesh::VertexHandle(0));
  EXPECT_DOUBLE_EQ(p0[0], 0.75 * 0 + 0.125 * (1 + 0));
  EXPECT_DOUBLE_EQ(p0[1], 0.75 * 0 + 0.125 * (0 + 1));
}

TEST(QuadRefusals, NonManifoldEdgeAndVertex_AreNamed) {
  std::vector<P3> pts(6, P3{0, 0, 0});
  for (std::size_t i = 0; i < pts.size(); ++i) pts[i] = {double(i), double(i * i % 5), double(i % 2)};
  EXPECT_TRUE(HasSubstr(error_of([&] { mesh_from_polygons(pts, {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}}); }), "edge (0, 1) is shared by 3 faces (non-manifold edge)"));
  // Two fans at vertex 0: triangles 0 1 2 and 0 3 4.
  EXPECT_TRUE(HasSubstr(error_of([&] { mesh_from_polygons(pts, {{0, 1, 2}, {0, 3, 4}}); }), "vertex 0 is not manifold"));
}

TEST(QuadRefusals, DuplicateFaceAndNonFinitePoint_AreNamed) {
  // A closed cube with one face given again, either way round: both faces named (before, an
  // edge "shared by 3 faces"). The JSON mesh reader and the Python module build through here.
  std::vector<P3> pts{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
  std::vector<std::vector<int>> cube{{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4}, {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 0, 4, 7}};
  for (const std::vector<int>& again : {std::vector<int>{6, 5, 1, 2}, std::vector<int>{2, 6, 5, 1}}) {
    auto faces = cube;
    faces.push_back(again);
    EXPECT_EQ(error_of([&] { mesh_from_polygons(pts, faces); }), "face 6 duplicates face 3 (the same vertices)");
  }
  pts[5][2] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(error_of([&] { mesh_from_polygons(pts, cube); }), "vertex 5: coordinate 2 (nan) is not finite");
}

TEST(QuadRefusals, NonOrientableSurface_IsNamed) {
  // A Moebius band of three quads.
  std::vector<P3> pts{{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {0, 1, 0}, {1, 1, 0}, {2, 1, 0}};
  const std::string e = error_of([&] { mesh_from_polygons(pts, {{0, 1, 4, 3}, {1, 2, 5, 4}, {2, 3, 0, 5}}); });
  EXPECT_TRUE(HasSubstr(e, "not orientable"));
  EXPECT_TRUE(HasSubstr(e, "edge ("));
}

// On an orientable surface every strip is orientable (its dual curve has a consistent left
// side), so a Moebius strip of quads needs a non-orientable surface, which an OpenMesh mesh
// cannot hold: the strip finder and the ratio check are run on flat topology instead, a
// Moebius band of three quads (rungs 0-3, 1-4, 2-5, glued with a half twist).
TEST(QuadRefusals, RatioOnNonOrientableStrip_IsRefused) {
  PolyTopology t;
  t.vertex_count = 6;
  const std::vector<std::array<Index, 4>> faces{{0, 1, 4, 3}, {1, 2, 5, 4}, {2, 3, 0, 5}};
  std::map<std::pair<Index, Index>, Index> edges;
  for (const auto& f : faces)
    for (std::size_t i = 0; i < 4; ++i) {
      const Index a = f[i], b = f[(i + 1) % 4];
      const auto key = std::make_pair(std::min(a, b), std::max(a, b));
      auto it = edges.find(key);
      if (it == edges.end()) {
        it = edges.emplace(key, Index(edges.size())).first;
        t.edge_halfedge.push_back(TopoIndex(t.from.size()));
      }
      t.from.push_back(TopoIndex(a));
      t.edge.push_back(TopoIndex(it->second));
      t.twin.push_back(-1);
    }
  t.edge_count = Index(edges.size());
  const Strips s = find_strips(t);
  const Index rung = t.edge[1];  // 1 - 4
  EXPECT_FALSE(s.orientable[std::size_t(s.of_edge[std::size_t(rung)])]);
  for (Index e : {t.edge[3], t.edge[5]})  // 3 - 0 and 2 - 5: the same strip
    EXPECT_EQ(s.of_edge[std::size_t(e)], s.of_edge[std::size_t(rung)]);
  std::vector<double> iv(std::size_t(t.edge_count), 1.0);
  std::vector<double> strip_ratio(std::size_t(s.count), std::nan(""));
  strip_ratio[std::size_t(s.of_edge[std::size_t(rung)])] = 0.3;
  EXPECT_TRUE(HasSubstr(error_of([&] { split_intervals(t, s, iv, 0.5, strip_ratio); }), "not orientable (a Moebius band)"));
  EXPECT_TRUE(HasSubstr(error_of([&] { split_intervals(t, s, iv, 0.3); }), "not orientable"));
  EXPECT_NO_THROW(split_intervals(t, s, iv, 0.5));
}

// On a closed orientable mesh every strip comes out orientable, and the strips of a torus
// grid are its rows and columns.
TEST(QuadRules, StripsOfATorus_AreItsRowsAndColumns) {
  const Mesh m = to_mesh(torus(5, 7, 3));
  const Strips s = find_strips(topology_from_mesh(m));
  EXPECT_EQ(s.count, 5 + 7);
  for (char o : s.orientable) EXPECT_TRUE(o);
  const Strips c = find_strips(topology_from_mesh(to_mesh(cube(1))));
  EXPECT_EQ(c.count, 3);
}

TEST(QuadRefusals, InconsistentRatiosAlongAStrip_AreNamed) {
  Mesh m = to_mesh(torus(5, 6, 2));
  set_strip_ratio(m, m.halfedge_handle(Mesh::EdgeHandle(0), 0), 0.3);
  auto p = OpenMesh::getProperty<OpenMesh::HalfedgeHandle, double>(m, kQuadRatioProperty);
  // Another edge of the same strip disagrees.
  const PolyTopology t = topology_from_mesh(m);
  const Strips s = find_strips(t);
  Index other = -1;
  for (Index e = 1; e < t.edge_count; ++e)
    if (s.of_edge[std::size_t(e)] == s.of_edge[0]) other = e;
  ASSERT_GE(other, 0);
  const auto h = m.halfedge_handle(Mesh::EdgeHandle(int(other)), 0);
  p[h] = p[h] == 0.3 ? 0.4 : 0.3;
  p[m.opposite_halfedge_handle(h)] = 1 - p[h];
  EXPECT_TRUE(HasSubstr(error_of([&] { subdivide_quad_mesh(m); }), "in the same strip"));
}

TEST(QuadRefusals, RulesAndDegrees_WithoutNumbers_AreRefused) {
  // The bounded-curvature table covers odd degrees 3 .. 15 and valences 3 .. 30.
  Mesh top7 = to_mesh(spinning_top(7, 2, 1));
  EXPECT_NO_THROW(subdivide_quad_mesh(top7, {.levels = 1, .degree = 5, .ev_rule = bounded_curvature_rule()}));
  Mesh top31 = to_mesh(spinning_top(31, 2, 1));
  EXPECT_TRUE(HasSubstr(error_of([&] { subdivide_quad_mesh(top31, {.levels = 1, .degree = 5, .ev_rule = bounded_curvature_rule()}); }), "valence 31"));
  Mesh c = to_mesh(cube(1));
  {
    Mesh nu = to_mesh(cube(1));
    random_strip_intervals(nu, 3);
    EXPECT_TRUE(HasSubstr(error_of([&] { subdivide_quad_mesh(nu, {.levels = 1, .degree = 4, .ev_rule = nullptr}); }), "not published"));
  }
  EXPECT_TRUE(HasSubstr(error_of([&] { subdivide_quad_mesh(c, {.levels = 1, .degree = 5, .ev_rule = catmull_clark_rule()}); }), "degree 3 only"));
  EXPECT_NO_THROW(subdivide_quad_mesh(c, {.levels = 1, .degree = 11, .ev_rule = bounded_curvature_rule()}));
  EXPECT_TRUE(HasSubstr(error_of([&] { subdivide_quad_mesh(c, {.levels = 1, .degree = 17, .ev_rule = bounded_curvature_rule()}); }), "odd degrees 3 .. 15"));
  EXPECT_TRUE(HasSubstr(error_of([] { ev_rule_from_string("loop"); }), "usage: unknown EV rule 'loop'"));
  EXPECT_EQ(ev_rule_from_string("bounded-curvature")->name(), "bounded-curvature");
}

TEST(QuadRefusals, NonQuadFaceWithNonUniformKnots_IsNamed) {
  Mesh m = mesh_from_polygons({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {0, 3, 2}});
  std::vector<double> iv(m.n_edges(), 1.0);
  iv[0] = 2;
  set_edge_intervals(m, iv);
  EXPECT_TRUE(HasSubstr(error_of([&] { subdivide_quad_mesh(m); }), "needs uniform knots"));
}

}  // namespace
}  // namespace nurbsub::test

namespace nurbsub::test {
namespace {

// The output carries its knot data and its numbering: one level, then another on the result,
// is two levels, bit for bit.
TEST(QuadRules, OutputMesh_CarriesItsKnotData) {
  for (int d : {3, 5}) {
    Mesh m = to_mesh(spinning_top(6, 3, 8));
    random_strip_intervals(m, 31 + std::uint64_t(d));
    const QuadOptions one{.levels = 1, .degree = d, .ev_rule = unmodified_rule()};
    // The second level takes the degree stored on the first level's output.
    const QuadOptions again{.levels = 1, .degree = 0, .ev_rule = unmodified_rule()};
    const QuadOptions two{.levels = 2, .degree = d, .ev_rule = unmodified_rule()};
    const Mesh a = subdivide_quad_mesh(subdivide_quad_mesh(m, one), again);
    const Mesh b = subdivide_quad_mesh(m, two);
    ASSERT_EQ(a.n_vertices(), b.n_vertices());
    EXPECT_EQ(stored_degree(a), d);
    const auto pa = points_of(a), pb = points_of(b);
    for (std::size_t i = 0; i < pa.size(); ++i) EXPECT_EQ(pa[i], pb[i]) << "vertex " << i;
    EXPECT_EQ(edge_intervals(a), edge_intervals(b));
  }
}

}  // namespace
}  // namespace nurbsub::test

namespace nurbsub::test {
namespace {

// The output mesh written by formula has the links of the one written from the refined
// topology, element for element (polygon faces included).
TEST(QuadRules, MeshFromRefinement_EqualsMeshFromRefinedTopology) {
  Poly prism;
  for (int z = 0; z < 2; ++z)
    for (int i = 0; i < 5; ++i) prism.points.push_back({std::cos(2 * kPi * i / 5), std::sin(2 * kPi * i / 5), double(z)});
  prism.faces = {{4, 3, 2, 1, 0}, {5, 6, 7, 8, 9}};
  for (int i = 0; i < 5; ++i) prism.faces.push_back({i, (i + 1) % 5, 5 + (i + 1) % 5, 5 + i});
  for (const Poly& p : {cube_ring(3), prism}) {
    const PolyTopology t = topology_from_mesh(to_mesh(p));
    const PolyTopology r = refine_topology(t);
    std::vector<std::array<double, 3>> pts(std::size_t(r.vertex_count));
    for (std::size_t i = 0; i < pts.size(); ++i) pts[i] = {double(i), 0.5 * double(i), 1.0};
    const Mesh a = mesh_from_refinement(t, pts), b = mesh_from_topology(r, pts);
    expect_same_links(a, b);
    if (HasFatalFailure()) return;
    // And the refined topology reads back from the mesh.
    const PolyTopology back = topology_from_mesh(a);
    EXPECT_EQ(back.from, r.from);
    EXPECT_EQ(back.twin, r.twin);
    EXPECT_EQ(back.edge, r.edge);
    EXPECT_EQ(back.vertex_halfedge, r.vertex_halfedge);
  }
}

}  // namespace
}  // namespace nurbsub::test

namespace nurbsub::test {
namespace {

TEST(QuadRefusals, DeletedElements_AreRefused) {
  Mesh m = to_mesh(cube(1));
  m.request_face_status();
  m.request_edge_status();
  m.request_vertex_status();
  m.delete_face(Mesh::FaceHandle(0), false);
  EXPECT_TRUE(HasSubstr(error_of([&] { subdivide_quad_mesh(m); }), "deleted elements"));
}

}  // namespace
}  // namespace nurbsub::test
