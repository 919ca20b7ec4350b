// Degree 3 with the catmull-clark rule against OpenSubdiv's Far (Catmark, uniform refinement,
// PrimvarRefiner) and CGAL's CatmullClark_subdivision, point for point, on closed meshes with
// extraordinary vertices and on polygon meshes (triangles, pentagons: the first level makes
// them quads). Points are matched as sets (nearest point, bijection) so that neither side's
// vertex numbering is relied on; the faces are then checked to be the same quads.
#include <map>
#include <memory>

#include "quad_support.hpp"

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wall"
#pragma GCC diagnostic ignored "-Wextra"
#pragma GCC diagnostic ignored "-Wpedantic"
#pragma GCC diagnostic ignored "-Wshadow"
#pragma GCC diagnostic ignored "-Wconversion"
#pragma GCC diagnostic ignored "-Wsign-conversion"
#include <CGAL/Simple_cartesian.h>
#include <CGAL/Subdivision_method_3/subdivision_methods_3.h>
#include <CGAL/Surface_mesh.h>
#if NURBSUB_QUAD_HAVE_OSD
#include <opensubdiv/far/primvarRefiner.h>
#include <opensubdiv/far/topologyDescriptor.h>
#include <opensubdiv/far/topologyRefinerFactory.h>
#endif
#pragma GCC diagnostic pop

namespace nurbsub::test {
namespace {

Poly cgal_catmull_clark(const Poly& in, int levels) {
  using K = CGAL::Simple_cartesian<double>;
  using SM = CGAL::Surface_mesh<K::Point_3>;
  SM m;
  std::vector<SM::Vertex_index> v;
  for (const P3& p : in.points) v.push_back(m.add_vertex(K::Point_3(p[0], p[1], p[2])));
  for (const auto& f : in.faces) {
    std::vector<SM::Vertex_index> fv;
    for (int k : f) fv.push_back(v[std::size_t(k)]);
    if (m.add_face(fv) == SM::null_face()) ADD_FAILURE() << "CGAL rejected a face";
  }
  CGAL::Subdivision_method_3::CatmullClark_subdivision(m, CGAL::parameters::number_of_iterations(levels));
  Poly out;
  out.points.resize(m.number_of_vertices());
  for (SM::Vertex_index x : m.vertices()) {
    const auto& p = m.point(x);
    out.points.at(std::size_t(x.idx())) = {p.x(), p.y(), p.z()};
  }
  for (SM::Face_index f : m.faces()) {
    std::vector<int> fv;
    for (SM::Vertex_index x : CGAL::vertices_around_face(m.halfedge(f), m)) fv.push_back(int(x.idx()));
    out.faces.push_back(fv);
  }
  return out;
}

#if NURBSUB_QUAD_HAVE_OSD
struct OsdPoint {
  double p[3] = {0, 0, 0};
  void Clear(void* = nullptr) { p[0] = p[1] = p[2] = 0; }
  void AddWithWeight(const OsdPoint& s, double w) {
    for (int k = 0; k < 3; ++k) p[k] += w * s.p[k];
  }
};

Poly osd_catmull_clark(const Poly& in, int levels) {
  namespace Far = OpenSubdiv::Far;
  namespace Sdc = OpenSubdiv::Sdc;
  std::vector<int> counts, indices;
  for (const auto& f : in.faces) {
    counts.push_back(int(f.size()));
    indices.insert(indices.end(), f.begin(), f.end());
  }
  Far::TopologyDescriptor desc;
  desc.numVertices = int(in.points.size());
  desc.numFaces = int(in.faces.size());
  desc.numVertsPerFace = counts.data();
  desc.vertIndicesPerFace = indices.data();
  using Factory = Far::TopologyRefinerFactory<Far::TopologyDescriptor>;
  std::unique_ptr<Far::TopologyRefiner> refiner(
      Factory::Create(desc, Factory::Options(Sdc::SCHEME_CATMARK, Sdc::Options())));
  Poly out;
  if (!refiner) {
    ADD_FAILURE() << "OpenSubdiv rejected the mesh";
    return out;
  }
  refiner->RefineUniform(Far::TopologyRefiner::UniformOptions(levels));
  std::vector<OsdPoint> cur(in.points.size());
  for (std::size_t k = 0; k < cur.size(); ++k)
    for (std::size_t c = 0; c < 3; ++c) cur[k].p[c] = in.points[k][c];
  Far::PrimvarRefinerReal<double> pr(*refiner);
  for (int l = 1; l <= levels; ++l) {
    std::vector<OsdPoint> dst(std::size_t(refiner->GetLevel(l).GetNumVertices()));
    pr.Interpolate(l, cur, dst);
    cur = dst;
  }
  for (const OsdPoint& q : cur) out.points.push_back({q.p[0], q.p[1], q.p[2]});
  const Far::TopologyLevel& last = refiner->GetLevel(levels);
  for (int f = 0; f < last.GetNumFaces(); ++f) {
    Far::ConstIndexArray fv = last.GetFaceVertices(f);
    std::vector<int> face;
    for (int k = 0; k < fv.size(); ++k) face.push_back(fv[k]);
    out.faces.push_back(face);
  }
  return out;
}
#endif

Poly ours(const Poly& in, int levels) {
  QuadOptions opt;
  opt.levels = levels;
  opt.degree = 3;
  opt.ev_rule = catmull_clark_rule();
  const Mesh out = subdivide_quad_mesh(to_mesh(in), opt);
  Poly p;
  p.points = points_of(out);
  for (auto f : out.faces()) {
    std::vector<int> fv;
    for (auto v : out.fv_range(f)) fv.push_back(v.idx());
    p.faces.push_back(fv);
  }
  return p;
}

// The faces of `a`, renamed through the point match, as rotation-normalised corner lists,
// equal those of `b`.
void expect_same_faces(const Poly& a, const Poly& b, const std::vector<int>& b_of_a) {
  auto norm = [](std::vector<int> f) {
    std::rotate(f.begin(), std::min_element(f.begin(), f.end()), f.end());
    return f;
  };
  std::multiset<std::vector<int>> fa, fb;
  for (const auto& f : a.faces) {
    std::vector<int> g;
    for (int v : f) g.push_back(b_of_a[std::size_t(v)]);
    fa.insert(norm(g));
  }
  for (const auto& f : b.faces) fb.insert(norm(f));
  EXPECT_TRUE(fa == fb) << "the refined faces differ";
}

struct Named {
  std::string name;
  Poly poly;
};

std::vector<Named> ev_meshes() {
  return {{"cube", cube(1)},
          {"cube ring (genus 1, valences 3, 4, 5)", cube_ring(2)},
          {"spinning top n=5", spinning_top(5, 3, 3)},
          {"spinning top n=6", spinning_top(6, 2, 4)},
          {"spinning top n=8", spinning_top(8, 3, 5)}};
}

std::vector<Named> polygon_meshes() {
  Named tet{"tetrahedron", {}};
  tet.poly.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  tet.poly.faces = {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {0, 3, 2}};
  jitter(tet.poly, 7, 0.2);
  Named prism{"pentagonal prism", {}};
  for (int z = 0; z < 2; ++z)
    for (int i = 0; i < 5; ++i)
      prism.poly.points.push_back({std::cos(2 * kPi * i / 5), std::sin(2 * kPi * i / 5), double(z)});
  prism.poly.faces.push_back({4, 3, 2, 1, 0});
  prism.poly.faces.push_back({5, 6, 7, 8, 9});
  for (int i = 0; i < 5; ++i) prism.poly.faces.push_back({i, (i + 1) % 5, 5 + (i + 1) % 5, 5 + i});
  jitter(prism.poly, 8, 0.2);
  Named octa{"octahedron", {}};
  octa.poly.points = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  octa.poly.faces = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4}, {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
  jitter(octa.poly, 9, 0.2);
  return {tet, prism, octa};
}

void compare(const Poly& mine, const Poly& peer, double size, const std::string& what) {
  SCOPED_TRACE(what);
  const MatchResult r = match_points(mine.points, peer.points, 1e-12 * size);
  ASSERT_TRUE(r.ok) << r.why;
  expect_same_faces(mine, peer, r.b_of_a);
}

TEST(QuadPeers, CatmullClarkRule_EqualsCgalCatmullClark) {
  for (const auto& set : {ev_meshes(), polygon_meshes()})
    for (const auto& [name, poly] : set)
      for (int levels : {1, 2}) {
        SCOPED_TRACE(name + ", levels " + std::to_string(levels));
        compare(ours(poly, levels), cgal_catmull_clark(poly, levels), bbox_diagonal(poly.points), "CGAL");
      }
}

#if NURBSUB_QUAD_HAVE_OSD
TEST(QuadPeers, CatmullClarkRule_EqualsOpenSubdivCatmark) {
  for (const auto& set : {ev_meshes(), polygon_meshes()})
    for (const auto& [name, poly] : set)
      for (int levels : {1, 2}) {
        SCOPED_TRACE(name + ", levels " + std::to_string(levels));
        compare(ours(poly, levels), osd_catmull_clark(poly, levels), bbox_diagonal(poly.points), "OpenSubdiv");
      }
}
#endif

// Negative control: the unmodified rule is not Catmull-Clark at an extraordinary vertex.
TEST(QuadPeers, UnmodifiedRule_DiffersFromCatmullClarkAtEvs) {
  const Poly c = cube(11);
  QuadOptions opt;
  opt.degree = 3;
  opt.ev_rule = unmodified_rule();
  const Mesh out = subdivide_quad_mesh(to_mesh(c), opt);
  const MatchResult r = match_points(points_of(out), cgal_catmull_clark(c, 1).points, 1e-12 * bbox_diagonal(c.points));
  EXPECT_FALSE(r.ok);
}

}  // namespace
}  // namespace nurbsub::test
