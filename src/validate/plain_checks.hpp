#pragma once
// Internal: the checks that need no CGAL (plain OpenMesh loops). Used by validate_mesh.cpp and
// by the tests (to compare the plain manifold check against CGAL PMP's). Not a public API.
#include <vector>

#include "nurbsub/mesh/mesh_types.hpp"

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

}  // namespace nurbsub::validate_detail
