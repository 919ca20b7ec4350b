// The plain scan behind validate_mesh() against CGAL as the oracle: its validity verdict against
// CGAL::is_valid_polygon_mesh, its quads against CGAL::is_quad, its non-manifold vertices against
// PMP::non_manifold_vertices, its border against CGAL::is_closed, and the whole report against the
// element-by-element path (validate_mesh_reference), on valid meshes, on meshes with geometric or
// topological defects, and on meshes whose halfedge links were corrupted at random.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "nurbsub/validate/validate_mesh.hpp"
#include "test_meshes.hpp"
#include "validate/plain_checks.hpp"

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wconversion"
#pragma GCC diagnostic ignored "-Wshadow"
#pragma GCC diagnostic ignored "-Wsign-compare"
#pragma GCC diagnostic ignored "-Wunused-parameter"
#include <CGAL/boost/graph/graph_traits_PolyMesh_ArrayKernelT.h>
#include <CGAL/boost/graph/properties_PolyMesh_ArrayKernelT.h>
#include <CGAL/boost/graph/helpers.h>
#include <CGAL/Polygon_mesh_processing/manifoldness.h>
#pragma GCC diagnostic pop

namespace nurbsub {
namespace {

namespace vd = validate_detail;
using VH = Mesh::VertexHandle;
using HH = Mesh::HalfedgeHandle;
using FH = Mesh::FaceHandle;
using Ids = std::vector<int>;

// nx by ny quads (vertex (i,j) id j*(nx+1)+i), bent out of the plane so that faces are not
// planar.
Mesh grid(int nx, int ny, double bend = 0) {
  Mesh m = test_meshes::make_grid(nx, ny);
  for (VH v : m.vertices()) {
    Mesh::Point p = m.point(v);
    p[2] = bend * p[0] * p[1];
    m.set_point(v, p);
  }
  return m;
}
Mesh torus(int nu, int nv) { return test_meshes::make_periodic(nu, nv, true); }
Mesh tube(int nu, int nv) { return test_meshes::make_periodic(nu, nv, false); }

// Meshes with defects the scan must measure (not refuse): triangles, pinched vertices,
// zero-area faces, non-finite points, several boundary loops.
std::vector<Mesh> measured_meshes() {
  std::vector<Mesh> out;
  out.push_back(grid(3, 2));
  out.push_back(grid(4, 4, 0.3));
  out.push_back(torus(6, 5));
  out.push_back(tube(5, 3));
  {
    Mesh m = grid(2, 1);  // a triangle on the right edge
    const VH apex = m.add_vertex(Mesh::Point(3, 0.5, 0));
    m.add_face({VH(2), apex, VH(5)});
    out.push_back(m);
  }
  {
    Mesh m = grid(2, 1);  // a quad hanging off boundary vertex 4 only (pinched)
    VH a = m.add_vertex(Mesh::Point(1, 2, 0.5)), b = m.add_vertex(Mesh::Point(0.5, 2.5, 0.5));
    VH d = m.add_vertex(Mesh::Point(0.5, 2, 0.5));
    m.add_face({VH(4), a, b, d});
    out.push_back(m);
  }
  out.push_back(test_meshes::make_bowtie_quads());  // two quads sharing only a vertex
  {
    Mesh m = grid(3, 1);  // a collapsed column and a very thin one
    for (int id : {1, 5}) m.set_point(VH(id), Mesh::Point(0, id == 1 ? 0 : 1, 0));
    m.set_point(VH(6), Mesh::Point(2 + 1e-9, 1, 0));
    out.push_back(m);
  }
  {
    Mesh m = grid(2, 2);  // NaN and infinity
    m.set_point(VH(4), Mesh::Point(std::numeric_limits<double>::quiet_NaN(), 1, 0));
    m.set_point(VH(7), Mesh::Point(1, std::numeric_limits<double>::infinity(), 0));
    out.push_back(m);
  }
  {
    Mesh m = grid(4, 4);  // a hole: two boundary loops
    m.request_face_status();
    m.request_edge_status();
    m.request_vertex_status();
    m.delete_face(FH(5), false);
    m.garbage_collection();
    out.push_back(m);
  }
  {
    Mesh m;  // a pentagon and a triangle
    std::vector<VH> v;
    for (int k = 0; k < 6; ++k) v.push_back(m.add_vertex(Mesh::Point(std::cos(k), std::sin(k), 0.1 * k)));
    m.add_face({v[0], v[1], v[2], v[3], v[4]});
    m.add_face({v[0], v[4], v[5]});
    out.push_back(m);
  }
  out.push_back(Mesh());
  return out;
}

Ids pmp_non_manifold(const Mesh& m) {
  std::vector<boost::graph_traits<Mesh>::halfedge_descriptor> hs;
  CGAL::Polygon_mesh_processing::non_manifold_vertices(m, std::back_inserter(hs));
  Ids ids;
  for (auto h : hs) ids.push_back(target(h, m).idx());
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  return ids;
}

Ids cgal_non_quads(const Mesh& m) {
  Ids ids;
  for (FH f : m.faces())
    if (!CGAL::is_quad(halfedge(f, m), m)) ids.push_back(f.idx());
  return ids;
}

void expect_same_report(const ValidationReport& a, const ValidationReport& b, const std::string& what) {
  EXPECT_EQ(a.summary(), b.summary()) << what;
  EXPECT_EQ(a.passed, b.passed) << what;
  EXPECT_EQ(a.details, b.details) << what;
  ASSERT_EQ(a.failures.size(), b.failures.size()) << what;
  for (std::size_t k = 0; k < a.failures.size(); ++k) {
    EXPECT_EQ(a.failures[k].elements, b.failures[k].elements) << what;
    EXPECT_EQ(a.failures[k].kind, b.failures[k].kind) << what;
  }
  ASSERT_EQ(a.notes.size(), b.notes.size()) << what;
  for (std::size_t k = 0; k < a.notes.size(); ++k) EXPECT_EQ(a.notes[k].elements, b.notes[k].elements) << what;
}

std::vector<ValidationOptions> option_sets() {
  std::vector<ValidationOptions> out(3);
  out[1].expect_closed = true;
  out[1].expect_euler = 0;
  out[1].expect_boundary_loops = 0;
  out[2].expect_closed = false;
  out[2].expect_euler = 1;
  out[2].expect_boundary_loops = 1;
  out[2].allow_zero_area = true;
  return out;
}

TEST(PlainScan_AgreesWithCgal, ValidMeshesAndMeasuredDefects) {
  int k = 0;
  for (const Mesh& m : measured_meshes()) {
    const std::string what = "mesh " + std::to_string(k++);
    const vd::PolygonMeshScan s = vd::scan_polygon_mesh(m, kZeroAreaRelTol);
    ASSERT_EQ(s.valid, CGAL::is_valid_polygon_mesh(m)) << what;
    ASSERT_TRUE(s.valid) << what;
    EXPECT_EQ(s.non_quads, cgal_non_quads(m)) << what;
    EXPECT_EQ(s.non_manifold, pmp_non_manifold(m)) << what;
    EXPECT_EQ(s.border_halfedges.empty(), CGAL::is_closed(m)) << what;
    EXPECT_EQ(vd::boundary_edges_of(s.border_halfedges), vd::boundary_edges(m)) << what;
    EXPECT_EQ(vd::boundary_loop_representatives_of(m, s.border_halfedges),
              vd::boundary_loop_representatives(m))
        << what;
    EXPECT_EQ(s.non_finite, vd::non_finite_vertices(m)) << what;
    const vd::ZeroAreaResult z = vd::zero_area_faces(m, kZeroAreaRelTol);
    EXPECT_EQ(s.zero_area.faces, z.faces) << what;
    EXPECT_EQ(s.zero_area.tolerance, z.tolerance) << what;
    for (const ValidationOptions& o : option_sets())
      expect_same_report(validate_mesh(m, o), vd::validate_mesh_reference(m, o), what);
  }
}

TEST(PlainScan_AgreesWithCgal, DefectsSeenInMeasuredMeshes) {
  // The comparisons above are not vacuous: the meshes do hold the defects.
  const std::vector<Mesh> ms = measured_meshes();
  EXPECT_EQ(vd::scan_polygon_mesh(ms[4], kZeroAreaRelTol).non_quads, (Ids{2}));
  EXPECT_EQ(vd::scan_polygon_mesh(ms[5], kZeroAreaRelTol).non_manifold, (Ids{4}));
  EXPECT_EQ(vd::scan_polygon_mesh(ms[6], kZeroAreaRelTol).non_manifold, (Ids{2}));
  EXPECT_EQ(vd::scan_polygon_mesh(ms[7], kZeroAreaRelTol).zero_area.faces, (Ids{0}));
  EXPECT_EQ(vd::scan_polygon_mesh(ms[8], kZeroAreaRelTol).non_finite, (Ids{4, 7}));
  EXPECT_EQ(vd::boundary_loop_representatives(ms[9]).size(), 2u);
}

TEST(PlainScan_AgreesWithCgal, IsolatedVertexGoesToTheReferencePath) {
  Mesh m = grid(2, 2);
  m.add_vertex(Mesh::Point(5, 5, 5));
  EXPECT_FALSE(vd::scan_polygon_mesh(m, kZeroAreaRelTol).valid);
  EXPECT_FALSE(CGAL::is_valid_polygon_mesh(m));
  expect_same_report(validate_mesh(m, {}), vd::validate_mesh_reference(m, {}), "isolated");
}

// Every link fits locally (the structural scan finds nothing), but vertex 0 has two separate
// cycles of halfedges: only the count of CGAL's vertex-cycle test (and the scan's) sees it.
TEST(PlainScan_AgreesWithCgal, TwoUmbrellasAtOneVertexOnlyCountsSee) {
  Mesh m = torus(5, 5);
  for (HH h : m.halfedges())
    if (m.to_vertex_handle(h) == VH(12)) m.set_vertex_handle(h, VH(0));  // (2,2) merged into (0,0)
  m.set_halfedge_handle(VH(12), HH());
  m.request_vertex_status();
  m.request_edge_status();
  m.request_face_status();
  m.delete_isolated_vertices();
  m.garbage_collection();
  ASSERT_EQ(m.n_vertices(), 24u);
  ASSERT_TRUE(vd::structural_defect_edges(m).empty());
  ASSERT_TRUE(vd::isolated_vertices(m).empty());
  EXPECT_FALSE(CGAL::is_valid_polygon_mesh(m));
  EXPECT_FALSE(vd::scan_polygon_mesh(m, kZeroAreaRelTol).valid);
  const ValidationReport r = validate_mesh(m, {});
  expect_same_report(r, vd::validate_mesh_reference(m, {}), "two umbrellas");
  EXPECT_FALSE(r.ok());
}

// Above 2^20 halfedges the scan runs in two parts (two threads where there are two cores): the
// parts' findings must join as the whole mesh's, in order.
TEST(PlainScan_AgreesWithCgal, LargeMeshScannedInParts) {
  Mesh m = grid(512, 512, 1e-3);
  ASSERT_GE(m.n_halfedges(), std::size_t(1) << 20);
  for (int v : {10, 130000, 200000}) m.set_point(VH(v), Mesh::Point(std::numeric_limits<double>::quiet_NaN(), 0, 0));
  for (int col : {3, 400}) {  // a zero-width column of faces in each half (rows 0 and 500)
    for (int row : {0, 500}) {
      const int a = row * 513 + col, b = a + 1;
      m.set_point(VH(b), m.point(VH(a)));
      m.set_point(VH(b + 513), m.point(VH(a + 513)));
    }
  }
  const vd::PolygonMeshScan s = vd::scan_polygon_mesh(m, kZeroAreaRelTol);
  ASSERT_TRUE(s.valid);
  EXPECT_EQ(s.non_finite, (Ids{10, 130000, 200000}));
  EXPECT_EQ(s.non_finite, vd::non_finite_vertices(m));
  EXPECT_EQ(s.zero_area.faces, vd::zero_area_faces(m, kZeroAreaRelTol).faces);
  EXPECT_GE(s.zero_area.faces.size(), 4u);
  EXPECT_EQ(vd::boundary_edges_of(s.border_halfedges), vd::boundary_edges(m));
  EXPECT_EQ(s.non_manifold, pmp_non_manifold(m));
  for (const ValidationOptions& o : option_sets())
    expect_same_report(validate_mesh(m, o), vd::validate_mesh_reference(m, o), "512^2");
  // One thread (a validation beside other work): the same scan.
  const vd::PolygonMeshScan one = vd::scan_polygon_mesh(m, kZeroAreaRelTol, 1);
  ASSERT_TRUE(one.valid);
  EXPECT_EQ(one.non_finite, s.non_finite);
  EXPECT_EQ(one.zero_area.faces, s.zero_area.faces);
  EXPECT_EQ(one.border_halfedges, s.border_halfedges);
  EXPECT_EQ(one.non_manifold, s.non_manifold);
  EXPECT_EQ(one.non_quads, s.non_quads);
  ValidationOptions single;
  single.threads = 1;
  expect_same_report(validate_mesh(m, single), vd::validate_mesh_reference(m, single), "512^2, one thread");
}

// Corrupts one or two links of a valid mesh at random (next, vertex or face of a halfedge,
// the halfedge of a vertex or a face), always to in-range values or to none.
TEST(PlainScan_AgreesWithCgal, RandomlyCorruptedLinks) {
  std::mt19937 rng(20261217);
  int rejected = 0, total = 0;
  for (int round = 0; round < 600; ++round) {
    Mesh m = round % 3 == 0 ? grid(3, 3, 0.2) : round % 3 == 1 ? torus(4, 5) : tube(4, 2);
    const int nh = int(m.n_halfedges()), nv = int(m.n_vertices()), nf = int(m.n_faces());
    const int changes = 1 + int(rng() % 2);
    for (int c = 0; c < changes; ++c) {
      const HH h(int(rng() % unsigned(nh)));
      switch (rng() % 5) {
        case 0: m.set_next_halfedge_handle(h, HH(int(rng() % unsigned(nh)))); break;
        case 1: m.set_vertex_handle(h, VH(int(rng() % unsigned(nv)))); break;
        case 2: m.set_face_handle(h, rng() % 4 == 0 ? FH() : FH(int(rng() % unsigned(nf)))); break;
        case 3: m.set_halfedge_handle(VH(int(rng() % unsigned(nv))), HH(int(rng() % unsigned(nh)))); break;
        default: m.set_halfedge_handle(FH(int(rng() % unsigned(nf))), HH(int(rng() % unsigned(nh)))); break;
      }
    }
    const std::string what = "round " + std::to_string(round);
    const vd::PolygonMeshScan s = vd::scan_polygon_mesh(m, kZeroAreaRelTol);
    // CGAL may only be asked about meshes whose links all stay in range and close up; the
    // structural scan (bounded, range-checked) says which.
    const bool cgal_safe = vd::structural_defect_edges(m).empty() && vd::isolated_vertices(m).empty();
    if (cgal_safe) {
      EXPECT_EQ(s.valid, CGAL::is_valid_polygon_mesh(m)) << what;
    } else {
      EXPECT_FALSE(s.valid) << what;
    }
    ++total;
    rejected += !s.valid;
    for (const ValidationOptions& o : option_sets())
      expect_same_report(validate_mesh(m, o), vd::validate_mesh_reference(m, o), what);
  }
  // Most corruptions break the structure; some (a vertex's halfedge moved to another of its
  // own, a link set to its old value) do not.
  EXPECT_GT(rejected, total / 2);
  EXPECT_LT(rejected, total);
}

}  // namespace
}  // namespace nurbsub
