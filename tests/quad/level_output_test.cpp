// What the last level hands back besides its points, and what topology_from_mesh reads off a
// mesh: the output's edge intervals (stored, persistent so that an .om file keeps them, with
// the values the knot split gives) in every branch of the last level, and the valences and
// vertex halfedges of meshes with boundary, polygons and isolated vertices, each against
// OpenMesh's own accessors and circulators.
#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/Utils/PropertyManager.hh>
#include <cstddef>
#include <limits>
#include <sstream>

#include "nurbsub/kernel/errors.hpp"
#include "quad_support.hpp"

namespace nurbsub::test {
namespace {

using VH = Mesh::VertexHandle;
using HH = Mesh::HalfedgeHandle;

// Whether m has the edge interval property and OpenMesh writes it into .om files.
bool has_persistent_intervals(Mesh& m) {
  OpenMesh::EPropHandleT<double> ph;
  return m.get_property_handle(ph, kQuadIntervalProperty) && m.property(ph).persistent();
}

// Whether m's intervals come back from an .om file written and read by OpenMesh alone.
bool om_file_keeps_intervals(const Mesh& m) {
  std::stringstream file(std::ios::in | std::ios::out | std::ios::binary);
  if (!OpenMesh::IO::write_mesh(m, file, ".om", OpenMesh::IO::Options::Binary)) return false;
  Mesh back;
  OpenMesh::IO::Options opt = OpenMesh::IO::Options::Binary;
  if (!OpenMesh::IO::read_mesh(back, file, ".om", opt)) return false;
  return OpenMesh::hasProperty<OpenMesh::EdgeHandle, double>(back, kQuadIntervalProperty) &&
         back.n_edges() == m.n_edges() && edge_intervals(back) == edge_intervals(m);
}

// The interval stored on the edge of `out` between vertices a and b (NaN, and a failure, when
// there is no such edge).
double between(const Mesh& out, const std::vector<double>& iv, int a, int b) {
  const HH h = out.find_halfedge(VH(a), VH(b));
  EXPECT_TRUE(h.is_valid()) << "no edge " << a << "-" << b;
  return h.is_valid() ? iv[std::size_t(out.edge_handle(h).idx())] : std::numeric_limits<double>::quiet_NaN();
}

// An odd degree level's output, numbered as the refinement (the input's vertices, then a point
// per input edge, then one per input face), against the split of the input's intervals with
// ratio r, found through the input's circulators: the two halves of edge e are r I and I - r I
// (in either order, as the strip's orientation has it), and the inner edge from e's point to
// f's point has the interval of the half opposite it in its refined quad, the half of the
// edge before e in f at their common corner.
void expect_split_intervals(const Mesh& in, const Mesh& out, double r) {
  const std::vector<double> input = edge_intervals(in), output = edge_intervals(out);
  const int nV = int(in.n_vertices()), nE = int(in.n_edges());
  ASSERT_EQ(out.n_vertices(), in.n_vertices() + in.n_edges() + in.n_faces());
  for (auto e : in.edges()) {
    const double I = input[std::size_t(e.idx())], a = r * I, b = I - a;
    const double x = between(out, output, in.from_vertex_handle(e.halfedge(0)).idx(), nV + e.idx());
    const double y = between(out, output, in.to_vertex_handle(e.halfedge(0)).idx(), nV + e.idx());
    EXPECT_TRUE((x == a && y == b) || (x == b && y == a))
        << "edge " << e.idx() << ": halves " << x << ", " << y << " of " << I << " split at " << r;
  }
  for (auto f : in.faces())
    for (auto h : in.fh_range(f)) {
      const int corner = in.from_vertex_handle(h).idx();
      const double inner = between(out, output, nV + h.edge().idx(), nV + nE + f.idx());
      const double half = between(out, output, corner, nV + h.prev().edge().idx());
      EXPECT_EQ(inner, half) << "face " << f.idx() << ", edge " << h.edge().idx();
    }
}

// An odd degree output built with its intervals has the links of the mesh written from the
// refined topology, element for element.
void expect_links_of_refinement(const Mesh& in, const Mesh& out) {
  const PolyTopology r = refine_topology(topology_from_mesh(in));
  const Mesh ref = mesh_from_topology(r, std::vector<std::array<double, 3>>(std::size_t(r.vertex_count), {0.0, 0.0, 0.0}));
  expect_same_links(out, ref);
}

TEST(QuadLevelOutput, StoredIntervals_ArePersistent_WithTheSplitValues_InEveryBranch) {
  const Mesh plain = to_mesh(spinning_top(5, 3, 41));
  Mesh uniform = plain;  // equal intervals stored: a compact level
  set_edge_intervals(uniform, std::vector<double>(uniform.n_edges(), 2.0));
  Mesh strips = plain;  // an interval per strip: a level that is not compact
  {
    const PolyTopology t = topology_from_mesh(strips);
    const Strips s = find_strips(t);
    std::vector<double> iv(strips.n_edges());
    for (std::size_t e = 0; e < iv.size(); ++e) iv[e] = 0.75 + 0.5 * double(s.of_edge[e] % 3);
    set_edge_intervals(strips, iv);
  }
  for (int d : {3, 5}) {
    const QuadOptions opt{.levels = 1, .degree = d, .ev_rule = unmodified_rule()};
    // Compact, with intervals stored: every refined edge has half of them.
    Mesh a = subdivide_quad_mesh(uniform, opt);
    ASSERT_TRUE(has_persistent_intervals(a)) << "degree " << d;
    EXPECT_TRUE(om_file_keeps_intervals(a)) << "degree " << d;
    for (const double h : edge_intervals(a)) ASSERT_EQ(h, 1.0) << "degree " << d;
    expect_split_intervals(uniform, a, 0.5);
    // Not compact, with intervals stored.
    Mesh b = subdivide_quad_mesh(strips, opt);
    ASSERT_TRUE(has_persistent_intervals(b)) << "degree " << d;
    EXPECT_TRUE(om_file_keeps_intervals(b)) << "degree " << d;
    expect_split_intervals(strips, b, 0.5);
    expect_links_of_refinement(strips, b);
    // No intervals stored, but a ratio that makes the refined ones unequal.
    QuadOptions skew = opt;
    skew.ratio = 0.25;
    Mesh c = subdivide_quad_mesh(plain, skew);
    ASSERT_TRUE(has_persistent_intervals(c)) << "degree " << d;
    EXPECT_TRUE(om_file_keeps_intervals(c)) << "degree " << d;
    expect_split_intervals(plain, c, 0.25);
    // No intervals stored and all equal: none in the output either.
    Mesh n = subdivide_quad_mesh(plain, opt);
    EXPECT_FALSE((OpenMesh::hasProperty<OpenMesh::EdgeHandle, double>(n, kQuadIntervalProperty)));
  }
  // Even degree (the dual's numbering; only uniform knots have rules at its EVs, so its level
  // is compact): stored, persistent and halved when the input stored its intervals.
  for (int d : {2, 4}) {
    const QuadOptions opt{.levels = 1, .degree = d, .ev_rule = unmodified_rule()};
    Mesh a = subdivide_quad_mesh(uniform, opt);
    ASSERT_TRUE(has_persistent_intervals(a)) << "degree " << d;
    EXPECT_TRUE(om_file_keeps_intervals(a)) << "degree " << d;
    ASSERT_EQ(edge_intervals(a).size(), a.n_edges());
    for (const double h : edge_intervals(a)) ASSERT_EQ(h, 1.0) << "degree " << d;
    Mesh n = subdivide_quad_mesh(plain, opt);
    EXPECT_FALSE((OpenMesh::hasProperty<OpenMesh::EdgeHandle, double>(n, kQuadIntervalProperty)));
  }
}

// A 7 x 7 grid of vertices with boundary: a hole (one cell left out), one cell as two
// triangles, two cells merged into a hexagon, so that boundary halfedges, polygon faces and
// vertices of valence 2 to 4 (more than the walks' and faces' prefetch distances) are met.
Poly open_polygon_grid() {
  Poly p;
  const int n = 7;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) p.points.push_back({double(i), double(j), 0.1 * double((i * j) % 3)});
  auto id = [&](int i, int j) { return i * n + j; };
  for (int i = 0; i + 1 < n; ++i)
    for (int j = 0; j + 1 < n; ++j) {
      if ((i == 4 && j == 1) || (i <= 1 && j == 5)) continue;
      if (i == 2 && j == 2) {
        p.faces.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
        p.faces.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
        continue;
      }
      p.faces.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  p.faces.push_back({id(0, 5), id(1, 5), id(2, 5), id(2, 6), id(1, 6), id(0, 6)});
  return p;
}

// Valences against OpenMesh's valence(); each vertex's halfedge against the lowest numbered
// of its outgoing halfedges with a face, numbered as topology_from_mesh documents (faces in
// order, each from the halfedge after its own), found with OpenMesh's circulators.
void expect_vertex_data(const Mesh& m, const std::string& name) {
  const PolyTopology t = topology_from_mesh(m);
  std::vector<Index> number(m.n_halfedges(), -1);
  Index q = 0;
  for (auto f : m.faces()) {
    const HH first = m.next_halfedge_handle(m.halfedge_handle(f));
    HH h = first;
    do {
      number[std::size_t(h.idx())] = q++;
      h = m.next_halfedge_handle(h);
    } while (h != first);
  }
  ASSERT_EQ(Index(t.valence.size()), Index(m.n_vertices())) << name;
  ASSERT_EQ(Index(t.vertex_halfedge.size()), Index(m.n_vertices())) << name;
  for (auto v : m.vertices()) {
    EXPECT_EQ(t.valence[std::size_t(v.idx())], Index(m.valence(v))) << name << ", vertex " << v.idx();
    Index lowest = std::numeric_limits<Index>::max();
    for (auto h : m.voh_range(v))
      if (!m.is_boundary(h)) lowest = std::min(lowest, number[std::size_t(h.idx())]);
    EXPECT_EQ(t.vertex_halfedge[std::size_t(v.idx())], lowest) << name << ", vertex " << v.idx();
  }
}

TEST(QuadLevelOutput, TopologyFromMesh_ValencesAndVertexHalfedges_AreOpenMeshs) {
  const Mesh open = to_mesh(open_polygon_grid());
  ASSERT_TRUE(std::any_of(open.halfedges_begin(), open.halfedges_end(), [&](HH h) { return open.is_boundary(h); }));
  expect_vertex_data(open, "open grid with polygons");
  expect_vertex_data(to_mesh(spinning_top(7, 4, 5)), "spinning top");
  expect_vertex_data(to_mesh(pentagonal_prism()), "pentagonal prism");
  // A mesh as subdivision hands it on, with faces written by formula.
  expect_vertex_data(subdivide_quad_mesh(to_mesh(pentagonal_prism()), {.levels = 1, .degree = 3, .ev_rule = unmodified_rule()}),
                     "refined prism");
}

TEST(QuadLevelOutput, TopologyFromMesh_IsolatedVertex_IsNamed) {
  // The walks read ahead reach the isolated vertex (it has no halfedge) before the check does.
  Mesh m = to_mesh(open_polygon_grid());
  const VH lone = m.add_vertex(Mesh::Point(9, 9, 9));
  ASSERT_GT(lone.idx(), 24);
  const std::string what = error_of([&] { topology_from_mesh(m); });
  EXPECT_NE(what.find("vertex " + std::to_string(lone.idx()) + " is isolated"), std::string::npos) << what;
}

TEST(QuadLevelOutput, TopologyFromMesh_VertexOnlyOnAnEdgeWithoutFaces_IsNamedIsolated) {
  // An edge of no face (links consistent, as an .om file may hold them) counts in no valence:
  // its ends are in no face, and are named so rather than walked from a halfedge they lack.
  Mesh m = to_mesh(open_polygon_grid());
  const VH a = m.add_vertex(Mesh::Point(9, 9, 9)), b = m.add_vertex(Mesh::Point(9, 8, 9));
  const HH h = m.new_edge(a, b), o = m.opposite_halfedge_handle(h);
  m.set_next_halfedge_handle(h, o);
  m.set_next_halfedge_handle(o, h);
  m.set_halfedge_handle(a, h);
  m.set_halfedge_handle(b, o);
  ASSERT_EQ(m.valence(a), 1u);
  const std::string what = error_of([&] { topology_from_mesh(m); });
  EXPECT_NE(what.find("vertex " + std::to_string(a.idx()) + " is isolated"), std::string::npos) << what;
}

}  // namespace
}  // namespace nurbsub::test
