// Even degree: the uniform dual scheme (linear subdivision, then d - 1 centroid averages) on
// tori against the grid path, and on meshes with extraordinary vertices against the scheme
// written out by hand at degree 2.
#include "nurbsub/surface/surface.hpp"
#include "nurbsub/mesh/grid_mesh.hpp"
#include "quad_support.hpp"

namespace nurbsub::test {
namespace {

TEST(QuadEvenDegree, UniformTorus_EqualsGridPath) {
  for (int d : {2, 4, 6})
    for (int levels : {1, 2}) {
      SCOPED_TRACE("degree " + std::to_string(d) + ", levels " + std::to_string(levels));
      const int nu = 7, nv = 6;
      const Poly t = torus(nu, nv, std::uint64_t(d));
      Surface s;
      s.u = Direction::uniform(d, nu, true);
      s.v = Direction::uniform(d, nv, true);
      s.points = Grid(nu, nv, 3);
      for (int i = 0; i < nu; ++i)
        for (int j = 0; j < nv; ++j)
          for (int k = 0; k < 3; ++k) s.points.point(i, j)[k] = t.points[std::size_t(i * nv + j)][std::size_t(k)];
      SubdivideOptions so;
      so.levels = levels;
      const auto want = grid_points(subdivide(s, so));
      const Mesh out = subdivide_quad_mesh(to_mesh(t), {.levels = levels, .degree = d, .ev_rule = nullptr});
      EXPECT_EQ(out.n_faces(), std::size_t(nu * nv) << (2 * levels));
      const MatchResult r = match_points(points_of(out), want, 1e-14 * bbox_diagonal(t.points));
      EXPECT_TRUE(r.ok) << r.why;
    }
}

// Degree 2, one level, written out: corner a of face f (b after it, e before it) gives the
// point (P_a + (P_a + P_b) / 2 + centroid(f) + (P_a + P_e) / 2) / 4.
TEST(QuadEvenDegree, Degree2_IsLinearSubdivisionThenOneCentroidAverage) {
  for (const Poly& p : {cube(3), cube_ring(4), spinning_top(5, 2, 5)}) {
    std::vector<P3> want;
    for (const auto& f : p.faces) {
      P3 c{0, 0, 0};
      for (int v : f)
        for (std::size_t k = 0; k < 3; ++k) c[k] += p.points[std::size_t(v)][k] / double(f.size());
      for (std::size_t i = 0; i < f.size(); ++i) {
        const P3& a = p.points[std::size_t(f[i])];
        const P3& b = p.points[std::size_t(f[(i + 1) % f.size()])];
        const P3& e = p.points[std::size_t(f[(i + f.size() - 1) % f.size()])];
        P3 q;
        for (std::size_t k = 0; k < 3; ++k) q[k] = (a[k] + (a[k] + b[k]) / 2 + c[k] + (a[k] + e[k]) / 2) / 4;
        want.push_back(q);
      }
    }
    const Mesh in = to_mesh(p);
    const Mesh out = subdivide_quad_mesh(in, {.levels = 1, .degree = 2, .ev_rule = nullptr});
    const MatchResult r = match_points(points_of(out), want, 1e-14 * bbox_diagonal(p.points));
    EXPECT_TRUE(r.ok) << r.why;
    // One face per point of the refined mesh: an n-gon around each vertex of valence n.
    EXPECT_EQ(out.n_faces(), in.n_vertices() + in.n_edges() + in.n_faces());
    std::size_t non_quads = 0, evs = 0;
    for (auto f : out.faces()) non_quads += out.valence(f) != 4;
    for (auto v : in.vertices()) evs += in.valence(v) != 4;
    EXPECT_EQ(non_quads, evs);
    // A second level starts from those polygons.
    const Mesh two = subdivide_quad_mesh(out, {.levels = 1, .degree = 2, .ev_rule = nullptr});
    std::size_t corners = 0;
    for (auto f : out.faces()) corners += out.valence(f);
    EXPECT_EQ(two.n_vertices(), corners);
  }
}

// A vertex of 2 edges (a cube whose bottom face is split in two through its centre, vertex 8,
// joined to two opposite corners): the dual scheme would make a face of 2 sides there, which
// used to fail a level later as "face ... has fewer than 3 sides". Refused before any work,
// naming the input vertex; odd degree takes the mesh.
TEST(QuadEvenDegree, Valence2Vertex_IsRefusedNamingIt) {
  Poly p = cube(3);
  P3 centre{0, 0, 0};
  for (std::size_t v = 0; v < 4; ++v)
    for (std::size_t k = 0; k < 3; ++k) centre[k] += p.points[v][k] / 4;
  p.points.push_back(centre);
  std::vector<std::vector<int>> faces;
  for (const auto& f : p.faces) {
    if (std::all_of(f.begin(), f.end(), [](int v) { return v < 4; })) {  // the face z = 0
      faces.push_back({f[0], f[1], f[2], 8});
      faces.push_back({f[0], 8, f[2], f[3]});
    } else {
      faces.push_back(f);
    }
  }
  p.faces = faces;
  const Mesh m = to_mesh(p);
  ASSERT_EQ(m.valence(Mesh::VertexHandle(8)), 2u);
  for (int d : {2, 4}) {
    try {
      (void)subdivide_quad_mesh(m, {.levels = 2, .degree = d, .ev_rule = nullptr});
      ADD_FAILURE() << "degree " << d << " accepted";
    } catch (const MeshElementError& e) {
      EXPECT_EQ(e.element, MeshElementError::Element::vertex);
      EXPECT_EQ(e.index, 8);
      EXPECT_NE(std::string(e.what()).find("vertex 8 has only 2 edges"), std::string::npos) << e.what();
    }
  }
  EXPECT_NO_THROW((void)subdivide_quad_mesh(m, {.levels = 1, .degree = 3, .ev_rule = nullptr}));
}

}  // namespace
}  // namespace nurbsub::test
