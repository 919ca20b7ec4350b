// Knot data as OpenMesh properties: the layout of docs/spec/curves.md §7, surface -> mesh -> surface
// identity, defaults for plain grids, strip consistency checks.
#include <bit>
#include <cmath>
#include <cstdint>
#include <numeric>

#include "nurbsub/mesh/knot_properties.hpp"
#include "nurbsub/mesh/sample.hpp"
#include "support.hpp"

namespace nurbsub::test {
namespace {

using VH = Mesh::VertexHandle;

double edge_interval(const Mesh& m, int a, int b) {
  OpenMesh::EPropHandleT<double> h;
  EXPECT_TRUE(m.get_property_handle(h, kEdgeIntervalProperty));
  return m.property(h, m.edge_handle(m.find_halfedge(m.vertex_handle(unsigned(a)),
                                                     m.vertex_handle(unsigned(b)))));
}

double vertex_value(const Mesh& m, const char* name, int v) {
  OpenMesh::VPropHandleT<double> h;
  EXPECT_TRUE(m.get_property_handle(h, name)) << name;
  return m.property(h, m.vertex_handle(unsigned(v)));
}

// The typed mesh properties of grid knot data, each checked to be there and persistent.
GridKnotHeader knot_property(const Mesh& m) {
  std::size_t persistent = 0;
  for (auto it = m.mprops_begin(); it != m.mprops_end(); ++it)
    if (*it && (*it)->name().rfind("nurbsub:", 0) == 0) {
      EXPECT_TRUE((*it)->persistent()) << (*it)->name();
      ++persistent;
    }
  EXPECT_EQ(persistent, 14u);  // 5 per direction, the grid size and the corner
  const std::optional<GridKnotHeader> k = grid_knot_header(m);
  EXPECT_TRUE(k);
  return k.value_or(GridKnotHeader{});
}

template <class T>
void set_mesh_value(Mesh& m, const char* name, const T& value) {
  OpenMesh::MPropHandleT<T> h;
  ASSERT_TRUE(m.get_property_handle(h, name)) << name;
  m.property(h) = value;
}

TEST(KnotProperties, OddDegrees_IntervalsOnEdges) {
  // Cubic (m = 1): edge i -> i+1 carries interval i + 2; two intervals beyond each end.
  const Surface s = random_surface(3, 5, 6, 8, false, false, false, 1);
  const Mesh m = surface_to_mesh(s);
  const Index nv = 8;
  for (Index i = 0; i + 1 < 6; ++i)
    for (Index j = 0; j < nv; ++j)
      EXPECT_EQ(edge_interval(m, int(i * nv + j), int((i + 1) * nv + j)),
                s.u.intervals[std::size_t(i + 2)]);
  // Quintic (m = 2): edge j -> j+1 carries interval j + 3.
  for (Index i = 0; i < 6; ++i)
    for (Index j = 0; j + 1 < nv; ++j)
      EXPECT_EQ(edge_interval(m, int(i * nv + j), int(i * nv + j + 1)),
                s.v.intervals[std::size_t(j + 3)]);
  const GridKnotHeader k = knot_property(m);
  EXPECT_EQ(k.u.before.size(), 2u);
  EXPECT_EQ(k.u.after.size(), 2u);  // 6 + 3 intervals, 5 on edges
  EXPECT_EQ(k.v.before.size(), 3u);
  EXPECT_EQ(k.v.after.size(), 3u);
  EXPECT_EQ(k.u.before[1], s.u.intervals[1]);
  EXPECT_EQ(k.v.after[0], s.v.intervals[std::size_t(8 + 2)]);
  EXPECT_EQ(k.corner, (GridOrientation{0, 8}));
  EXPECT_EQ(k.nu, 6);
  EXPECT_EQ(k.nv, 8);
  EXPECT_EQ(k.u.degree, 3);
  EXPECT_EQ(k.v.degree, 5);
  EXPECT_FALSE(k.u.periodic);
  EXPECT_EQ(k.v.origin, s.v.origin);
  OpenMesh::VPropHandleT<double> none;
  EXPECT_FALSE(m.get_property_handle(none, kUIntervalProperty));
  EXPECT_FALSE(m.get_property_handle(none, kWeightProperty));
}

TEST(KnotProperties, EvenDegrees_IntervalsOnVertices) {
  // Quadratic (m = 1): point i carries interval i + 1; quartic (m = 2): point j carries j + 2.
  const Surface s = random_surface(2, 4, 5, 7, false, false, false, 2);
  const Mesh m = surface_to_mesh(s);
  for (Index i = 0; i < 5; ++i)
    for (Index j = 0; j < 7; ++j) {
      EXPECT_EQ(vertex_value(m, kUIntervalProperty, int(i * 7 + j)), s.u.intervals[std::size_t(i + 1)]);
      EXPECT_EQ(vertex_value(m, kVIntervalProperty, int(i * 7 + j)), s.v.intervals[std::size_t(j + 2)]);
    }
  const GridKnotHeader k = knot_property(m);
  EXPECT_EQ(k.u.before.size(), 1u);
  EXPECT_EQ(k.u.after.size(), 1u);
  EXPECT_EQ(k.v.before.size(), 2u);
  EXPECT_EQ(k.v.after.size(), 2u);
  OpenMesh::EPropHandleT<double> none;
  EXPECT_FALSE(m.get_property_handle(none, kEdgeIntervalProperty));
}

TEST(KnotProperties, MixedDegrees_EdgesOfTheEvenDirectionHoldNaN) {
  const Surface s = random_surface(3, 2, 5, 4, false, false, false, 3);
  const Mesh m = surface_to_mesh(s);
  EXPECT_EQ(edge_interval(m, 0, 4), s.u.intervals[2]);
  EXPECT_TRUE(std::isnan(edge_interval(m, 0, 1)));
  EXPECT_EQ(vertex_value(m, kVIntervalProperty, 2), s.v.intervals[3]);
}

TEST(KnotProperties, Periodic_OneIntervalPerEdgeOrPoint) {
  const Surface odd = random_surface(3, 3, 5, 4, true, true, false, 4);
  const Mesh mo = surface_to_mesh(odd);
  for (Index i = 0; i < 5; ++i)
    EXPECT_EQ(edge_interval(mo, int(i * 4 + 1), int(((i + 1) % 5) * 4 + 1)),
              odd.u.intervals[std::size_t(i)]);
  EXPECT_EQ(edge_interval(mo, 3, 0), odd.v.intervals[3]);
  const Surface even = random_surface(2, 4, 5, 4, true, true, false, 5);
  const Mesh me = surface_to_mesh(even);
  for (Index i = 0; i < 5; ++i)
    EXPECT_EQ(vertex_value(me, kUIntervalProperty, int(i * 4 + 2)), even.u.intervals[std::size_t(i)]);
  const GridKnotHeader k = knot_property(me);
  EXPECT_TRUE(k.u.before.empty());
  EXPECT_TRUE(k.v.after.empty());
  EXPECT_TRUE(k.u.periodic);
}

TEST(KnotProperties, AllPropertiesPersistent) {
  const Mesh m = surface_to_mesh(random_surface(3, 2, 5, 4, false, true, true, 6));
  OpenMesh::EPropHandleT<double> e;
  ASSERT_TRUE(m.get_property_handle(e, kEdgeIntervalProperty));
  EXPECT_TRUE(m.property(e).persistent());
  for (const char* name : {kVIntervalProperty, kWeightProperty}) {
    OpenMesh::VPropHandleT<double> v;
    ASSERT_TRUE(m.get_property_handle(v, name)) << name;
    EXPECT_TRUE(m.property(v).persistent()) << name;
  }
  knot_property(m);
}

struct DegreeCase {
  int du, dv;
  bool pu, pv, rational;
};

class SurfaceMeshIdentity : public ::testing::TestWithParam<DegreeCase> {};

TEST_P(SurfaceMeshIdentity, SurfaceToMeshToSurface_BitExact) {
  const DegreeCase c = GetParam();
  for (unsigned seed = 0; seed < 4; ++seed) {
    const Index nu = c.du + 3 + seed, nv = c.dv + 2 + 2 * seed;
    const Surface s = random_surface(c.du, c.dv, nu, nv, c.pu, c.pv, c.rational, 100 + seed);
    const Mesh m = surface_to_mesh(s);
    EXPECT_EQ(Index(m.n_vertices()), nu * nv);
    EXPECT_EQ(Index(m.n_faces()), (c.pu ? nu : nu - 1) * (c.pv ? nv : nv - 1));
    EXPECT_TRUE(same_surface(mesh_to_surface(m), s));
  }
}

std::string degree_case_name(const ::testing::TestParamInfo<DegreeCase>& p) {
  const DegreeCase& c = p.param;
  return "degrees" + std::to_string(c.du) + std::to_string(c.dv) + (c.pu ? "_periodicU" : "") +
         (c.pv ? "_periodicV" : "") + (c.rational ? "_rational" : "");
}

INSTANTIATE_TEST_SUITE_P(
    Degrees, SurfaceMeshIdentity,
    ::testing::Values(DegreeCase{1, 1, false, false, false}, DegreeCase{2, 2, false, false, false},
                      DegreeCase{3, 3, false, false, false}, DegreeCase{2, 3, false, false, true},
                      DegreeCase{3, 2, false, false, false}, DegreeCase{4, 5, false, false, true},
                      DegreeCase{5, 4, false, false, false}, DegreeCase{3, 3, true, false, false},
                      DegreeCase{3, 2, false, true, true}, DegreeCase{2, 2, true, true, false},
                      DegreeCase{3, 3, true, true, true}, DegreeCase{1, 4, true, false, false},
                      DegreeCase{6, 7, false, false, false}),
    degree_case_name);

// The mesh with vertices renumbered and faces reordered, every property carried over and the
// stored corner renumbered: the surface must not depend on element order.
Mesh renumbered_copy(const Mesh& m, unsigned seed) {
  std::mt19937 rng(seed);
  std::vector<int> perm(m.n_vertices());
  std::iota(perm.begin(), perm.end(), 0);
  std::shuffle(perm.begin(), perm.end(), rng);
  std::vector<int> inverse(perm.size());
  for (std::size_t v = 0; v < perm.size(); ++v) inverse[std::size_t(perm[v])] = int(v);
  Mesh r;
  for (std::size_t k = 0; k < perm.size(); ++k)
    r.add_vertex(m.point(m.vertex_handle(unsigned(inverse[k]))));
  std::vector<std::vector<VH>> faces;
  for (auto f : m.faces()) {
    std::vector<VH> vs;
    for (auto v : m.fv_range(f)) vs.push_back(r.vertex_handle(unsigned(perm[std::size_t(v.idx())])));
    faces.push_back(vs);
  }
  std::shuffle(faces.begin(), faces.end(), rng);
  for (auto& f : faces) r.add_face(f);
  OpenMesh::EPropHandleT<double> e, re;
  if (m.get_property_handle(e, kEdgeIntervalProperty)) {
    r.add_property(re, kEdgeIntervalProperty);
    for (auto eh : m.edges()) {
      VH a = r.vertex_handle(unsigned(perm[std::size_t(m.from_vertex_handle(m.halfedge_handle(eh, 0)).idx())]));
      VH b = r.vertex_handle(unsigned(perm[std::size_t(m.to_vertex_handle(m.halfedge_handle(eh, 0)).idx())]));
      r.property(re, r.edge_handle(r.find_halfedge(a, b))) = m.property(e, eh);
    }
  }
  for (const char* name : {kUIntervalProperty, kVIntervalProperty, kWeightProperty}) {
    OpenMesh::VPropHandleT<double> v, rv;
    if (!m.get_property_handle(v, name)) continue;
    r.add_property(rv, name);
    for (auto vh : m.vertices())
      r.property(rv, r.vertex_handle(unsigned(perm[std::size_t(vh.idx())]))) = m.property(v, vh);
  }
  GridKnotHeader k = *grid_knot_header(m);
  k.corner = {perm[std::size_t(k.corner.origin)], perm[std::size_t(k.corner.u_next)]};
  set_grid_knot_header(r, k);
  return r;
}

TEST(KnotProperties, RenumberedMesh_GivesTheSameSurface) {
  const DegreeCase cases[] = {{3, 3, false, false, true}, {2, 3, false, true, false},
                              {3, 2, true, false, true}, {3, 4, true, true, false}};
  unsigned seed = 7;
  for (const DegreeCase& c : cases) {
    const Surface s = random_surface(c.du, c.dv, 7, 6, c.pu, c.pv, c.rational, ++seed);
    const Mesh r = renumbered_copy(surface_to_mesh(s), seed);
    EXPECT_TRUE(same_surface(mesh_to_surface(r), s)) << c.du << " " << c.dv << " " << c.pu << c.pv;
  }
}

TEST(KnotProperties, PlainGrid_UniformClampedDefaults) {
  Grid g(6, 5, 3);
  std::iota(g.coords.begin(), g.coords.end(), 0.0);
  const Surface s = mesh_to_surface(grid_to_plain_mesh(g, false, false));
  EXPECT_TRUE(same_direction(s.u, Direction::uniform(3, 6, false, true), "u"));
  EXPECT_TRUE(same_direction(s.v, Direction::uniform(3, 5, false, true), "v"));
  EXPECT_EQ(s.points.coords, g.coords);
  EXPECT_FALSE(s.rational());
  const Surface t = mesh_to_surface(grid_to_plain_mesh(g, true, false), MeshDefaults{2, 1});
  EXPECT_TRUE(same_direction(t.u, Direction::uniform(2, 6, true, true), "u"));
  EXPECT_TRUE(same_direction(t.v, Direction::uniform(1, 5, false, true), "v"));
}

TEST(KnotProperties, PlainGrid_TooFewPointsForTheDegree) {
  const Grid g(3, 5, 3);
  const std::string msg = input_error([&] { mesh_to_surface(grid_to_plain_mesh(g, false, false)); });
  EXPECT_CONTAINS(msg, "3 points along u; degree 3 needs at least 4");
  EXPECT_NO_THROW(mesh_to_surface(grid_to_plain_mesh(g, false, false), MeshDefaults{2, 3}));
}

TEST(KnotProperties, InconsistentEdgeStrip_NamesTheFace) {
  const Surface s = random_surface(3, 3, 6, 5, false, false, false, 20);
  Mesh m = surface_to_mesh(s);
  OpenMesh::EPropHandleT<double> e;
  m.get_property_handle(e, kEdgeIntervalProperty);
  // u edge (2,3)-(3,3): vertices 13 and 18; the face between rows 2 and 3 of strip 2 is face
  // (2,2), number 2 * 4 + 2.
  auto eh = m.edge_handle(m.find_halfedge(m.vertex_handle(13), m.vertex_handle(18)));
  m.property(e, eh) = std::nextafter(m.property(e, eh), 10.0);
  try {
    mesh_to_surface(m);
    FAIL() << "no error";
  } catch (const MeshElementError& err) {
    EXPECT_EQ(err.element, MeshElementError::Element::face);
    EXPECT_EQ(err.index, 10);
    EXPECT_CONTAINS(err.what(), "face 10: its two u edges carry different knot intervals");
  }
}

TEST(KnotProperties, NegativeZeroInAStrip_IsNotBitIdentical) {
  Surface s = random_surface(3, 3, 6, 5, false, false, false, 21);
  Mesh m = surface_to_mesh(s);
  OpenMesh::EPropHandleT<double> e;
  m.get_property_handle(e, kEdgeIntervalProperty);
  // v edges (0,0)-(0,1) and (1,0)-(1,1) carry v interval 2, which is 0 (clamped end).
  auto eh = m.edge_handle(m.find_halfedge(m.vertex_handle(5), m.vertex_handle(6)));
  m.property(e, eh) = -0.0;
  EXPECT_CONTAINS(input_error([&] { mesh_to_surface(m); }), "face 0: its two v edges");
}

TEST(KnotProperties, InconsistentVertexStrip_NamesTheFace) {
  const Surface s = random_surface(2, 2, 5, 5, false, false, false, 22);
  Mesh m = surface_to_mesh(s);
  OpenMesh::VPropHandleT<double> v;
  m.get_property_handle(v, kVIntervalProperty);
  m.property(v, m.vertex_handle(3 * 5 + 2)) = 0.125;  // point (3, 2): column j = 2
  const std::string msg = input_error([&] { mesh_to_surface(m); });
  EXPECT_CONTAINS(msg, "carry different v knot intervals");
  EXPECT_CONTAINS(msg, "vertices 12 and 17");
}

TEST(KnotProperties, MissingOrMalformedProperties_AreReported) {
  const Surface s = random_surface(3, 2, 5, 4, false, false, false, 23);
  Mesh m = surface_to_mesh(s);
  OpenMesh::VPropHandleT<double> v;
  m.get_property_handle(v, kVIntervalProperty);
  m.remove_property(v);
  EXPECT_CONTAINS(input_error([&] { mesh_to_surface(m); }), "no vertex property nurbsub:v_interval");
  {
    Mesh bad = surface_to_mesh(s);
    OpenMesh::MPropHandleT<double> origin;
    ASSERT_TRUE(bad.get_property_handle(origin, kUOriginProperty));
    bad.remove_property(origin);
    EXPECT_CONTAINS(input_error([&] { mesh_to_surface(bad); }), "no mesh property nurbsub:u_origin");
  }
  {
    Mesh bad = surface_to_mesh(s);
    set_mesh_value(bad, kUDegreeProperty, 0);
    EXPECT_CONTAINS(input_error([&] { mesh_to_surface(bad); }), "nurbsub:u_degree is 0, not a degree in 1..");
  }
  {
    Mesh bad = surface_to_mesh(s);
    set_mesh_value(bad, kVPointsProperty, 5);
    EXPECT_CONTAINS(input_error([&] { mesh_to_surface(bad); }),
                    "the mesh is a 5 x 4 (open x open) grid but its knot data");
  }
  {
    Mesh bad = surface_to_mesh(s);
    set_mesh_value(bad, kUAfterProperty, std::vector<double>{0.0});
    EXPECT_CONTAINS(input_error([&] { mesh_to_surface(bad); }), "u has 2 + 1 intervals beyond");
  }
}

TEST(KnotProperties, SurfaceToMesh_RejectsWhatAMeshCannotHold) {
  Surface s = random_surface(1, 1, 2, 2, true, false, false, 24);
  EXPECT_CONTAINS(input_error([&] { surface_to_mesh(s); }), "at least 3 points along u");
  Surface flat = random_surface(3, 3, 4, 4, false, false, false, 25);
  Grid g2(4, 4, 2);
  for (Index p = 0; p < 16; ++p) {
    g2.coords[std::size_t(2 * p)] = flat.points.coords[std::size_t(3 * p)];
    g2.coords[std::size_t(2 * p + 1)] = flat.points.coords[std::size_t(3 * p + 1)];
  }
  flat.points = g2;
  const Surface back = mesh_to_surface(surface_to_mesh(flat));
  EXPECT_EQ(back.points.dim, 3);
  EXPECT_EQ(back.points.point(1, 2)[1], flat.points.point(1, 2)[1]);
  EXPECT_EQ(back.points.point(1, 2)[2], 0.0);
}

TEST(KnotProperties, KnotData_MovesToAPlainMeshAndIsRemoved) {
  const Surface s = random_surface(2, 3, 6, 5, false, true, true, 26);
  const Mesh m = surface_to_mesh(s);
  const std::optional<GridKnots> k = grid_knots(m);
  ASSERT_TRUE(k);
  EXPECT_TRUE(same_direction(k->u, s.u, "u"));
  EXPECT_TRUE(same_direction(k->v, s.v, "v"));
  EXPECT_EQ(k->weights, s.weights);
  Mesh plain = grid_to_plain_mesh(s.points, false, true);
  EXPECT_FALSE(has_knot_data(plain));
  EXPECT_FALSE(grid_knots(plain));
  EXPECT_FALSE(stored_orientation(plain));
  const GridTopology g = recover_grid(plain, k->grid.orientation());
  EXPECT_TRUE(same_surface(grid_surface(plain, g, k->u, k->v, k->weights), s));
  set_knot_data(plain, g, k->u, k->v, k->weights);
  EXPECT_TRUE(has_knot_data(plain));
  EXPECT_TRUE(same_surface(mesh_to_surface(plain), s));
  EXPECT_EQ(stored_orientation(plain), (GridOrientation{0, 5}));
  EXPECT_EQ(knot_property(plain), knot_property(m));
  remove_knot_data(plain);
  EXPECT_FALSE(has_knot_data(plain));
  for (auto it = plain.mprops_begin(); it != plain.mprops_end(); ++it)
    EXPECT_FALSE(*it && (*it)->name().rfind("nurbsub:", 0) == 0) << (*it)->name();
}

}  // namespace
}  // namespace nurbsub::test

namespace nurbsub::test {
namespace {

// subdivide_mesh promises the mesh of the three-step path, bit for bit: points, faces and
// every knot property (its fast path and its fallbacks alike).
void expect_same_mesh(const Mesh& a, const Mesh& b) {
  ASSERT_EQ(a.n_vertices(), b.n_vertices());
  ASSERT_EQ(a.n_faces(), b.n_faces());
  for (auto v : a.vertices())
    for (int c = 0; c < 3; ++c)
      ASSERT_EQ(std::bit_cast<std::uint64_t>(a.point(v)[c]),
                std::bit_cast<std::uint64_t>(b.point(b.vertex_handle(unsigned(v.idx())))[c]))
          << "vertex " << v.idx();
  for (auto f : a.faces()) {
    std::vector<int> x, y;
    for (auto v : a.fv_range(f)) x.push_back(v.idx());
    for (auto v : b.fv_range(b.face_handle(unsigned(f.idx())))) y.push_back(v.idx());
    ASSERT_EQ(x, y);
  }
  EXPECT_EQ(knot_property(a), knot_property(b));
  OpenMesh::EPropHandleT<double> ea, eb;
  ASSERT_EQ(a.get_property_handle(ea, kEdgeIntervalProperty),
            b.get_property_handle(eb, kEdgeIntervalProperty));
  if (ea.is_valid()) {
    for (auto e : a.edges()) {
      const auto h = a.halfedge_handle(e, 0);
      const auto g = b.find_halfedge(b.vertex_handle(unsigned(a.from_vertex_handle(h).idx())),
                                     b.vertex_handle(unsigned(a.to_vertex_handle(h).idx())));
      ASSERT_EQ(std::bit_cast<std::uint64_t>(a.property(ea, e)),
                std::bit_cast<std::uint64_t>(b.property(eb, b.edge_handle(g))));
    }
  }
  for (const char* name : {kUIntervalProperty, kVIntervalProperty, kWeightProperty}) {
    OpenMesh::VPropHandleT<double> va, vb;
    ASSERT_EQ(a.get_property_handle(va, name), b.get_property_handle(vb, name)) << name;
    if (!va.is_valid()) continue;
    for (auto v : a.vertices())
      ASSERT_EQ(std::bit_cast<std::uint64_t>(a.property(va, v)),
                std::bit_cast<std::uint64_t>(b.property(vb, b.vertex_handle(unsigned(v.idx())))))
          << name;
  }
}

TEST(SubdivideMesh, SameMeshAsTheThreeStepPath) {
  int seed = 300;
  for (int du : {1, 2, 3, 4})
    for (int dv : {2, 3, 5})
      for (bool pu : {false, true})
        for (bool pv : {false, true})
          for (bool rational : {false, true})
            for (int levels : {1, 2}) {
              SCOPED_TRACE(testing::Message() << "d " << du << "," << dv << " periodic " << pu << pv
                                              << " rational " << rational << " levels " << levels);
              const Surface s = random_surface(du, dv, 6, 7, pu, pv, rational, ++seed);
              const Mesh m = surface_to_mesh(s);
              SubdivideOptions opt;
              opt.levels = levels;
              expect_same_mesh(subdivide_mesh(m, opt), surface_to_mesh(subdivide(mesh_to_surface(m), opt)));
            }
}

TEST(SubdivideMesh, PoliciesRatiosAndRenumberedVertices) {
  Surface s = random_surface(3, 2, 7, 6, false, false, false, 400);
  s.u.intervals[4] = 0.0;  // a double knot
  const Mesh m = surface_to_mesh(s);
  for (Multiplicity p : {Multiplicity::preserve, Multiplicity::grow, Multiplicity::filter}) {
    SubdivideOptions opt;
    opt.level.multiplicity = p;
    opt.level.ratio = 0.3;
    expect_same_mesh(subdivide_mesh(m, opt), surface_to_mesh(subdivide(mesh_to_surface(m), opt)));
  }
  // Vertices out of grid order take the general path, with the same result.
  const Mesh plain = mesh_from_faces(20, [] {
    std::vector<std::vector<int>> f = grid_faces(5, 4, false, false);
    for (auto& face : f)
      for (int& v : face) v = (v * 7) % 20;
    return f;
  }());
  expect_same_mesh(subdivide_mesh(plain), surface_to_mesh(subdivide(mesh_to_surface(plain))));
}

// Two grids of one mesh are the same when every node, edge and flag is.
::testing::AssertionResult same_grid(const GridTopology& a, const GridTopology& b) {
  if (a.nu != b.nu || a.nv != b.nv || a.periodic_u != b.periodic_u || a.periodic_v != b.periodic_v ||
      a.faces_follow_uv != b.faces_follow_uv)
    return ::testing::AssertionFailure() << "sizes or flags differ";
  for (Index i = 0; i < a.nu; ++i)
    for (Index j = 0; j < a.nv; ++j) {
      if (a.node(i, j) != b.node(i, j)) return ::testing::AssertionFailure() << "node " << i << "," << j;
      if (i < a.cells_u() && a.u_edge(i, j) != b.u_edge(i, j))
        return ::testing::AssertionFailure() << "u edge " << i << "," << j;
      if (j < a.cells_v() && a.v_edge(i, j) != b.v_edge(i, j))
        return ::testing::AssertionFailure() << "v edge " << i << "," << j;
    }
  return ::testing::AssertionSuccess();
}

TEST(SubdivideMesh, GridPassedAlong_SameMeshAndTheGridRecoveryFinds) {
  int seed = 500;
  for (int du : {2, 3})
    for (bool pu : {false, true})
      for (bool pv : {false, true})
        for (bool rational : {false, true})
          for (int levels : {1, 2}) {
            SCOPED_TRACE(testing::Message() << "d " << du << " periodic " << pu << pv << " rational "
                                            << rational << " levels " << levels);
            ++seed;
            const Mesh m = renumbered_copy(surface_to_mesh(random_surface(du, 3, 6, 7, pu, pv, rational, seed)),
                                           unsigned(seed));
            const GridTopology g = recover_grid(m, stored_orientation(m));
            SubdivideOptions opt;
            opt.levels = levels;
            GridTopology out_grid;
            const Mesh out = subdivide_mesh(m, opt, {}, &g, &out_grid);
            expect_same_mesh(out, subdivide_mesh(m, opt));
            EXPECT_TRUE(same_grid(out_grid, recover_grid(out, stored_orientation(out))));
            const std::optional<GridKnots> with = grid_knots(out, &out_grid), without = grid_knots(out);
            ASSERT_TRUE(with && without);
            EXPECT_TRUE(same_direction(with->u, without->u, "u"));
            EXPECT_TRUE(same_direction(with->v, without->v, "v"));
          }
}

TEST(SubdivideMesh, BadInputIsReportedAsBySubdivide) {
  Surface s = random_surface(3, 3, 5, 5, false, false, false, 401);
  Mesh m = surface_to_mesh(s);
  m.point(m.vertex_handle(7))[1] = std::nan("");
  EXPECT_THROW(subdivide_mesh(m), InputError);
  EXPECT_THROW(subdivide(mesh_to_surface(Mesh(m))), InputError);
}

}  // namespace
}  // namespace nurbsub::test
