#pragma once
// Internal: the checks that need no CGAL (plain OpenMesh loops). Used by validate_mesh.cpp and
// by the tests (to compare the plain checks against CGAL's and PMP's). Not a public API.
#include <vector>

#include "nurbsub/mesh/mesh_types.hpp"
#include "nurbsub/validate/validate_mesh.hpp"

namespace nurbsub::validate_detail {

// Halfedge-structure defects CGAL::is_valid_polygon_mesh rejects, located by edge id: next/prev
// not inverse, face(h) != face(next(h)), to_vertex(h) != from_vertex(next(h)), faces of fewer
// than 3 sides or whose cycle does not close, and the same face (or no face) on both sides.
// Used to name elements when CGAL says "not valid". Sorted, unique.
std::vector<int> structural_defect_edges(const Mesh& mesh);

// Vertices, edges and faces marked deleted but not yet garbage-collected (0 when no status is
// requested; halfedges count only when edges have no status).
int count_deleted(const Mesh& mesh);

// Vertices with no incident halfedge. Sorted.
std::vector<int> isolated_vertices(const Mesh& mesh);

// Vertices with more than one umbrella (fan), or whose umbrella meets the border more than
// once (pinched). The same definition as CGAL::Polygon_mesh_processing::non_manifold_vertices.
// Sorted, unique. Requires a structurally valid mesh (walks are bounded regardless).
std::vector<int> non_manifold_vertices_plain(const Mesh& mesh);

// Edges with a border halfedge. Sorted.
std::vector<int> boundary_edges(const Mesh& mesh);

// Cycles of border halfedges (following next); one representative edge (the smallest id) per
// cycle, sorted.
std::vector<int> boundary_loop_representatives(const Mesh& mesh);

// Vertices with a NaN or infinite coordinate. Sorted.
std::vector<int> non_finite_vertices(const Mesh& mesh);

// Norm of the vector area, |sum (p_i - p_0) x (p_{i+1} - p_0)| / 2. NaN when a point is not
// finite.
double face_vector_area(const Mesh& mesh, Mesh::FaceHandle f);

// Squared diagonal of the bounding box of the finite points (0 for an empty mesh).
double squared_bbox_diagonal(const Mesh& mesh);

struct ZeroAreaResult {
  std::vector<int> faces;  // sorted
  double tolerance = 0;    // absolute area tolerance used
};
// Faces whose vector area is exactly 0 or below rel_tol * squared_bbox_diagonal(mesh). Faces with
// a non-finite point are not listed (the finite-coordinates check reports them).
ZeroAreaResult zero_area_faces(const Mesh& mesh, double rel_tol);

int count_vertices(const Mesh& mesh);  // skipping deleted elements
int count_edges(const Mesh& mesh);
int count_faces(const Mesh& mesh);

// Everything validate_mesh() reports, from four linear passes (points, halfedges, vertices,
// faces) without CGAL and without copying the mesh. `valid` is CGAL::is_valid_polygon_mesh's
// verdict computed from its own conditions (next/prev inverse, target(h) == source(next(h)),
// face(h) == face(next(h)), every vertex's halfedge cycle and every face's cycle together
// covering each halfedge once, distinct faces on the two sides of an edge, faces of at least
// three distinct corners, no loop edge), and additionally no isolated vertex and no deleted
// element. When `valid` is false the other members are unset: the caller then names the
// defects with the element-by-element functions above (and CGAL's own reason). When it is
// true, each member equals what the function of the same check gives (tests: validate_tests,
// against CGAL and PMP).
struct PolygonMeshScan {
  bool valid = false;
  std::vector<int> non_finite;         // as non_finite_vertices()
  std::vector<int> non_quads;          // faces with other than 4 sides, sorted
  std::vector<int> non_manifold;       // as non_manifold_vertices_plain() / PMP
  std::vector<int> border_halfedges;   // halfedges with no face, sorted
  ZeroAreaResult zero_area;            // as zero_area_faces(mesh, rel_tol)
};
// `threads`: at most this many (0: two on meshes of at least 2^20 halfedges when the machine
// has two cores, else one).
PolygonMeshScan scan_polygon_mesh(const Mesh& mesh, double zero_area_rel_tol, int threads = 0);

// boundary_edges() and boundary_loop_representatives() from the border halfedges of a scan of
// a valid mesh, without another pass over the whole mesh.
std::vector<int> boundary_edges_of(const std::vector<int>& border_halfedges);
std::vector<int> boundary_loop_representatives_of(const Mesh& mesh,
                                                  const std::vector<int>& border_halfedges);

// The element-by-element path (CGAL's validity check, is_quad_mesh, is_closed and, with
// NURBSUB_WITH_PMP, PMP's non-manifold vertices; the plain functions above for the rest).
// validate_mesh() uses it for meshes the scan does not find valid; the tests use it as the
// oracle of the scan. Defined in validate_mesh.cpp.
ValidationReport validate_mesh_reference(const Mesh& mesh, const ValidationOptions& opt);

}  // namespace nurbsub::validate_detail
