#pragma once
// Knot data of a grid surface as OpenMesh properties, following ALGORITHM.md ("Knot intervals
// on a mesh"). With d = 2m + 1 or d = 2m and n points in a direction:
// - odd degree: every edge of that direction carries its interval in the EDGE property
//   "nurbsub:interval" (double); the edge from point i to i + 1 carries full-vector interval
//   c = i + m + 1 (open) or c = i (periodic). Edges of an even-degree direction hold NaN there.
// - even degree: every vertex carries its interval in the VERTEX property "nurbsub:u_interval"
//   or "nurbsub:v_interval" (double): point i carries c = i + m (open) or c = i (periodic).
// - rational weights: VERTEX property "nurbsub:weight" (double).
// - the rest, in the MESH property "nurbsub:knots" (std::string, compact JSON): degrees,
//   open/periodic flags, origins (absolute first knots), the intervals beyond each open
//   boundary that have no edge or point to sit on, the grid size and its orientation (vertex
//   indices of grid nodes (0,0) and (1,0)). docs/formats-mesh.md gives the exact layout.
// All of them are persistent, so OpenMesh's .om format stores them.
#include <optional>
#include <string>
#include <vector>

#include "nurbsub/mesh/grid_mesh.hpp"
#include "nurbsub/surface/surface.hpp"

namespace nurbsub {

inline constexpr const char* kEdgeIntervalProperty = "nurbsub:interval";
inline constexpr const char* kUIntervalProperty = "nurbsub:u_interval";
inline constexpr const char* kVIntervalProperty = "nurbsub:v_interval";
inline constexpr const char* kWeightProperty = "nurbsub:weight";
inline constexpr const char* kKnotsProperty = "nurbsub:knots";

// Used for meshes without knot data: uniform intervals, these degrees, clamped open sides.
struct MeshDefaults {
  int degree_u = 3, degree_v = 3;
};

// A fresh mesh: vertex i * nv + j is control point (i, j) (no duplicate seam vertices in
// periodic directions), faces (i,j), (i+1,j), (i+1,j+1), (i,j+1) ordered by i then j, knot
// properties set. Points with fewer than 3 coordinates get zeros. Throws InputError for an
// inconsistent surface, more than 3 coordinates, fewer than 2 points in an open direction or
// fewer than 3 in a periodic one.
Mesh surface_to_mesh(const Surface& s);

// The surface of a grid mesh: from its knot properties if it has them (every strip checked to
// carry one bit-identical interval), else uniform intervals of 1 with `defaults`' degrees and
// clamped open sides. The grid comes from recover_grid, with the stored orientation if any.
// Throws MeshElementError / InputError naming the element or property at fault.
Surface mesh_to_surface(const Mesh& mesh, const MeshDefaults& defaults = {});

// surface_to_mesh(subdivide(mesh_to_surface(mesh, defaults), opt)), the same mesh bit for bit,
// faster for one level of a polynomial grid whose vertices are its nodes in order (as
// surface_to_mesh and most grid exporters number them): the input points are read in place and
// the new points computed straight into the new mesh, with no grid in between.
Mesh subdivide_mesh(const Mesh& mesh, const SubdivideOptions& opt = {},
                    const MeshDefaults& defaults = {});

// The parameter area of each face and vertex, for viewers (PLY quality and colour). An odd-degree
// direction's interval belongs to edges, an even one's to points:
// - face: the product of the intervals of two adjacent edges of the quad when both are odd, else
//   the mean of its corners' vertex areas;
// - vertex (only when some degree is even, else empty): the product of its u and v point
//   intervals, an odd direction contributing the mean interval of the vertex's edges that carry one.
// Empty when the mesh has no knot data.
struct KnotAreas {
  std::vector<double> face, vertex;
};
KnotAreas knot_areas(const Mesh& mesh);

// Whether the mesh carries the "nurbsub:knots" mesh property.
bool has_knot_data(const Mesh& mesh);

// The grid orientation stored in "nurbsub:knots", if any.
std::optional<GridOrientation> stored_orientation(const Mesh& mesh);

// Replaces the mesh's knot properties by `u`, `v` and `weights` (row-major by grid node, empty
// for a polynomial surface) laid out on `grid`, which must be the mesh's own grid.
void set_knot_data(Mesh& mesh, const GridTopology& grid, const Direction& u, const Direction& v,
                   const std::vector<double>& weights);

// Removes every nurbsub property.
void remove_knot_data(Mesh& mesh);

// Marks the nurbsub properties persistent (OpenMesh's .om reader recreates them without it).
void make_knot_data_persistent(Mesh& mesh);

// The knot data as one line of compact JSON for an OBJ/OFF comment: the full interval vector of
// each direction and the weights by vertex index instead of per-element properties. Empty when
// the mesh has no knot data.
std::optional<std::string> knot_comment_json(const Mesh& mesh);

// Sets the knot properties from such a comment (the mesh's grid is recovered with the stored
// orientation). Throws InputError for malformed JSON or data that does not fit the mesh.
// `links`: as for recover_grid.
void set_knot_data_from_comment(Mesh& mesh, const std::string& json,
                                LinkCheck links = LinkCheck::full);

// The surface such a comment describes on the mesh, without setting any property (the mesh's
// own knot properties, if any, are not looked at). Same checks as mesh_to_surface.
Surface comment_to_surface(const Mesh& mesh, const std::string& json,
                           LinkCheck links = LinkCheck::full);

}  // namespace nurbsub
