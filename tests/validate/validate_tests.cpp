// Tests of validate_mesh(): each check is asserted to pass or fail on purpose-built meshes, with
// the element ids it must name (not just ok()).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "nurbsub/validate/validate_mesh.hpp"
#include "test_meshes.hpp"
#include "validate/plain_checks.hpp"

namespace nurbsub {
namespace {

using VH = Mesh::VertexHandle;
using Ids = std::vector<int>;
using test_meshes::make_bowtie_quads;
using test_meshes::make_grid;
using test_meshes::make_periodic;

// ---- mesh builders ------------------------------------------------------------------------

// A 2x1 grid with a triangle on its right edge: faces 0, 1 quads, face 2 the triangle.
Mesh make_grid_with_triangle() {
  Mesh m = make_grid(2, 1);
  const VH apex = m.add_vertex(Mesh::Point(3, 0.5, 0));
  m.add_face({VH(2), apex, VH(5)});  // (2,0) -> apex -> (2,1)
  return m;
}

// A 3x1 grid whose column x=2 is moved to x = 1 + width: face 1 gets area `width`.
Mesh make_grid_with_thin_quad(double width) {
  Mesh m = make_grid(3, 1);
  for (int id : {2, 6}) {
    auto p = m.point(VH(id));
    p[0] = 1 + width;
    m.set_point(VH(id), p);
  }
  return m;
}

// A strip of 4 quads (extruded in y over [0,ny]) whose profile folds back so that quad column 3
// passes vertically through quad column 0 along x = 0.5.
Mesh make_folded_grid(int ny) {
  Mesh m = make_grid(4, ny);
  const double xs[5] = {0, 1, 1.5, 0.5, 0.5};
  const double zs[5] = {0, 0, 1, 1, -1};
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= 4; ++i) m.set_point(VH(j * 5 + i), Mesh::Point(xs[i], j, zs[i]));
  return m;
}

// ---- report helpers -----------------------------------------------------------------------

bool passed(const ValidationReport& r, const std::string& check) {
  return std::find(r.passed.begin(), r.passed.end(), check) != r.passed.end();
}
const ValidationIssue* find_issue(const std::vector<ValidationIssue>& v, const std::string& check) {
  for (const auto& i : v)
    if (i.check == check) return &i;
  return nullptr;
}
const ValidationIssue* failure(const ValidationReport& r, const std::string& check) {
  return find_issue(r.failures, check);
}
const ValidationIssue* note(const ValidationReport& r, const std::string& check) {
  return find_issue(r.notes, check);
}
Ids failure_ids(const ValidationReport& r, const std::string& check) {
  const ValidationIssue* i = failure(r, check);
  return i ? i->elements : Ids{-999};
}

ValidationOptions expect(bool closed, int euler, int loops, bool self_intersections = false) {
  ValidationOptions o;
  o.expect_closed = closed;
  o.expect_euler = euler;
  o.expect_boundary_loops = loops;
  o.check_self_intersections = self_intersections;
  return o;
}

Ids boundary_edge_ids(const Mesh& m) {
  Ids ids;
  for (auto e : m.edges())
    if (m.is_boundary(e)) ids.push_back(e.idx());
  return ids;
}

// The checks that must pass on a clean quad mesh.
void expect_clean(const ValidationReport& r) {
  for (const char* c : {kCheckValidPolygonMesh, kCheckFiniteCoordinates, kCheckAllQuads, kCheckManifold,
                        kCheckClosed, kCheckEuler, kCheckBoundaryLoops, kCheckZeroArea})
    EXPECT_TRUE(passed(r, c)) << c << "\n" << r.summary();
  EXPECT_TRUE(r.ok()) << r.summary();
  EXPECT_TRUE(r.failures.empty());
}

// ---- clean meshes -------------------------------------------------------------------------

TEST(ValidateMesh_QuadGrid_AllChecksPass, WithExpectations) {
  const Mesh m = make_grid(3, 2);
  EXPECT_EQ(euler_characteristic(m), 1);
  EXPECT_EQ(boundary_loop_count(m), 1);
  const ValidationReport r = validate_mesh(m, expect(false, 1, 1, true));
  expect_clean(r);
  if (self_intersection_check_available()) {
    EXPECT_TRUE(passed(r, kCheckSelfIntersections)) << r.summary();
  }
}

TEST(ValidateMesh_QuadTorus_ClosedEulerZero, AllChecksPass) {
  const Mesh m = make_periodic(8, 6, /*torus=*/true);
  EXPECT_EQ(euler_characteristic(m), 0);
  EXPECT_EQ(boundary_loop_count(m), 0);
  const ValidationReport r = validate_mesh(m, expect(true, 0, 0, true));
  expect_clean(r);
  if (self_intersection_check_available()) {
    EXPECT_TRUE(passed(r, kCheckSelfIntersections)) << r.summary();
  }
}

TEST(ValidateMesh_Tube_TwoBoundaryLoops, AllChecksPass) {
  const Mesh m = make_periodic(8, 3, /*torus=*/false);
  EXPECT_EQ(euler_characteristic(m), 0);
  EXPECT_EQ(boundary_loop_count(m), 2);
  const ValidationReport r = validate_mesh(m, expect(false, 0, 2, true));
  expect_clean(r);
  if (self_intersection_check_available()) {
    EXPECT_TRUE(passed(r, kCheckSelfIntersections)) << r.summary();
  }
}

TEST(ValidateMesh_NoExpectations_TopologyReportedAsNotes, GridValues) {
  const Mesh m = make_grid(2, 2);
  const ValidationReport r = validate_mesh(m, {});
  EXPECT_TRUE(r.ok());
  for (const char* c : {kCheckClosed, kCheckEuler, kCheckBoundaryLoops}) {
    EXPECT_FALSE(passed(r, c)) << c;
    ASSERT_NE(note(r, c), nullptr) << c;
  }
  EXPECT_EQ(note(r, kCheckClosed)->elements, boundary_edge_ids(m));
  EXPECT_NE(note(r, kCheckEuler)->message.find("9 - 12 + 4 = 1"), std::string::npos) << r.summary();
  EXPECT_EQ(note(r, kCheckBoundaryLoops)->elements.size(), 1u);
  EXPECT_EQ(note(r, kCheckSelfIntersections), nullptr);  // not requested: no line at all
}

// ---- expectations not met -----------------------------------------------------------------

TEST(ValidateMesh_GridExpectedClosed_FailsListingBoundaryEdges, AllBoundaryEdges) {
  const Mesh m = make_grid(5, 5);
  const ValidationReport r = validate_mesh(m, expect(true, 1, 1));
  EXPECT_FALSE(r.ok());
  const Ids ids = failure_ids(r, kCheckClosed);
  EXPECT_EQ(ids, boundary_edge_ids(m));
  EXPECT_EQ(ids.size(), 20u);
  EXPECT_EQ(failure(r, kCheckClosed)->kind, "edge");
  EXPECT_TRUE(passed(r, kCheckEuler));
  EXPECT_TRUE(passed(r, kCheckBoundaryLoops));
  // summary: first 10 ids, then "and N more"
  const std::string s = r.summary();
  EXPECT_NE(s.find("FAIL closed: expected a closed mesh"), std::string::npos) << s;
  EXPECT_NE(s.find("and 10 more]"), std::string::npos) << s;
  EXPECT_NE(s.find("[edges " + std::to_string(ids[0]) + ", "), std::string::npos) << s;
}

TEST(ValidateMesh_TorusExpectedOpen_Fails, NoElements) {
  const ValidationReport r = validate_mesh(make_periodic(6, 4, true), expect(false, 0, 0));
  ASSERT_NE(failure(r, kCheckClosed), nullptr) << r.summary();
  EXPECT_TRUE(failure(r, kCheckClosed)->elements.empty());
}

TEST(ValidateMesh_WrongEulerAndLoops_Fail, MessagesNameValues) {
  const Mesh m = make_periodic(6, 2, false);  // tube: chi 0, 2 loops
  const ValidationReport r = validate_mesh(m, expect(false, 2, 1));
  ASSERT_NE(failure(r, kCheckEuler), nullptr);
  EXPECT_NE(failure(r, kCheckEuler)->message.find("expected 2"), std::string::npos);
  EXPECT_NE(failure(r, kCheckEuler)->message.find("= 0"), std::string::npos);
  ASSERT_NE(failure(r, kCheckBoundaryLoops), nullptr);
  const Ids loops = failure_ids(r, kCheckBoundaryLoops);
  ASSERT_EQ(loops.size(), 2u);  // one boundary edge per loop: one at z=0, one at z=2
  for (int e : loops) EXPECT_TRUE(m.is_boundary(Mesh::EdgeHandle(e)));
  const auto z = [&](int e) { return m.point(m.to_vertex_handle(m.halfedge_handle(Mesh::EdgeHandle(e), 0)))[2]; };
  EXPECT_NE(z(loops[0]), z(loops[1]));
  EXPECT_TRUE(passed(r, kCheckClosed));
}

// ---- all quads ----------------------------------------------------------------------------

TEST(ValidateMesh_GridWithTriangle_AllQuadsFailsOnFace2, TriangleId) {
  const Mesh m = make_grid_with_triangle();
  const ValidationReport r = validate_mesh(m, {.check_self_intersections = true});
  EXPECT_EQ(failure_ids(r, kCheckAllQuads), (Ids{2}));
  EXPECT_EQ(failure(r, kCheckAllQuads)->kind, "face");
  EXPECT_EQ(failure(r, kCheckAllQuads)->message, "1 face is not a quad");
  EXPECT_TRUE(passed(r, kCheckValidPolygonMesh));
  EXPECT_TRUE(passed(r, kCheckManifold));
  EXPECT_TRUE(passed(r, kCheckZeroArea));
  if (self_intersection_check_available()) {
    EXPECT_TRUE(passed(r, kCheckSelfIntersections)) << r.summary();
  }
  EXPECT_EQ(r.failures.size(), 1u) << r.summary();
}

// ---- zero-area faces ----------------------------------------------------------------------

TEST(ValidateMesh_CollapsedQuad_ZeroAreaFailsOnFace1, Exact) {
  const Mesh m = make_grid_with_thin_quad(0.0);
  const ValidationReport r = validate_mesh(m, {});
  EXPECT_EQ(failure_ids(r, kCheckZeroArea), (Ids{1}));
  EXPECT_EQ(failure(r, kCheckZeroArea)->kind, "face");
  EXPECT_FALSE(r.ok());
}

TEST(ValidateMesh_CollapsedQuad_AllowedByPolicy, NoteNotFailure) {
  const Mesh m = make_grid_with_thin_quad(0.0);
  const ValidationReport r = validate_mesh(m, {.allow_zero_area = true});
  EXPECT_TRUE(r.ok()) << r.summary();
  EXPECT_TRUE(passed(r, kCheckZeroArea));
  ASSERT_NE(note(r, kCheckZeroArea), nullptr);
  EXPECT_EQ(note(r, kCheckZeroArea)->elements, (Ids{1}));
  EXPECT_NE(r.summary().find("note zero-area faces:"), std::string::npos);
}

TEST(ValidateMesh_ThinQuad_RelativeTolerance, BelowAndAbove) {
  // bbox 3 x 1: diagonal^2 = 10, tolerance 1e-13 on the area.
  EXPECT_EQ(failure_ids(validate_mesh(make_grid_with_thin_quad(5e-14), {}), kCheckZeroArea), (Ids{1}));
  const ValidationReport above = validate_mesh(make_grid_with_thin_quad(1e-12), {});
  EXPECT_TRUE(passed(above, kCheckZeroArea)) << above.summary();
  // Scale invariance: the same shape scaled by 1e-6 behaves the same.
  Mesh tiny = make_grid_with_thin_quad(5e-14);
  for (VH v : tiny.vertices()) tiny.set_point(v, tiny.point(v) * 1e-6);
  EXPECT_EQ(failure_ids(validate_mesh(tiny, {}), kCheckZeroArea), (Ids{1}));
  Mesh tiny_ok = make_grid_with_thin_quad(1e-12);
  for (VH v : tiny_ok.vertices()) tiny_ok.set_point(v, tiny_ok.point(v) * 1e-6);
  EXPECT_TRUE(passed(validate_mesh(tiny_ok, {}), kCheckZeroArea));
}

TEST(ValidateMesh_ZeroArea_FarFromOrigin, NoCancellation) {
  // Translated far from the origin, a unit quad still has area 1 (vector area relative to p0).
  Mesh m = make_grid(2, 2);
  for (VH v : m.vertices()) m.set_point(v, m.point(v) + Mesh::Point(1e9, -1e9, 1e9));
  for (auto f : m.faces()) EXPECT_DOUBLE_EQ(validate_detail::face_vector_area(m, f), 1.0);
  EXPECT_TRUE(passed(validate_mesh(m, {}), kCheckZeroArea));
}

TEST(ValidateMesh_BowtieShapedQuad_ZeroVectorArea, Flagged) {
  // A planar quad whose boundary crosses itself symmetrically has vector area 0.
  Mesh m;
  VH a = m.add_vertex(Mesh::Point(0, 0, 0)), b = m.add_vertex(Mesh::Point(1, 1, 0));
  VH c = m.add_vertex(Mesh::Point(1, 0, 0)), d = m.add_vertex(Mesh::Point(0, 1, 0));
  m.add_face({a, b, c, d});
  const ValidationReport r = validate_mesh(m, {.check_self_intersections = true});
  EXPECT_EQ(failure_ids(r, kCheckZeroArea), (Ids{0}));
  if (self_intersection_check_available()) {
    // It folds onto itself: its two triangles overlap, reported as the pair (0,0).
    EXPECT_EQ(failure_ids(r, kCheckSelfIntersections), (Ids{0, 0})) << r.summary();
  }
}

// ---- self-intersections -------------------------------------------------------------------

TEST(ValidateMesh_FoldedGrid_SelfIntersectionPair, OriginalQuadIds) {
  if (!self_intersection_check_available()) GTEST_SKIP() << "built without NURBSUB_WITH_PMP";
  const Mesh m = make_folded_grid(1);
  const ValidationReport r = validate_mesh(m, {.check_self_intersections = true});
  EXPECT_EQ(failure_ids(r, kCheckSelfIntersections), (Ids{0, 3})) << r.summary();
  EXPECT_EQ(failure(r, kCheckSelfIntersections)->kind, "face pair");
  EXPECT_EQ(failure(r, kCheckSelfIntersections)->message, "1 pair of faces intersect");
  EXPECT_NE(r.summary().find("[face pairs (0,3)]"), std::string::npos) << r.summary();
  // Everything else about the mesh is fine.
  EXPECT_TRUE(passed(r, kCheckValidPolygonMesh));
  EXPECT_TRUE(passed(r, kCheckZeroArea));
  EXPECT_EQ(r.failures.size(), 1u) << r.summary();
}

TEST(ValidateMesh_FoldedGridTwoRows_SelfIntersectionPairs, IncludingTouchingAtAPoint) {
  if (!self_intersection_check_available()) GTEST_SKIP() << "built without NURBSUB_WITH_PMP";
  // Rows j=0 (faces 0..3) and j=1 (faces 4..7). Column 3 crosses column 0 in each row, and the
  // crossing line of one row touches the other row's crossing quad at the point (0.5, 1, 0).
  const ValidationReport r = validate_mesh(make_folded_grid(2), {.check_self_intersections = true});
  EXPECT_EQ(failure_ids(r, kCheckSelfIntersections), (Ids{0, 3, 0, 7, 3, 4, 4, 7})) << r.summary();
}

TEST(ValidateMesh_NotRequested_NoSelfIntersectionLine, FoldedGrid) {
  const ValidationReport r = validate_mesh(make_folded_grid(1), {});
  EXPECT_TRUE(r.ok());
  EXPECT_EQ(note(r, kCheckSelfIntersections), nullptr);
  EXPECT_FALSE(passed(r, kCheckSelfIntersections));
}

TEST(ValidateMesh_WithoutPmp_SelfIntersectionsNotAvailable, Note) {
  if (self_intersection_check_available()) GTEST_SKIP() << "built with NURBSUB_WITH_PMP";
  const ValidationReport r = validate_mesh(make_folded_grid(1), {.check_self_intersections = true});
  ASSERT_NE(note(r, kCheckSelfIntersections), nullptr);
  EXPECT_NE(note(r, kCheckSelfIntersections)->message.find("not available"), std::string::npos);
}

TEST(ValidateMesh_CollapsedQuadStrict_NeighboursTouch, ReportedWithDegenerateNote) {
  if (!self_intersection_check_available()) GTEST_SKIP() << "built without NURBSUB_WITH_PMP";
  // Without the zero-area policy the copy keeps coincident vertices distinct: faces 0 and 2 touch
  // along a segment without sharing vertices, and face 1 triangulates into degenerate triangles.
  const ValidationReport r =
      validate_mesh(make_grid_with_thin_quad(0.0), {.check_self_intersections = true});
  EXPECT_EQ(failure_ids(r, kCheckSelfIntersections), (Ids{0, 2})) << r.summary();
  ASSERT_NE(note(r, kCheckSelfIntersections), nullptr) << r.summary();
  EXPECT_EQ(note(r, kCheckSelfIntersections)->elements, (Ids{1}));
}

TEST(ValidateMesh_CollapsedQuadAllowed_CoincidentVerticesIdentified, NoSelfIntersection) {
  if (!self_intersection_check_available()) GTEST_SKIP() << "built without NURBSUB_WITH_PMP";
  const ValidationReport r = validate_mesh(make_grid_with_thin_quad(0.0),
                                           {.check_self_intersections = true, .allow_zero_area = true});
  EXPECT_TRUE(r.ok()) << r.summary();
  EXPECT_TRUE(passed(r, kCheckSelfIntersections));
  const ValidationIssue* untested = nullptr;
  for (const auto& n : r.notes)
    if (n.check == kCheckSelfIntersections) untested = &n;
  ASSERT_NE(untested, nullptr) << r.summary();
  EXPECT_EQ(untested->elements, (Ids{1}));
  EXPECT_EQ(untested->message.rfind("1 face collapses to a point or segment", 0), 0u) << r.summary();
}

TEST(ValidateMesh_FoldedGridAllowedZeroArea_StillIntersects, WeldingDoesNotHideFolds) {
  if (!self_intersection_check_available()) GTEST_SKIP() << "built without NURBSUB_WITH_PMP";
  const ValidationReport r =
      validate_mesh(make_folded_grid(1), {.check_self_intersections = true, .allow_zero_area = true});
  EXPECT_EQ(failure_ids(r, kCheckSelfIntersections), (Ids{0, 3})) << r.summary();
}

// ---- manifold -----------------------------------------------------------------------------

TEST(ValidateMesh_QuadsSharingOnlyAVertex_ManifoldFailsOnVertex2, PinchedVertex) {
  const Mesh m = make_bowtie_quads();
  const ValidationReport r = validate_mesh(m, {.check_self_intersections = true});
  EXPECT_EQ(failure_ids(r, kCheckManifold), (Ids{2})) << r.summary();
  EXPECT_EQ(failure(r, kCheckManifold)->kind, "vertex");
  EXPECT_EQ(failure(r, kCheckManifold)->message.rfind("1 non-manifold vertex (", 0), 0u) << r.summary();
  EXPECT_TRUE(passed(r, kCheckValidPolygonMesh)) << r.summary();
  EXPECT_TRUE(passed(r, kCheckAllQuads));
  if (self_intersection_check_available()) {
    EXPECT_TRUE(passed(r, kCheckSelfIntersections)) << r.summary();
  }
  EXPECT_EQ(r.failures.size(), 1u) << r.summary();
  EXPECT_EQ(validate_detail::non_manifold_vertices_plain(m), (Ids{2}));
}

TEST(ValidateMesh_ReadOnly_SameReportOrNoneForInvalidMeshes, ValidAndInvalid) {
  // Valid polygon meshes (defects of other checks included): the same report as validate_mesh.
  const ValidationOptions expect{.expect_closed = true, .expect_euler = 0, .expect_boundary_loops = 0};
  for (const Mesh& m : {make_grid(3, 3), make_periodic(5, 4, true), make_periodic(5, 2, false),
                        make_grid_with_triangle(), make_bowtie_quads()}) {
    const std::optional<ValidationReport> r = validate_mesh_read_only(m, expect);
    ASSERT_TRUE(r);
    EXPECT_EQ(r->summary(), validate_mesh(m, expect).summary());
  }
  // Not a valid polygon mesh (an isolated vertex): left to validate_mesh, which names it.
  Mesh m = make_grid(2, 2);
  m.add_vertex(Mesh::Point(9, 9, 9));
  EXPECT_FALSE(validate_mesh_read_only(m));
  EXPECT_FALSE(validate_mesh(m).ok());
}

TEST(ValidateMesh_PlainManifoldCheck_AgreesOnAllShapes, CleanMeshes) {
  for (const Mesh& m : {make_grid(3, 3), make_periodic(5, 4, true), make_periodic(5, 2, false),
                        make_grid_with_triangle(), make_folded_grid(2)}) {
    EXPECT_TRUE(validate_detail::non_manifold_vertices_plain(m).empty());
    EXPECT_TRUE(passed(validate_mesh(m, {}), kCheckManifold));
  }
}

TEST(ValidateMesh_QuadHangingOffBoundaryVertex_ManifoldFailsOnVertex4, PinchedVertex) {
  // A 2x1 grid plus a quad (out of plane) attached only at the top-middle vertex (1,1), id 4.
  Mesh m = make_grid(2, 1);  // centre bottom vertex 1, centre top vertex 4
  const VH c = VH(4);        // (1,1)
  VH a = m.add_vertex(Mesh::Point(1, 2, 0.5)), b = m.add_vertex(Mesh::Point(0.5, 2.5, 0.5));
  VH d = m.add_vertex(Mesh::Point(0.5, 2, 0.5));
  m.add_face({c, a, b, d});
  const ValidationReport r = validate_mesh(m, {});
  EXPECT_EQ(failure_ids(r, kCheckManifold), (Ids{4})) << r.summary();
  EXPECT_EQ(validate_detail::non_manifold_vertices_plain(m), (Ids{4}));
}

// ---- finite coordinates -------------------------------------------------------------------

TEST(ValidateMesh_NaNPoint_FiniteCoordinatesFailsOnVertex4, AndSelfIntersectionNotRun) {
  Mesh m = make_grid(2, 2);
  m.set_point(VH(4), Mesh::Point(std::numeric_limits<double>::quiet_NaN(), 1, 0));
  m.set_point(VH(7), Mesh::Point(1, std::numeric_limits<double>::infinity(), 0));
  const ValidationReport r = validate_mesh(m, {.check_self_intersections = true});
  EXPECT_EQ(failure_ids(r, kCheckFiniteCoordinates), (Ids{4, 7}));
  EXPECT_EQ(failure(r, kCheckFiniteCoordinates)->kind, "vertex");
  EXPECT_EQ(failure(r, kCheckFiniteCoordinates)->message, "2 vertices have a NaN or infinite coordinate");
  EXPECT_TRUE(passed(r, kCheckZeroArea)) << r.summary();  // NaN faces are not called zero-area
  ASSERT_NE(note(r, kCheckSelfIntersections), nullptr);
  const std::string why = self_intersection_check_available() ? "non-finite" : "not available";
  EXPECT_NE(note(r, kCheckSelfIntersections)->message.find(why), std::string::npos);
  EXPECT_EQ(r.failures.size(), 1u) << r.summary();
}

// ---- broken halfedge structure ------------------------------------------------------------

TEST(ValidateMesh_CorruptHalfedgeStructure_ValidPolygonMeshFails, NamesEdge) {
  Mesh m = make_grid(2, 2);
  // Give a border halfedge a face: its face cycle no longer matches.
  Mesh::HalfedgeHandle h;
  for (auto hh : m.halfedges())
    if (m.is_boundary(hh)) {
      h = hh;
      break;
    }
  ASSERT_TRUE(h.is_valid());
  m.set_face_handle(h, Mesh::FaceHandle(0));
  const ValidationReport r = validate_mesh(m, {.check_self_intersections = true});
  const Ids ids = failure_ids(r, kCheckValidPolygonMesh);
  EXPECT_NE(std::find(ids.begin(), ids.end(), m.edge_handle(h).idx()), ids.end()) << r.summary();
  EXPECT_EQ(failure(r, kCheckValidPolygonMesh)->kind, "edge");
  EXPECT_EQ(failure(r, kCheckValidPolygonMesh)->message.rfind(std::to_string(ids.size()) + " edges with", 0), 0u);
  for (const char* c : {kCheckAllQuads, kCheckManifold, kCheckBoundaryLoops, kCheckZeroArea}) {
    ASSERT_NE(note(r, c), nullptr) << c;
    EXPECT_NE(note(r, c)->message.find("not run"), std::string::npos);
  }
  if (self_intersection_check_available()) {
    EXPECT_NE(note(r, kCheckSelfIntersections), nullptr);
  }
}

TEST(ValidateMesh_IsolatedVertex_ValidPolygonMeshFailsOnIt, OtherChecksStillRun) {
  Mesh m = make_grid(2, 2);
  m.add_vertex(Mesh::Point(5, 5, 5));  // id 9
  const ValidationReport r = validate_mesh(m, expect(false, 2, 1, true));
  EXPECT_EQ(failure_ids(r, kCheckValidPolygonMesh), (Ids{9})) << r.summary();
  EXPECT_EQ(failure(r, kCheckValidPolygonMesh)->kind, "vertex");
  EXPECT_EQ(failure(r, kCheckValidPolygonMesh)->message.rfind("1 isolated vertex", 0), 0u);
  EXPECT_TRUE(passed(r, kCheckEuler));  // isolated vertices count in V - E + F: 10 - 12 + 4
  for (const char* c : {kCheckAllQuads, kCheckManifold, kCheckBoundaryLoops, kCheckZeroArea})
    EXPECT_TRUE(passed(r, c)) << c << "\n" << r.summary();
  EXPECT_EQ(r.failures.size(), 1u) << r.summary();
}

TEST(ValidateMesh_DeletedNotCollected_ValidPolygonMeshFails, AskForGarbageCollection) {
  Mesh m = make_grid(2, 2);
  m.request_vertex_status();
  m.request_edge_status();
  m.request_face_status();
  m.delete_face(Mesh::FaceHandle(3), true);
  const ValidationReport r = validate_mesh(m, {});
  ASSERT_NE(failure(r, kCheckValidPolygonMesh), nullptr) << r.summary();
  EXPECT_NE(failure(r, kCheckValidPolygonMesh)->message.find("garbage_collection"), std::string::npos);
  m.garbage_collection();
  expect_clean(validate_mesh(m, expect(false, 1, 1)));
}

TEST(ValidateMesh_LeavesMeshUnchanged, NoPropertiesLeftBehind) {
  const Mesh m = make_bowtie_quads();
  auto count = [](auto begin, auto end) {
    int n = 0;
    for (auto it = begin; it != end; ++it) n += *it != nullptr;
    return n;
  };
  const int v0 = count(m.vprops_begin(), m.vprops_end()), h0 = count(m.hprops_begin(), m.hprops_end());
  const int e0 = count(m.eprops_begin(), m.eprops_end()), f0 = count(m.fprops_begin(), m.fprops_end());
  for (int k = 0; k < 2; ++k) validate_mesh(m, {.check_self_intersections = true});
  EXPECT_EQ(count(m.vprops_begin(), m.vprops_end()), v0);
  EXPECT_EQ(count(m.hprops_begin(), m.hprops_end()), h0);
  EXPECT_EQ(count(m.eprops_begin(), m.eprops_end()), e0);
  EXPECT_EQ(count(m.fprops_begin(), m.fprops_end()), f0);
}

// ---- report -------------------------------------------------------------------------------

TEST(ValidationReport_Summary_OneLinePerOutcome, InCheckOrder) {
  const ValidationReport r = validate_mesh(make_grid_with_thin_quad(0.0), expect(false, 1, 1));
  const std::string s = r.summary();
  EXPECT_EQ(s,
            "ok   valid polygon mesh\n"
            "ok   finite coordinates\n"
            "ok   all quads\n"
            "ok   manifold\n"
            "ok   closed: open, as expected\n"
            "ok   euler: 1, as expected\n"
            "ok   boundary loops: 1, as expected\n"
            "FAIL zero-area faces: 1 face has zero area (|vector area| == 0 or < 1e-13 = 1e-14 * bbox "
            "diagonal^2) [faces 1]\n");
}

TEST(ValidationReport_RequireValid_ThrowsValidationError, ExitCode4) {
  const ValidationReport bad = validate_mesh(make_grid_with_triangle(), {});
  try {
    require_valid(bad);
    FAIL() << "no throw";
  } catch (const ValidationError& e) {
    EXPECT_EQ(e.exit_code(), 4);
    EXPECT_NE(std::string(e.what()).find("FAIL all quads"), std::string::npos);
  }
  EXPECT_NO_THROW(require_valid(validate_mesh(make_grid(1, 1), {})));
}

TEST(ValidationReport_Summary_FacePairsFormatting, ManyPairs) {
  ValidationReport r;
  ValidationIssue i{"self-intersections", "x", {}, "face pair"};
  for (int k = 0; k < 12; ++k) {
    i.elements.push_back(k);
    i.elements.push_back(k + 100);
  }
  r.failures.push_back(i);
  EXPECT_EQ(r.summary(),
            "FAIL self-intersections: x [face pairs (0,100), (1,101), (2,102), (3,103), (4,104), "
            "(5,105), (6,106), (7,107), (8,108), (9,109) and 2 more]\n");
  EXPECT_FALSE(r.ok());
}

TEST(ValidateMesh_EmptyMesh, PassesTrivially) {
  const ValidationReport r = validate_mesh(Mesh{}, expect(true, 0, 0, true));
  expect_clean(r);
}

}  // namespace
}  // namespace nurbsub
