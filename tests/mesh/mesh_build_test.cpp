// The direct mesh build against OpenMesh's own add_face: for every soup it takes, the very
// mesh that adding the faces one by one gives; every soup it refuses goes face by face, with
// the messages of before.
#include <algorithm>
#include <map>
#include <numeric>
#include <random>

#include "nurbsub/mesh/mesh_build.hpp"
#include "formats/mesh_text.hpp"
#include "support.hpp"

namespace nurbsub::test {
namespace {

using VH = Mesh::VertexHandle;
using FH = Mesh::FaceHandle;
using HH = Mesh::HalfedgeHandle;
using Faces = std::vector<std::vector<int>>;

// A soup as the parsers make it: vertex k on line k + 1, face f on line n + f + 1.
MeshText soup(int n_vertices, const Faces& faces) {
  MeshText t;
  for (int v = 0; v < n_vertices; ++v) {
    // Distinct points with full mantissas, so that a point copied wrong shows.
    t.points.emplace_back(v / 3.0, -v / 7.0, v * 0.1 + 1e-300);
    t.vertex_lines.push_back(v + 1);
  }
  for (const auto& f : faces) {
    t.corners.insert(t.corners.end(), f.begin(), f.end());
    t.face_starts.push_back(Index(t.corners.size()));
    t.face_lines.push_back(n_vertices + int(t.face_lines.size()) + 1);
  }
  return t;
}

// (On a copy of the points, which a successful build takes.)
bool build_fast(const MeshText& t, Mesh& m) {
  std::vector<Mesh::Point> points = t.points;
  const bool built = build_manifold_mesh(points, t.face_starts, t.corners, m);
  EXPECT_EQ(points.size(), built ? 0 : t.points.size()) << "points taken only when built";
  return built;
}

// The oracle: OpenMesh's add_face, face by face in order. False if one of them fails.
bool build_by_add_face(const MeshText& t, Mesh& m) {
  const bool was_enabled = omerr().is_enabled();
  omerr().disable();
  for (const Mesh::Point& p : t.points) m.add_vertex(p);
  bool ok = true;
  std::vector<VH> face;
  for (Index f = 0; f < t.face_count() && ok; ++f) {
    face.clear();
    for (Index c = t.face_starts[std::size_t(f)]; c < t.face_starts[std::size_t(f + 1)]; ++c)
      face.push_back(VH(t.corners[std::size_t(c)]));
    ok = m.add_face(face).is_valid();
  }
  if (was_enabled) omerr().enable();
  return ok;
}

// Every vertex with at most one boundary gap (add_face accepts some that have more).
bool all_vertices_manifold(const Mesh& m) {
  for (VH v : m.vertices())
    if (!m.is_manifold(v)) return false;
  return true;
}

// The same arrays: points bit for bit, every vertex's, face's and halfedge's handles.
::testing::AssertionResult identical(const Mesh& a, const Mesh& b) {
  if (a.n_vertices() != b.n_vertices() || a.n_edges() != b.n_edges() || a.n_faces() != b.n_faces())
    return ::testing::AssertionFailure() << "counts differ: " << a.n_vertices() << "/"
                                         << a.n_edges() << "/" << a.n_faces() << " vs "
                                         << b.n_vertices() << "/" << b.n_edges() << "/"
                                         << b.n_faces();
  for (VH v : a.vertices()) {
    for (int k = 0; k < 3; ++k)
      if (!same_bits(a.point(v)[k], b.point(v)[k]))
        return ::testing::AssertionFailure() << "point of vertex " << v.idx() << " differs";
    if (a.halfedge_handle(v) != b.halfedge_handle(v))
      return ::testing::AssertionFailure()
             << "halfedge of vertex " << v.idx() << ": " << a.halfedge_handle(v).idx() << " vs "
             << b.halfedge_handle(v).idx();
  }
  for (FH f : a.faces())
    if (a.halfedge_handle(f) != b.halfedge_handle(f))
      return ::testing::AssertionFailure() << "halfedge of face " << f.idx() << " differs";
  for (HH h : a.halfedges())
    if (a.to_vertex_handle(h) != b.to_vertex_handle(h) || a.face_handle(h) != b.face_handle(h) ||
        a.next_halfedge_handle(h) != b.next_halfedge_handle(h) ||
        a.prev_halfedge_handle(h) != b.prev_halfedge_handle(h))
      return ::testing::AssertionFailure() << "halfedge " << h.idx() << " differs";
  return ::testing::AssertionSuccess();
}

// `b` is a rotation of `a`.
bool same_cycle(const std::vector<int>& a, const std::vector<int>& b) {
  if (a.size() != b.size()) return false;
  if (a.empty()) return true;
  for (std::size_t s = 0; s < b.size(); ++s)
    if (b[s] == a[0]) {
      for (std::size_t k = 0; k < a.size(); ++k)
        if (a[k] != b[(s + k) % b.size()]) return false;
      return true;
    }
  return false;
}

// Boundary loops as vertex cycles, each turned to start at its lowest vertex, sorted.
std::vector<std::vector<int>> boundary_loops(const Mesh& m) {
  std::vector<std::vector<int>> loops;
  std::vector<bool> seen(m.n_halfedges(), false);
  for (HH h : m.halfedges()) {
    if (!m.is_boundary(h) || seen[std::size_t(h.idx())]) continue;
    std::vector<int> loop;
    for (HH g = h; !seen[std::size_t(g.idx())]; g = m.next_halfedge_handle(g)) {
      seen[std::size_t(g.idx())] = true;
      loop.push_back(m.to_vertex_handle(g).idx());
    }
    std::rotate(loop.begin(), std::min_element(loop.begin(), loop.end()), loop.end());
    loops.push_back(loop);
  }
  std::sort(loops.begin(), loops.end());
  return loops;
}

// The same mesh up to the numbering of edges and halfedges: points, faces (their vertices from
// their halfedge on), boundary flags, valences and cyclic neighbour orders of the vertices,
// boundary loops, manifoldness.
::testing::AssertionResult same_structure(const Mesh& a, const Mesh& b) {
  if (a.n_vertices() != b.n_vertices() || a.n_faces() != b.n_faces() || a.n_edges() != b.n_edges())
    return ::testing::AssertionFailure() << "counts differ";
  for (FH f : a.faces()) {
    std::vector<int> fa, fb;
    for (VH v : a.fv_range(f)) fa.push_back(v.idx());
    for (VH v : b.fv_range(f)) fb.push_back(v.idx());
    if (fa != fb)
      return ::testing::AssertionFailure() << "vertices of face " << f.idx() << " differ";
  }
  for (VH v : a.vertices()) {
    if (a.point(v) != b.point(v))
      return ::testing::AssertionFailure() << "point of vertex " << v.idx() << " differs";
    if (a.is_boundary(v) != b.is_boundary(v) || a.is_isolated(v) != b.is_isolated(v) ||
        a.valence(v) != b.valence(v) || a.is_manifold(v) != b.is_manifold(v))
      return ::testing::AssertionFailure() << "vertex " << v.idx() << " differs";
    std::vector<int> na, nb;
    for (VH w : a.vv_range(v)) na.push_back(w.idx());
    for (VH w : b.vv_range(v)) nb.push_back(w.idx());
    if (!same_cycle(na, nb))
      return ::testing::AssertionFailure() << "neighbours of vertex " << v.idx() << " differ";
  }
  if (boundary_loops(a) != boundary_loops(b))
    return ::testing::AssertionFailure() << "boundary loops differ";
  return ::testing::AssertionSuccess();
}

// OpenMesh's invariants, and its iterators and circulators working on them.
::testing::AssertionResult well_formed(const Mesh& m) {
  for (HH h : m.halfedges()) {
    const HH n = m.next_halfedge_handle(h), p = m.prev_halfedge_handle(h);
    if (!n.is_valid() || !p.is_valid() || m.prev_halfedge_handle(n) != h ||
        m.next_halfedge_handle(p) != h)
      return ::testing::AssertionFailure() << "next/prev of halfedge " << h.idx();
    if (m.to_vertex_handle(h) != m.from_vertex_handle(n) || !m.to_vertex_handle(h).is_valid())
      return ::testing::AssertionFailure() << "halfedge " << h.idx() << " does not chain";
    if (m.face_handle(n) != m.face_handle(h))
      return ::testing::AssertionFailure() << "halfedge " << h.idx() << " changes face";
    if (m.opposite_halfedge_handle(m.opposite_halfedge_handle(h)) != h ||
        m.to_vertex_handle(h) == m.from_vertex_handle(h))
      return ::testing::AssertionFailure() << "halfedge " << h.idx() << ": bad opposite";
    if (m.is_boundary(h) && m.is_boundary(m.opposite_halfedge_handle(h)))
      return ::testing::AssertionFailure() << "edge of halfedge " << h.idx() << " has no face";
  }
  std::size_t face_halfedges = 0;
  for (FH f : m.faces()) {
    std::size_t k = 0;
    for (HH h : m.fh_range(f)) {
      if (m.face_handle(h) != f || ++k > m.n_halfedges())
        return ::testing::AssertionFailure() << "loop of face " << f.idx();
    }
    if (k < 3 || k != m.valence(f))
      return ::testing::AssertionFailure() << "face " << f.idx() << " has " << k << " halfedges";
    face_halfedges += k;
  }
  std::size_t boundary = 0;
  for (HH h : m.halfedges()) boundary += m.is_boundary(h);
  if (face_halfedges + boundary != m.n_halfedges())
    return ::testing::AssertionFailure() << "halfedges outside every face and boundary loop";
  for (VH v : m.vertices()) {
    const HH h = m.halfedge_handle(v);
    if (!h.is_valid()) continue;
    if (m.from_vertex_handle(h) != v)
      return ::testing::AssertionFailure() << "halfedge of vertex " << v.idx() << " leaves another";
    std::size_t out = 0, boundary_out = 0;
    for (HH g : m.voh_range(v)) {
      if (m.from_vertex_handle(g) != v || ++out > m.n_halfedges())
        return ::testing::AssertionFailure() << "circulator around vertex " << v.idx();
      boundary_out += m.is_boundary(g);
    }
    if (boundary_out > 0 && !m.is_boundary(h))
      return ::testing::AssertionFailure()
             << "boundary vertex " << v.idx() << " without its boundary halfedge";
    if (out != m.valence(v)) return ::testing::AssertionFailure() << "valence of " << v.idx();
  }
  return ::testing::AssertionSuccess();
}

// Both builds of `t`; expects the fast one to take it exactly when it is a manifold add_face
// accepts, and then to give add_face's mesh. Returns whether the fast build took it.
bool check_against_add_face(const MeshText& t) {
  Mesh fast, reference;
  const bool fast_ok = build_fast(t, fast);
  const bool reference_ok = build_by_add_face(t, reference);
  EXPECT_EQ(fast_ok, reference_ok && all_vertices_manifold(reference))
      << "add_face " << (reference_ok ? "accepts" : "refuses") << " it";
  if (!fast_ok) {
    EXPECT_TRUE(fast.n_vertices() == 0 && fast.n_edges() == 0 && fast.n_faces() == 0)
        << "a refused soup leaves the mesh as it was";
  }
  if (fast_ok && reference_ok) {
    EXPECT_TRUE(identical(fast, reference));
    EXPECT_TRUE(same_structure(fast, reference));
    EXPECT_TRUE(well_formed(fast));
  }
  return fast_ok;
}

// The message of build_plain_mesh's error (on a copy: it takes the points).
std::string build_error(MeshText t) {
  return input_error([&] { build_plain_mesh(t, "m.obj"); });
}

TEST(MeshBuild, SampleFiles_AlsoThroughBuildPlainMesh) {
  for (const char* file :
       {"grid-crease.obj", "nurbs-cylinder.obj", "plain-grid.obj", "tube.obj", "torus.off"}) {
    SCOPED_TRACE(file);
    const std::string text = read_text(data_path(file));
    MeshText t =
        std::string(file).ends_with(".obj") ? parse_obj(text, file) : parse_off(text, file);
    EXPECT_TRUE(check_against_add_face(t));
    Mesh reference;
    ASSERT_TRUE(build_by_add_face(t, reference));
    EXPECT_TRUE(identical(build_plain_mesh(t, file), reference));
    EXPECT_TRUE(t.points.empty()) << "the points went into the mesh";
  }
}

TEST(MeshBuild, Grids_OpenTubeTorus) {
  for (int nu : {2, 3, 4, 7})
    for (int nv : {2, 3, 5, 16})
      for (bool pu : {false, true})
        for (bool pv : {false, true}) {
          if ((pu && nu < 3) || (pv && nv < 3)) continue;
          SCOPED_TRACE(::testing::Message() << nu << " x " << nv << " " << pu << pv);
          EXPECT_TRUE(check_against_add_face(soup(nu * nv, grid_faces(nu, nv, pu, pv))));
        }
}

TEST(MeshBuild, SingleFace_EmptyAndVerticesOnly) {
  EXPECT_TRUE(check_against_add_face(soup(3, {{0, 1, 2}})));
  EXPECT_TRUE(check_against_add_face(soup(7, {{6, 2, 4, 0, 1}})));  // the others isolated
  EXPECT_TRUE(check_against_add_face(soup(0, {})));
  EXPECT_TRUE(check_against_add_face(soup(4, {})));
}

TEST(MeshBuild, IsolatedVertex_KeepsNoHalfedge) {
  Faces faces = grid_faces(4, 4, false, false);
  for (auto& f : faces)
    for (int& v : f) v += v >= 5;  // vertex 5 in no face
  MeshText t = soup(17, faces);
  EXPECT_TRUE(check_against_add_face(t));
  Mesh m = build_plain_mesh(t, "m.obj");
  EXPECT_TRUE(m.is_isolated(VH(5)));
  EXPECT_EQ(m.n_vertices(), 17u);
}

TEST(MeshBuild, ClosedSurfaces_TetrahedronCubeOctahedron) {
  EXPECT_TRUE(check_against_add_face(soup(4, {{0, 1, 2}, {0, 3, 1}, {1, 3, 2}, {0, 2, 3}})));
  EXPECT_TRUE(check_against_add_face(soup(
      8, {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4}, {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 0, 4, 7}})));
  EXPECT_TRUE(check_against_add_face(soup(6, {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4},
                                              {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}})));
}

TEST(MeshBuild, TrianglesAndPentagons) {
  // Rows of vertices 0..4, 5..9 and 10..14, with vertices 15..18 inserted on the edges of
  // the middle row: the quads below and above become pentagons (a, b, c, m, d) and
  // (d, m, c, g, e); one of them cut into a triangle and a quad, one into three triangles.
  Faces mixed;
  for (int j = 0; j < 4; ++j) {
    const int a = j, b = j + 1, c = 5 + j + 1, m = 15 + j, d = 5 + j;
    const int e = 10 + j, g = 10 + j + 1;
    if (j == 1) {  // a triangle and a quad
      mixed.push_back({a, b, c});
      mixed.push_back({a, c, m, d});
    } else {
      mixed.push_back({a, b, c, m, d});
    }
    if (j == 2) {  // three triangles
      mixed.push_back({d, m, e});
      mixed.push_back({m, g, e});
      mixed.push_back({m, c, g});
    } else {
      mixed.push_back({d, m, c, g, e});
    }
  }
  EXPECT_TRUE(check_against_add_face(soup(19, mixed)));
}

// Triangles round vertex 0 on the ring 1..n: a disk, closed by a cap into a cone if asked.
Faces fan(int n, bool capped) {
  Faces faces;
  for (int i = 0; i < n; ++i) faces.push_back({0, 1 + i, 1 + (i + 1) % n});
  if (capped) {
    std::vector<int> cap;
    for (int i = n; i >= 1; --i) cap.push_back(i);
    faces.push_back(cap);
  }
  return faces;
}

TEST(MeshBuild, HighValence_FanCentres) {
  // Past 16 corners a vertex's list is searched sorted; vertex 0 is the lowest of every face.
  for (int n : {5, 16, 17, 40, 300}) {
    Faces gap = fan(n, false);
    gap.pop_back();  // vertex 0 on the boundary
    for (Faces faces : {fan(n, false), fan(n, true), gap}) {
      SCOPED_TRACE(::testing::Message() << n << " with " << faces.size() << " faces");
      EXPECT_TRUE(check_against_add_face(soup(n + 1, faces)));
      std::mt19937 rng{unsigned(n)};
      std::shuffle(faces.begin(), faces.end(), rng);
      EXPECT_TRUE(check_against_add_face(soup(n + 1, faces)));
    }
  }
  // Two fans meeting at vertex 0 (left to add_face), and a doubled face among many.
  Faces two = fan(20, false);
  two.erase(two.begin() + 10);
  two.erase(two.begin());
  EXPECT_FALSE(check_against_add_face(soup(21, two)));
  Faces doubled = fan(30, false);
  doubled.push_back({0, 12, 11});
  EXPECT_FALSE(check_against_add_face(soup(31, doubled)));
}

// A random polygon mesh on an nu x nv grid: quads, some cut into triangles, pairs of
// neighbours merged (triangles into quads, a quad and a triangle into a pentagon, two quads
// into a hexagon), faces removed at random (holes, now and then a vertex where two fans meet),
// faces and corners and vertices shuffled.
MeshText random_soup(std::mt19937& rng, int nu, int nv, bool pu, bool pv, double hole_rate) {
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  Faces faces;
  for (const auto& q : grid_faces(nu, nv, pu, pv)) {
    if (u01(rng) < 0.3) {
      faces.push_back({q[0], q[1], q[2]});
      faces.push_back({q[0], q[2], q[3]});
    } else if (u01(rng) < 0.3) {
      faces.push_back({q[0], q[1], q[3]});
      faces.push_back({q[1], q[2], q[3]});
    } else {
      faces.push_back(q);
    }
  }
  // Merges along directed edges, each face merged once at most.
  std::map<std::pair<int, int>, std::size_t> face_of;
  for (std::size_t f = 0; f < faces.size(); ++f)
    for (std::size_t c = 0; c < faces[f].size(); ++c)
      face_of[{faces[f][c], faces[f][(c + 1) % faces[f].size()]}] = f;
  std::vector<bool> merged(faces.size(), false), gone(faces.size(), false);
  for (std::size_t f = 0; f < faces.size(); ++f) {
    if (merged[f] || u01(rng) > 0.4) continue;
    const std::vector<int> A = faces[f];
    const std::size_t i = std::uniform_int_distribution<std::size_t>(0, A.size() - 1)(rng);
    const int a = A[i], b = A[(i + 1) % A.size()];
    auto it = face_of.find({b, a});
    if (it == face_of.end() || merged[it->second]) continue;
    const std::vector<int>& B = faces[it->second];
    std::vector<int> joined;
    for (std::size_t k = 0; k < A.size(); ++k) joined.push_back(A[(i + 1 + k) % A.size()]);
    const std::size_t j = std::size_t(std::find(B.begin(), B.end(), b) - B.begin());
    for (std::size_t k = 2; k < B.size(); ++k) joined.push_back(B[(j + k) % B.size()]);
    std::vector<int> sorted = joined;
    std::sort(sorted.begin(), sorted.end());
    if (std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end()) continue;
    merged[f] = merged[it->second] = true;
    gone[it->second] = true;
    faces[f] = joined;
  }
  Faces kept;
  for (std::size_t f = 0; f < faces.size(); ++f)
    if (!gone[f] && u01(rng) >= hole_rate) kept.push_back(faces[f]);
  std::shuffle(kept.begin(), kept.end(), rng);
  std::vector<int> relabel(std::size_t(nu * nv));
  std::iota(relabel.begin(), relabel.end(), 0);
  std::shuffle(relabel.begin(), relabel.end(), rng);
  for (auto& f : kept) {
    const long turn = std::uniform_int_distribution<long>(0, long(f.size()) - 1)(rng);
    std::rotate(f.begin(), f.begin() + turn, f.end());
    for (int& v : f) v = relabel[std::size_t(v)];
  }
  return soup(nu * nv, kept);
}

TEST(MeshBuild, RandomPolygonMeshes_AgreeWithAddFace) {
  std::mt19937 rng(20240611);
  int taken = 0, total = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const int nu = std::uniform_int_distribution<int>(3, 12)(rng);
    const int nv = std::uniform_int_distribution<int>(3, 12)(rng);
    const bool pu = trial % 4 >= 2, pv = trial % 2 == 1;
    const double hole_rate = trial % 3 == 0 ? 0.0 : trial % 3 == 1 ? 0.03 : 0.15;
    SCOPED_TRACE(::testing::Message() << "trial " << trial);
    taken += check_against_add_face(random_soup(rng, nu, nv, pu, pv, hole_rate));
    ++total;
    if (::testing::Test::HasFailure()) break;
  }
  // Most of them are manifolds; the rest had a vertex where two fans meet.
  EXPECT_GT(taken, total * 2 / 3);
  EXPECT_LT(taken, total);
}

// Faults put into random meshes: a face turned round, a face repeated (either way round), a
// face added on three vertices of a face. Whatever add_face makes of it, the fast build
// agrees or leaves it to add_face.
TEST(MeshBuild, RandomFaults_NeverTakenUnlessAddFaceMakesAManifold) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 300; ++trial) {
    SCOPED_TRACE(::testing::Message() << "trial " << trial);
    MeshText t = random_soup(rng, 5, 6, trial % 2 == 1, false, 0.05);
    if (t.face_count() < 2) continue;
    std::vector<std::vector<int>> faces;
    for (Index f = 0; f < t.face_count(); ++f)
      faces.emplace_back(t.corners.begin() + t.face_starts[std::size_t(f)],
                         t.corners.begin() + t.face_starts[std::size_t(f + 1)]);
    auto pick = [&] {
      return std::uniform_int_distribution<std::size_t>(0, faces.size() - 1)(rng);
    };
    switch (trial % 4) {
      case 0: {
        auto& f = faces[pick()];
        std::reverse(f.begin(), f.end());
        break;
      }
      case 1: {
        const std::vector<int> f = faces[pick()];
        faces.insert(faces.begin() + long(pick()), f);
        break;
      }
      case 2: {
        std::vector<int> f = faces[pick()];
        std::reverse(f.begin(), f.end());
        faces.insert(faces.begin() + long(pick()), f);
        break;
      }
      default: {
        const std::vector<int> f = faces[pick()];
        faces.push_back({f[0], f[1], f[2]});
        break;
      }
    }
    check_against_add_face(soup(int(t.vertex_count()), faces));
    if (::testing::Test::HasFailure()) break;
  }
}

// The fast build declines the soup, and build_plain_mesh's message for it.
void expect_left_to_add_face(const MeshText& t, const std::string& message) {
  Mesh m;
  EXPECT_FALSE(build_fast(t, m));
  EXPECT_EQ(build_error(t), message);
}

// The cases the fast build leaves to add_face, and the messages build_plain_mesh gives.
TEST(MeshBuildFallback, SameDirectionTwice_OrientationsDisagree) {
  const MeshText t = soup(4, {{0, 1, 2}, {1, 2, 3}});
  expect_left_to_add_face(t,
            "m.obj:6: face 1 runs along edge 1-2 the same way as face 0 (line 5): their "
            "orientations disagree");
}

TEST(MeshBuildFallback, SameDirectionTwice_WithTheOppositeAfterThem) {
  // Three faces on edge 0-1: the edge is named (at its third face), not the orientation of
  // the first two, which face by face is the first fault met.
  const MeshText t = soup(5, {{0, 1, 2}, {0, 1, 4}, {1, 0, 3}});
  expect_left_to_add_face(t,
            "m.obj:8: face 2: the edge between vertices 0 and 1 has 3 faces (non-manifold edge): "
            "faces 0 (line 6), 1 (line 7) and 2");
}

TEST(MeshBuildFallback, SameDirectionTwice_WithTheOppositeBeforeThem) {
  const MeshText t = soup(5, {{1, 0, 3}, {0, 1, 2}, {0, 1, 4}});
  expect_left_to_add_face(t, "m.obj:8: face 2: the edge between vertices 0 and 1 has 3 faces "
                             "(non-manifold edge): faces 0 (line 6), 1 (line 7) and 2");
}

TEST(MeshBuildFallback, ThreeFacesOnAnEdge) {
  const MeshText t = soup(5, {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}});
  expect_left_to_add_face(t, "m.obj:8: face 2: the edge between vertices 0 and 1 has 3 faces "
                             "(non-manifold edge): faces 0 (line 6), 1 (line 7) and 2");
}

TEST(MeshBuildFallback, BowTie_AddFaceAcceptsIt) {
  // Two triangles meeting at vertex 0 only: add_face makes a vertex with two gaps.
  MeshText t = soup(5, {{0, 1, 2}, {0, 3, 4}});
  Mesh m;
  EXPECT_FALSE(build_fast(t, m));
  Mesh reference;
  ASSERT_TRUE(build_by_add_face(t, reference));
  const Mesh built = build_plain_mesh(t, "m.obj");
  EXPECT_TRUE(t.points.empty()) << "taken by the build face by face too";
  EXPECT_FALSE(built.is_manifold(VH(0)));
  EXPECT_TRUE(identical(built, reference));
}

TEST(MeshBuildFallback, BowTie_SecondFanOnASurroundedVertex) {
  // A closed fan around vertex 0 (a cone), then one more face on it.
  const MeshText t = soup(6, {{0, 1, 2}, {0, 2, 3}, {0, 3, 1}, {1, 3, 2}, {0, 4, 5}});
  Mesh m;
  EXPECT_FALSE(build_fast(t, m));
  EXPECT_EQ(build_error(t),
            "m.obj:11: face 4: vertex 0 is already surrounded by faces (non-manifold vertex)");
}

TEST(MeshBuildFallback, BowTie_TwoClosedFans) {
  // Two tetrahedra sharing vertex 0: every edge has its two faces, vertex 0 two closed fans.
  const MeshText t = soup(7, {{0, 1, 2}, {0, 3, 1}, {1, 3, 2}, {0, 2, 3},
                              {0, 4, 5}, {0, 6, 4}, {4, 6, 5}, {0, 5, 6}});
  Mesh m;
  EXPECT_FALSE(build_fast(t, m));
  EXPECT_EQ(build_error(t),
            "m.obj:12: face 4: vertex 0 is already surrounded by faces (non-manifold vertex)");
  // The same faces taken in another order: add_face still refuses one of them.
  const MeshText mixed = soup(7, {{0, 1, 2}, {0, 4, 5}, {0, 3, 1}, {0, 6, 4}, {1, 3, 2},
                                  {4, 6, 5}, {0, 2, 3}, {0, 5, 6}});
  EXPECT_FALSE(build_fast(mixed, m));
  EXPECT_FALSE(check_against_add_face(mixed));
}

TEST(MeshBuildFallback, BowTie_ClosingOneFanBesideAnother) {
  // Vertex 0: fan 1-2-3 closed by the last face while fan 4-5 sits in another gap.
  const MeshText t = soup(6, {{0, 1, 2}, {0, 2, 3}, {0, 4, 5}, {0, 3, 1}});
  Mesh m;
  EXPECT_FALSE(build_fast(t, m));
  EXPECT_EQ(build_error(t),
            "m.obj:10: face 3 cannot be added: it would make a non-manifold vertex");
}

TEST(MeshBuildFallback, DuplicateFace) {
  // The other way round: a closed two-triangle surface, every fan fine, still a duplicate.
  for (const Faces& faces : {Faces{{0, 1, 2}, {0, 2, 1}}, Faces{{0, 1, 2}, {1, 2, 0}},
                             Faces{{0, 1, 2, 3}, {3, 2, 1, 0}}}) {
    const MeshText t = soup(4, faces);
    Mesh m;
    EXPECT_FALSE(build_fast(t, m));
    EXPECT_EQ(build_error(t), "m.obj:6: face 1 duplicates face 0 (line 5)");
  }
  // Same vertices, no edge in common.
  const MeshText t = soup(6, {{0, 1, 2, 3, 4, 5}, {0, 2, 4, 1, 5, 3}});
  Mesh m;
  EXPECT_FALSE(build_fast(t, m));
  EXPECT_EQ(build_error(t), "m.obj:8: face 1 duplicates face 0 (line 7)");
}

TEST(MeshBuildFallback, DuplicateInsideAClosedSurface) {
  // A tetrahedron with one face doubled the other way round as a separate closed pair: the
  // duplicate's vertices are all fine fans otherwise, only the duplicate check sees it.
  Faces faces = {{0, 1, 2}, {0, 3, 1}, {1, 3, 2}, {0, 2, 3}, {4, 5, 6}, {4, 6, 5}};
  const MeshText t = soup(7, faces);
  Mesh m;
  EXPECT_FALSE(build_fast(t, m));
  EXPECT_EQ(build_error(t), "m.obj:13: face 5 duplicates face 4 (line 12)");
}

TEST(MeshBuildFallback, RepeatedVertex) {
  const MeshText t = soup(4, {{0, 1, 2}, {1, 3, 1, 2}});
  expect_left_to_add_face(t, "m.obj:6: face 1 uses vertex 1 twice");
}

TEST(MeshBuildFallback, LongFaceWithARepeatedVertex) {
  std::vector<int> face(40);
  std::iota(face.begin(), face.end(), 0);
  face[37] = 3;
  const MeshText t = soup(40, {face});
  Mesh m;
  EXPECT_FALSE(build_fast(t, m));
  EXPECT_EQ(build_error(t), "m.obj:41: face 0 uses vertex 3 twice");
  std::iota(face.begin(), face.end(), 0);
  EXPECT_TRUE(check_against_add_face(soup(40, {face})));
}

TEST(MeshBuildFallback, SoupsTheParsersNeverMake) {
  Mesh m;
  MeshText t = soup(3, {{0, 1, 2}});
  t.corners[1] = 3;
  EXPECT_FALSE(build_fast(t, m));
  t.corners[1] = -1;
  Mesh m1;
  EXPECT_FALSE(build_fast(t, m1));
  MeshText two = soup(3, {{0, 1}});
  Mesh m2;
  EXPECT_FALSE(build_fast(two, m2));
  MeshText bad_starts = soup(3, {{0, 1, 2}});
  bad_starts.face_starts.back() = 2;
  Mesh m3;
  EXPECT_FALSE(build_fast(bad_starts, m3));
}

}  // namespace
}  // namespace nurbsub::test
