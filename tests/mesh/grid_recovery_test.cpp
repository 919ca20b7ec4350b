// Grid recovery from connectivity: rectangles, tubes and tori in any vertex and face order, the
// canonical orientation, hints, and every way a mesh can fail to be one structured grid.
#include <algorithm>
#include <numeric>

#include "nurbsub/mesh/grid_mesh.hpp"
#include "nurbsub/mesh/mesh_build.hpp"
#include "support.hpp"

namespace nurbsub::test {
namespace {

struct Shuffled {
  Mesh mesh;
  std::vector<int> original;  // original grid vertex (i * nv + j) of each new vertex
};

// The grid mesh with vertices renumbered, faces reordered and each face's corner list rotated
// (which keeps its orientation).
Shuffled shuffled_grid(int nu, int nv, bool pu, bool pv, unsigned seed) {
  std::mt19937 rng(seed);
  const int n = nu * nv;
  std::vector<int> perm(static_cast<std::size_t>(n));  // new index of each original vertex
  std::iota(perm.begin(), perm.end(), 0);
  std::shuffle(perm.begin(), perm.end(), rng);
  Shuffled s;
  s.original.resize(std::size_t(n));
  for (int v = 0; v < n; ++v) s.original[std::size_t(perm[std::size_t(v)])] = v;
  auto faces = grid_faces(nu, nv, pu, pv);
  std::shuffle(faces.begin(), faces.end(), rng);
  for (auto& f : faces) {
    for (int& v : f) v = perm[std::size_t(v)];
    std::rotate(f.begin(), f.begin() + std::uniform_int_distribution<int>(0, 3)(rng), f.end());
  }
  s.mesh = mesh_from_faces(n, faces);
  return s;
}

// The recovered grid is the original up to a symmetry of the grid: unit steps along u and v
// map to constant perpendicular unit steps of the original (cyclic where periodic).
void expect_grid_symmetry(const GridTopology& g, const std::vector<int>& original, int nu, int nv,
                          bool pu, bool pv) {
  auto at = [&](Index i, Index j) {
    const int o = original[std::size_t(g.node(i, j).idx())];
    return std::pair<int, int>(o / nv, o % nv);
  };
  auto step = [&](std::pair<int, int> a, std::pair<int, int> b) {
    int di = b.first - a.first, dj = b.second - a.second;
    if (pu) di = ((di % nu) + nu + 1) % nu - 1;  // into -1 .. nu - 2
    if (pv) dj = ((dj % nv) + nv + 1) % nv - 1;
    return std::pair<int, int>(di, dj);
  };
  const auto du = step(at(0, 0), at(1, 0)), dv = step(at(0, 0), at(0, 1));
  EXPECT_EQ(std::abs(du.first) + std::abs(du.second), 1);
  EXPECT_EQ(std::abs(dv.first) + std::abs(dv.second), 1);
  EXPECT_EQ(du.first * dv.first + du.second * dv.second, 0);
  for (Index i = 0; i < g.nu; ++i)
    for (Index j = 0; j < g.nv; ++j) {
      if (i + 1 < g.nu || g.periodic_u) {
        ASSERT_EQ(step(at(i, j), at((i + 1) % g.nu, j)), du);
      }
      if (j + 1 < g.nv || g.periodic_v) {
        ASSERT_EQ(step(at(i, j), at(i, (j + 1) % g.nv)), dv);
      }
    }
}

TEST(GridRecovery, Rectangle_NodesInRowMajorOrder) {
  const Mesh m = mesh_from_faces(8 * 5, grid_faces(8, 5, false, false));
  const GridTopology g = recover_grid(m);
  EXPECT_EQ(g.nu, 8);
  EXPECT_EQ(g.nv, 5);
  EXPECT_FALSE(g.periodic_u);
  EXPECT_FALSE(g.periodic_v);
  EXPECT_TRUE(g.faces_follow_uv);
  for (Index p = 0; p < 40; ++p) EXPECT_EQ(g.nodes[std::size_t(p)].idx(), p);
  EXPECT_EQ(g.orientation(), (GridOrientation{0, 5}));
}

TEST(GridRecovery, Tube_UIsThePeriodicDirection) {
  const Mesh m = mesh_from_faces(7 * 4, grid_faces(7, 4, true, false));
  const GridTopology g = recover_grid(m);
  EXPECT_EQ(g.nu, 7);
  EXPECT_EQ(g.nv, 4);
  EXPECT_TRUE(g.periodic_u);
  EXPECT_FALSE(g.periodic_v);
  for (Index p = 0; p < 28; ++p) EXPECT_EQ(g.nodes[std::size_t(p)].idx(), p);
}

TEST(GridRecovery, TubePeriodicInV_WithoutHintIsTransposed_WithHintIsKept) {
  const Mesh m = mesh_from_faces(5 * 6, grid_faces(5, 6, false, true));
  const GridTopology canonical = recover_grid(m);
  EXPECT_EQ(canonical.nu, 6);
  EXPECT_EQ(canonical.nv, 5);
  EXPECT_TRUE(canonical.periodic_u);
  EXPECT_FALSE(canonical.periodic_v);
  const GridTopology hinted = recover_grid(m, GridOrientation{0, 6});
  EXPECT_EQ(hinted.nu, 5);
  EXPECT_EQ(hinted.nv, 6);
  EXPECT_FALSE(hinted.periodic_u);
  EXPECT_TRUE(hinted.periodic_v);
  EXPECT_TRUE(hinted.faces_follow_uv);
  for (Index p = 0; p < 30; ++p) EXPECT_EQ(hinted.nodes[std::size_t(p)].idx(), p);
}

TEST(GridRecovery, Torus_NodesInRowMajorOrder) {
  const Mesh m = mesh_from_faces(6 * 4, grid_faces(6, 4, true, true));
  const GridTopology g = recover_grid(m);
  EXPECT_EQ(g.nu, 6);
  EXPECT_EQ(g.nv, 4);
  EXPECT_TRUE(g.periodic_u);
  EXPECT_TRUE(g.periodic_v);
  for (Index p = 0; p < 24; ++p) EXPECT_EQ(g.nodes[std::size_t(p)].idx(), p);
}

TEST(GridRecovery, SmallestPeriodicGrids) {
  const GridTopology tube = recover_grid(mesh_from_faces(3 * 2, grid_faces(3, 2, true, false)));
  EXPECT_EQ(tube.nu, 3);
  EXPECT_EQ(tube.nv, 2);
  const GridTopology torus = recover_grid(mesh_from_faces(3 * 3, grid_faces(3, 3, true, true)));
  EXPECT_EQ(torus.nu, 3);
  EXPECT_EQ(torus.nv, 3);
  EXPECT_TRUE(torus.periodic_u && torus.periodic_v);
  const GridTopology quad = recover_grid(mesh_from_faces(4, grid_faces(2, 2, false, false)));
  EXPECT_EQ(quad.nu, 2);
  EXPECT_EQ(quad.nv, 2);
}

struct ShapeCase {
  int nu, nv;
  bool pu, pv;
};

class ShuffledGrids : public ::testing::TestWithParam<ShapeCase> {};

TEST_P(ShuffledGrids, AnyVertexAndFaceOrder_RecoversTheGridUpToSymmetry) {
  const ShapeCase c = GetParam();
  for (unsigned seed = 1; seed <= 20; ++seed) {
    SCOPED_TRACE(seed);
    const Shuffled s = shuffled_grid(c.nu, c.nv, c.pu, c.pv, seed);
    const GridTopology g = recover_grid(s.mesh);
    ASSERT_EQ(g.nu * g.nv, c.nu * c.nv);
    EXPECT_EQ(int(g.periodic_u) + int(g.periodic_v), int(c.pu) + int(c.pv));
    EXPECT_TRUE(g.faces_follow_uv);
    expect_grid_symmetry(g, s.original, c.nu, c.nv, c.pu, c.pv);
    if (!c.pu && !c.pv) {
      // Canonical: the corner of lowest index is node (0, 0).
      int lowest = int(s.mesh.n_vertices());
      for (auto v : s.mesh.vertices())
        if (s.mesh.valence(v) == 2) lowest = std::min(lowest, v.idx());
      EXPECT_EQ(g.node(0, 0).idx(), lowest);
    }
    // With the original orientation as the hint, exactly the original grid comes back.
    std::vector<int> renumbered(s.original.size());
    for (std::size_t v = 0; v < s.original.size(); ++v)
      renumbered[std::size_t(s.original[v])] = int(v);
    const GridOrientation hint{renumbered[0], renumbered[std::size_t(c.nv)]};
    const GridTopology h = recover_grid(s.mesh, hint);
    ASSERT_EQ(h.nu, c.nu);
    ASSERT_EQ(h.nv, c.nv);
    EXPECT_EQ(h.periodic_u, c.pu);
    EXPECT_EQ(h.periodic_v, c.pv);
    for (Index p = 0; p < h.nu * h.nv; ++p)
      ASSERT_EQ(s.original[std::size_t(h.nodes[std::size_t(p)].idx())], p);
  }
}

std::string shape_name(const ::testing::TestParamInfo<ShapeCase>& p) {
  const ShapeCase& c = p.param;
  return std::to_string(c.nu) + "x" + std::to_string(c.nv) + (c.pu ? "_periodicU" : "") +
         (c.pv ? "_periodicV" : "");
}

INSTANTIATE_TEST_SUITE_P(Shapes, ShuffledGrids,
                         ::testing::Values(ShapeCase{7, 4, false, false},
                                           ShapeCase{5, 5, false, false},
                                           ShapeCase{2, 6, false, false},
                                           ShapeCase{9, 3, true, false},
                                           ShapeCase{4, 8, false, true},
                                           ShapeCase{6, 5, true, true},
                                           ShapeCase{3, 7, true, true}),
                         shape_name);

TEST(GridRecovery, ReversedFaces_HintStillGivesTheSameNodes) {
  auto faces = grid_faces(5, 4, false, false);
  for (auto& f : faces) std::reverse(f.begin(), f.end());
  const Mesh m = mesh_from_faces(20, faces);
  const GridTopology g = recover_grid(m, GridOrientation{0, 4});
  EXPECT_FALSE(g.faces_follow_uv);
  for (Index p = 0; p < 20; ++p) EXPECT_EQ(g.nodes[std::size_t(p)].idx(), p);
  // Without a hint the winding decides: u now runs along the first column.
  const GridTopology c = recover_grid(m);
  EXPECT_TRUE(c.faces_follow_uv);
  EXPECT_EQ(c.orientation(), (GridOrientation{0, 1}));
}

// --- rejections, each naming the element -------------------------------------------------

TEST(GridRecoveryErrors, Triangle_NamesTheFace) {
  auto faces = grid_faces(3, 3, false, false);
  faces.push_back({2, 5, 9});  // on the free side of boundary edge 2-5
  const std::string msg = input_error([&] { recover_grid(mesh_from_faces(10, faces)); });
  EXPECT_CONTAINS(msg, "face 4 has 3 vertices");
}

TEST(GridRecoveryErrors, Pentagon_NamesTheFace) {
  const Mesh m = mesh_from_faces(7, {{0, 1, 2, 3}, {1, 4, 5, 6, 2}});
  const std::string msg = input_error([&] { recover_grid(m); });
  EXPECT_CONTAINS(msg, "face 1 has 5 vertices");
}

TEST(GridRecoveryErrors, ExtraordinaryInteriorVertex_NamesTheVertex) {
  // Five quads around vertex 0.
  std::vector<std::vector<int>> faces;
  for (int k = 0; k < 5; ++k) faces.push_back({0, 1 + 2 * k, 2 + 2 * k, 1 + (2 * k + 2) % 10});
  const std::string msg = input_error([&] { recover_grid(mesh_from_faces(11, faces)); });
  EXPECT_CONTAINS(msg, "vertex 0 is extraordinary");
  EXPECT_CONTAINS(msg, "5 neighbours");
}

TEST(GridRecoveryErrors, ClosedCube_IsNotAGrid) {
  const Mesh m = mesh_from_faces(8, {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4},
                                     {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 0, 4, 7}});
  const std::string msg = input_error([&] { recover_grid(m); });
  EXPECT_CONTAINS(msg, "vertex 0 is extraordinary: it has 3 neighbours");
}

TEST(GridRecoveryErrors, Hole_NamesAVertexOfTheHole) {
  auto faces = grid_faces(4, 4, false, false);
  faces.erase(faces.begin() + 4);  // the middle face, corners 5, 9, 10, 6
  const std::string msg = input_error([&] { recover_grid(mesh_from_faces(16, faces)); });
  EXPECT_CONTAINS(msg, "hole");
  EXPECT_CONTAINS(msg, "vertex 5");
}

TEST(GridRecoveryErrors, HoleInATube_NamesAVertexOfTheHole) {
  auto faces = grid_faces(6, 4, true, false);
  faces.erase(faces.begin() + 3 * 3 + 1);  // face (3, 1): corners 13, 17, 18, 14
  const std::string msg = input_error([&] { recover_grid(mesh_from_faces(24, faces)); });
  EXPECT_CONTAINS(msg, "hole");
  EXPECT_CONTAINS(msg, "vertex 13");
}

TEST(GridRecoveryErrors, TwoComponents_NamesAStrayVertex) {
  auto faces = grid_faces(3, 3, false, false);
  faces.push_back({9, 10, 11, 12});
  const std::string msg = input_error([&] { recover_grid(mesh_from_faces(13, faces)); });
  EXPECT_CONTAINS(msg, "2 connected components");
  EXPECT_CONTAINS(msg, "vertex 9");
}

TEST(GridRecoveryErrors, IsolatedVertex_NamesIt) {
  const std::string msg =
      input_error([&] { recover_grid(mesh_from_faces(10, grid_faces(3, 3, false, false))); });
  EXPECT_CONTAINS(msg, "vertex 9 belongs to no face");
}

TEST(GridRecoveryErrors, NonManifoldVertex_NamesIt) {
  // Two grids sharing only vertex 3 (a corner of each).
  const Mesh m = mesh_from_faces(7, {{0, 1, 2, 3}, {3, 4, 5, 6}});
  const std::string msg = input_error([&] { recover_grid(m); });
  EXPECT_CONTAINS(msg, "vertex 3 is non-manifold");
}

TEST(GridRecoveryErrors, LShape_NamesTheConcaveCorner) {
  auto faces = grid_faces(3, 3, false, false);
  faces.pop_back();  // face (1, 1) gone: vertex 4 is a boundary vertex with 4 neighbours
  const std::string msg = input_error([&] { recover_grid(mesh_from_faces(8, faces)); });
  EXPECT_CONTAINS(msg, "boundary vertex 4 has 4 neighbours");
}

TEST(GridRecoveryErrors, TwistedTorus_IsNotATensorProductGrid) {
  // A 5 x 4 torus whose v lines close up shifted by 2 along u.
  const int nu = 5, nv = 4;
  std::vector<std::vector<int>> faces;
  auto v = [&](int i, int j) { return j == nv ? ((i + 2) % nu) * nv : (i % nu) * nv + j; };
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) faces.push_back({v(i, j), v(i + 1, j), v(i + 1, j + 1), v(i, j + 1)});
  const std::string msg = input_error([&] { recover_grid(mesh_from_faces(nu * nv, faces)); });
  EXPECT_CONTAINS(msg, "not a single structured grid");
  EXPECT_CONTAINS(msg, "vertex ");
}

TEST(GridRecoveryErrors, DamagedConnectivity_IsReportedNotFollowed) {
  Mesh m = mesh_from_faces(9, grid_faces(3, 3, false, false));
  const auto h = m.halfedge_handle(m.face_handle(0));
  m.set_next_halfedge_handle(h, m.halfedge_handle(m.face_handle(3)));
  EXPECT_CONTAINS(input_error([&] { recover_grid(m); }), "connectivity is inconsistent");
  Mesh n = mesh_from_faces(9, grid_faces(3, 3, false, false));
  n.set_vertex_handle(n.halfedge_handle(n.face_handle(1)), Mesh::VertexHandle(40));
  EXPECT_CONTAINS(input_error([&] { recover_grid(n); }), "links to an element that does not exist");
}

// check_links, as the .om reader runs it before anything follows the links: one broken link
// of each kind in a closed mesh (a 3 x 3 torus), each named, none followed.
TEST(CheckLinks, EveryKindOfBrokenLink_IsNamed) {
  const Mesh good = mesh_from_faces(9, grid_faces(3, 3, true, true));
  EXPECT_NO_THROW(check_links(good));
  using HH = Mesh::HalfedgeHandle;
  using VH = Mesh::VertexHandle;
  using FH = Mesh::FaceHandle;
  auto broken = [&](auto&& damage) {
    Mesh m = good;
    damage(m);
    return input_error([&] { check_links(m); });
  };
  const HH h = good.halfedge_handle(FH(0));
  ASSERT_TRUE(halfedge_links_match_openmesh());
  // A next link out of range (written alone: OpenMesh's setter would also write the prev link
  // of the halfedge it names, out of bounds), and one to a halfedge that is another's next.
  EXPECT_CONTAINS(broken([&](Mesh& m) {
                    set_halfedge_links(m, h, {m.face_handle(h).idx(), m.to_vertex_handle(h).idx(), 5000,
                                              m.prev_halfedge_handle(h).idx()});
                  }),
                  "links to an element that does not exist");
  EXPECT_CONTAINS(broken([&](Mesh& m) {
                    m.set_next_halfedge_handle(h, m.next_halfedge_handle(m.next_halfedge_handle(h)));
                  }),
                  "and its successor do not fit together");
  // A prev link that is not the inverse of next.
  EXPECT_CONTAINS(broken([&](Mesh& m) {
                    m.set_prev_halfedge_handle(m.next_halfedge_handle(h), m.opposite_halfedge_handle(h));
                  }),
                  "and its successor do not fit together");
  // A to-vertex out of range, and an edge from a vertex to itself.
  EXPECT_CONTAINS(broken([&](Mesh& m) { m.set_vertex_handle(h, VH(99)); }),
                  "links to an element that does not exist");
  EXPECT_CONTAINS(broken([&](Mesh& m) { m.set_vertex_handle(h, m.from_vertex_handle(h)); }),
                  "starts and ends at vertex");
  // A face whose halfedges form two loops (face 1's claimed by face 0), one whose halfedge is
  // not its own, and a face link out of range.
  EXPECT_CONTAINS(broken([&](Mesh& m) {
                    for (HH x : good.fh_range(FH(1))) m.set_face_handle(x, FH(0));
                  }),
                  "the halfedges of face 0 do not form one loop");
  EXPECT_CONTAINS(broken([&](Mesh& m) { m.set_halfedge_handle(FH(2), m.halfedge_handle(FH(3))); }),
                  "face 2 has a halfedge that is not in it");
  EXPECT_CONTAINS(broken([&](Mesh& m) { m.set_face_handle(h, FH(70)); }),
                  "links to an element that does not exist");
  // Vertex halfedges: out of range, not starting at the vertex, missing.
  EXPECT_CONTAINS(broken([&](Mesh& m) { m.set_halfedge_handle(VH(4), HH(7000)); }),
                  "vertex 4 has a halfedge that does not start at it");
  EXPECT_CONTAINS(broken([&](Mesh& m) { m.set_halfedge_handle(VH(4), m.halfedge_handle(VH(5))); }),
                  "vertex 4 has a halfedge that does not start at it");
  EXPECT_CONTAINS(broken([&](Mesh& m) { m.set_halfedge_handle(VH(4), HH()); }),
                  "vertex 4 has edges but no halfedge");
}

TEST(GridRecoveryErrors, EmptyMesh) {
  const std::string msg = input_error([&] { recover_grid(Mesh()); });
  EXPECT_CONTAINS(msg, "no faces");
}

TEST(GridRecoveryErrors, ElementErrorsCarryTheElement) {
  try {
    recover_grid(mesh_from_faces(7, {{0, 1, 2, 3}, {1, 4, 5, 6, 2}}));
    FAIL() << "no error";
  } catch (const MeshElementError& e) {
    EXPECT_EQ(e.element, MeshElementError::Element::face);
    EXPECT_EQ(e.index, 1);
  }
}

TEST(GridRecoveryErrors, BadHints_AreInputErrors) {
  const Mesh m = mesh_from_faces(12, grid_faces(4, 3, false, false));
  EXPECT_CONTAINS(input_error([&] { recover_grid(m, GridOrientation{0, 7}); }), "not neighbours");
  EXPECT_CONTAINS(input_error([&] { recover_grid(m, GridOrientation{4, 5}); }), "not a corner");
  EXPECT_CONTAINS(input_error([&] { recover_grid(m, GridOrientation{0, 99}); }), "vertex 99");
  const Mesh tube = mesh_from_faces(15, grid_faces(5, 3, true, false));
  EXPECT_CONTAINS(input_error([&] { recover_grid(tube, GridOrientation{1, 4}); }),
                  "not on a boundary");
}

}  // namespace
}  // namespace nurbsub::test

namespace nurbsub::test {
namespace {

// The cyclic order of a vertex's neighbours, rotated to start at the lowest index.
std::vector<int> ring(const Mesh& m, Mesh::VertexHandle v) {
  std::vector<int> r;
  for (auto w : m.vv_range(v)) r.push_back(w.idx());
  if (!r.empty()) std::rotate(r.begin(), std::min_element(r.begin(), r.end()), r.end());
  return r;
}

// build_grid_mesh writes OpenMesh's connectivity directly; add_face (OpenMesh's own
// incremental construction) is the oracle: the same faces in the same order and corners, the
// same boundary, neighbour rings in the same cyclic order, and every link consistent.
TEST(BuildGridMesh, SameMeshAsAddFace) {
  for (bool pu : {false, true})
    for (bool pv : {false, true})
      for (int nu : {2, 3, 4, 7})
        for (int nv : {2, 3, 5}) {
          if ((pu && nu < 3) || (pv && nv < 3)) continue;
          SCOPED_TRACE(testing::Message() << nu << " x " << nv << " pu " << pu << " pv " << pv);
          Grid g(nu, nv, 3);
          for (Index p = 0; p < Index(nu) * nv; ++p) g.coords[std::size_t(3 * p)] = double(p);
          GridTopology t;
          const Mesh fast = build_grid_mesh(g, pu, pv, &t);
          const Mesh slow = mesh_from_faces(nu * nv, grid_faces(nu, nv, pu, pv));
          ASSERT_EQ(fast.n_vertices(), slow.n_vertices());
          ASSERT_EQ(fast.n_edges(), slow.n_edges());
          ASSERT_EQ(fast.n_faces(), slow.n_faces());
          for (auto f : slow.faces()) {
            std::vector<int> a, b;
            for (auto v : slow.fv_range(f)) a.push_back(v.idx());
            for (auto v : fast.fv_range(fast.face_handle(unsigned(f.idx())))) b.push_back(v.idx());
            EXPECT_EQ(a, b) << "face " << f.idx();
          }
          for (auto v : slow.vertices()) {
            const auto w = fast.vertex_handle(unsigned(v.idx()));
            EXPECT_EQ(fast.point(w)[0], double(v.idx()));
            EXPECT_EQ(fast.is_boundary(w), slow.is_boundary(v)) << "vertex " << v.idx();
            EXPECT_EQ(fast.valence(w), slow.valence(v)) << "vertex " << v.idx();
            EXPECT_EQ(ring(fast, w), ring(slow, v)) << "vertex " << v.idx();
          }
          for (auto h : fast.halfedges()) {
            EXPECT_EQ(fast.prev_halfedge_handle(fast.next_halfedge_handle(h)), h);
            EXPECT_EQ(fast.from_vertex_handle(fast.next_halfedge_handle(h)), fast.to_vertex_handle(h));
            EXPECT_EQ(fast.face_handle(fast.next_halfedge_handle(h)), fast.face_handle(h));
          }
          for (auto v : fast.vertices()) EXPECT_EQ(fast.from_vertex_handle(fast.halfedge_handle(v)), v);
          // The topology's edges join the nodes they name; recovery finds the same grid (up to
          // its canonical choice: a tube's periodic direction is u).
          const GridTopology r = recover_grid(fast);
          const bool same = pu || !pv;
          const std::vector<const GridTopology*> both = {&t, &r};
          for (const GridTopology* x : both)
            for (Index i = 0; i < x->nu; ++i)
              for (Index j = 0; j < x->nv; ++j) {
                if (same) {
                  EXPECT_EQ(r.node(i, j), t.node(i, j));
                }
                if (i < x->cells_u()) {
                  const auto e = fast.find_halfedge(x->node(i, j), x->node((i + 1) % x->nu, j));
                  EXPECT_EQ(fast.edge_handle(e), x->u_edge(i, j));
                }
                if (j < x->cells_v()) {
                  const auto e = fast.find_halfedge(x->node(i, j), x->node(i, (j + 1) % x->nv));
                  EXPECT_EQ(fast.edge_handle(e), x->v_edge(i, j));
                }
              }
        }
}

// Recovery on an add_face mesh whose vertices are not in grid order still reports edges that
// join the nodes it names.
TEST(BuildGridMesh, RecoveredEdgesJoinTheirNodes) {
  const std::vector<int> perm = {5, 0, 7, 2, 9, 11, 1, 3, 10, 4, 6, 8};
  std::vector<std::vector<int>> faces = grid_faces(4, 3, true, false);
  for (auto& f : faces)
    for (int& v : f) v = perm[std::size_t(v)];
  const Mesh m = mesh_from_faces(12, faces);
  const GridTopology g = recover_grid(m);
  for (Index i = 0; i < g.nu; ++i)
    for (Index j = 0; j < g.nv; ++j) {
      if (i < g.cells_u()) {
        EXPECT_EQ(m.edge_handle(m.find_halfedge(g.node(i, j), g.node((i + 1) % g.nu, j))),
                  g.u_edge(i, j));
      }
      if (j < g.cells_v()) {
        EXPECT_EQ(m.edge_handle(m.find_halfedge(g.node(i, j), g.node(i, (j + 1) % g.nv))),
                  g.v_edge(i, j));
      }
    }
}

}  // namespace
}  // namespace nurbsub::test

namespace nurbsub::test {
namespace {

// Skipping the link checks on a consistent mesh changes nothing else: the same grid, the same
// errors for meshes that are not grids.
TEST(GridRecovery, TrustedLinks_SameGridAndSameErrors) {
  for (bool pu : {false, true})
    for (bool pv : {false, true}) {
      const Mesh m = mesh_from_faces(5 * 4, grid_faces(5, 4, pu, pv));
      const GridTopology a = recover_grid(m), b = recover_grid(m, std::nullopt, LinkCheck::trusted);
      EXPECT_EQ(a.nu, b.nu);
      EXPECT_EQ(a.nv, b.nv);
      EXPECT_EQ(a.nodes, b.nodes);
      EXPECT_EQ(a.u_edges, b.u_edges);
      EXPECT_EQ(a.v_edges, b.v_edges);
    }
  std::vector<std::vector<int>> faces = grid_faces(4, 4, false, false);
  faces.pop_back();
  faces.push_back({10, 14, 15});  // a triangle in the corner
  const Mesh bad = mesh_from_faces(16, faces);
  EXPECT_EQ(input_error([&] { recover_grid(bad); }),
            input_error([&] { recover_grid(bad, std::nullopt, LinkCheck::trusted); }));
}

}  // namespace
}  // namespace nurbsub::test
