#pragma once
// Knot data of a grid surface as OpenMesh properties, following docs/spec/curves.md §7
// (knot intervals on a grid). With d = 2m + 1 or d = 2m and n points in a direction:
// - odd degree: every edge of that direction carries its interval in the EDGE property
//   "nurbsub:interval" (double); the edge from point i to i + 1 carries full-vector interval
//   c = i + m + 1 (open) or c = i (periodic). Edges of an even-degree direction hold NaN there.
// - even degree: every vertex carries its interval in the VERTEX property "nurbsub:u_interval"
//   or "nurbsub:v_interval" (double): point i carries c = i + m (open) or c = i (periodic).
// - rational weights: VERTEX property "nurbsub:weight" (double).
// - the rest in typed MESH properties (GridKnotHeader below): per direction its degree (int),
//   open/periodic flag (bool), origin (the absolute first knot, double) and the intervals beyond
//   each open boundary that have no edge or point to sit on (std::vector<double>); the grid size
//   (int) and its orientation (the vertex indices of grid nodes (0,0) and (1,0), int).
//   "nurbsub:u_degree" marks a mesh as carrying grid knot data. docs/formats-mesh.md gives the
//   exact layout.
// All of them are persistent, so OpenMesh's .om format stores them (and its own reader reads
// them back: every type is one OpenMesh registers).
#include <optional>
#include <string>
#include <vector>

#include "nurbsub/mesh/grid_mesh.hpp"
#include "nurbsub/mesh/sharp_features.hpp"
#include "nurbsub/surface/surface.hpp"

namespace nurbsub {

inline constexpr const char* kEdgeIntervalProperty = "nurbsub:interval";
inline constexpr const char* kUIntervalProperty = "nurbsub:u_interval";
inline constexpr const char* kVIntervalProperty = "nurbsub:v_interval";
inline constexpr const char* kWeightProperty = "nurbsub:weight";
// The mesh properties of GridKnotHeader.
inline constexpr const char* kUDegreeProperty = "nurbsub:u_degree";      // int
inline constexpr const char* kVDegreeProperty = "nurbsub:v_degree";      // int
inline constexpr const char* kUPeriodicProperty = "nurbsub:u_periodic";  // bool
inline constexpr const char* kVPeriodicProperty = "nurbsub:v_periodic";  // bool
inline constexpr const char* kUOriginProperty = "nurbsub:u_origin";      // double
inline constexpr const char* kVOriginProperty = "nurbsub:v_origin";      // double
inline constexpr const char* kUBeforeProperty = "nurbsub:u_before";      // std::vector<double>
inline constexpr const char* kUAfterProperty = "nurbsub:u_after";        // std::vector<double>
inline constexpr const char* kVBeforeProperty = "nurbsub:v_before";      // std::vector<double>
inline constexpr const char* kVAfterProperty = "nurbsub:v_after";        // std::vector<double>
inline constexpr const char* kUPointsProperty = "nurbsub:u_points";      // int
inline constexpr const char* kVPointsProperty = "nurbsub:v_points";      // int
inline constexpr const char* kCorner00Property = "nurbsub:corner_00";    // int
inline constexpr const char* kCorner10Property = "nurbsub:corner_10";    // int

// What the mesh properties of grid knot data hold.
struct DirectionHeader {
  int degree = 3;
  bool periodic = false;
  double origin = 0.0;
  // Open: the full vector's intervals before the first and after the last one carried by an
  // edge or a point (odd degree 2m + 1: m + 1 each, even 2m: m each). Periodic: none.
  std::vector<double> before, after;
  bool operator==(const DirectionHeader&) const = default;
};
struct GridKnotHeader {
  Index nu = 0, nv = 0;    // grid size
  GridOrientation corner;  // vertices of nodes (0,0) and (1,0)
  DirectionHeader u, v;
  bool operator==(const GridKnotHeader&) const = default;
};

// Used for meshes without knot data: uniform intervals, these degrees, clamped open sides.
// `boundary`: the boundary rule asked for (nullopt: the mesh's own, else boundary_rule_of's
// default); the grid path takes clamped only, so a mesh asked or defaulting to another rule
// takes the quad-mesh path.
struct MeshDefaults {
  int degree_u = 3, degree_v = 3;
  std::optional<BoundaryRule> boundary = std::nullopt;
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
// `grid`, if given, is the input's grid as recover_grid(mesh, stored_orientation(mesh)) gives
// it (known from reading the file, e.g. decode_knot_comment's): it is used instead of
// recovering the grid again. `out_grid`, if given, receives the new mesh's grid (for
// grid_knots, so that writing the result need not recover it either).
Mesh subdivide_mesh(const Mesh& mesh, const SubdivideOptions& opt = {},
                    const MeshDefaults& defaults = {}, const GridTopology* grid = nullptr,
                    GridTopology* out_grid = nullptr);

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

// Whether the mesh carries grid knot data (the mesh property "nurbsub:u_degree").
bool has_knot_data(const Mesh& mesh);

// The mesh properties of grid knot data, or nothing when the mesh has none. Throws InputError
// naming the property when one is missing, has another type or holds an impossible value (a
// degree out of 1..kMaxDegree, a negative size, a corner that is no vertex).
std::optional<GridKnotHeader> grid_knot_header(const Mesh& mesh);

// Sets the mesh properties of grid knot data (persistent), leaving the edge and vertex
// properties as they are. Throws InputError for a size that does not fit an int.
void set_grid_knot_header(Mesh& mesh, const GridKnotHeader& header);

// The grid orientation stored with the knot data, if any.
std::optional<GridOrientation> stored_orientation(const Mesh& mesh);

// A mesh's grid knot data as full interval vectors: the grid recovered with the stored
// orientation, every strip checked as mesh_to_surface checks it, the weights row-major by grid
// node (empty for a polynomial surface). The points are not looked at. Nothing when the mesh
// has no grid knot data. `grid`, if given, is the mesh's grid (as subdivide_mesh's `grid`),
// used instead of recovering it.
struct GridKnots {
  GridTopology grid;
  Direction u, v;
  std::vector<double> weights;
};
std::optional<GridKnots> grid_knots(const Mesh& mesh, const GridTopology* grid = nullptr);

// The surface on the mesh's points laid out on `grid` (the mesh's own) with these knots and
// weights (row-major by grid node, empty for a polynomial surface), checked as mesh_to_surface
// checks it.
Surface grid_surface(const Mesh& mesh, const GridTopology& grid, Direction u, Direction v,
                     std::vector<double> weights);

// Replaces the mesh's knot properties by `u`, `v` and `weights` (row-major by grid node, empty
// for a polynomial surface) laid out on `grid`, which must be the mesh's own grid.
void set_knot_data(Mesh& mesh, const GridTopology& grid, const Direction& u, const Direction& v,
                   const std::vector<double>& weights);

// Removes every nurbsub property.
void remove_knot_data(Mesh& mesh);

// Marks the nurbsub properties persistent (OpenMesh's .om reader recreates them without it).
void make_knot_data_persistent(Mesh& mesh);

}  // namespace nurbsub
