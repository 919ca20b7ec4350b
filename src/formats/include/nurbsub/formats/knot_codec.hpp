#pragma once
// The knot-data codec of the mesh formats: one place that turns a mesh's knot properties into
// the text that OBJ, OFF and PLY carry in a comment (and the JSON mesh model in its own keys),
// and back. Two kinds of knot data exist:
// - grid knot data (nurbsub/mesh/knot_properties.hpp): a structured grid's two directions, in
//   typed properties ("nurbsub:u_degree" marks them); its comment is {"version": 1, "points":
//   ..., "corner": ..., "u": {"degree": ..., "periodic": ..., "origin": ..., "intervals": ...},
//   "v": ..., "weights": ...}, each direction read as the JSON model reads one;
// - quad knot data (nurbsub/quad/quad_mesh.hpp): per-strip intervals, ratios, a degree and
//   weights on any quad mesh; its comment is {"type": "quad", "version": 1, "degree": d,
//   "intervals": [[i, j, h], ...], "ratios": [[i, j, r], ...], "weights": [...]}, every entry
//   keyed by vertex indices (docs/formats-mesh.md gives the exact layout).
// .om files store both kinds as persistent properties, as they are in memory. Older .om files
// kept the grid's mesh-level knot data as one JSON string, the mesh property "nurbsub:knots";
// reading them converts it (convert_legacy_knot_data).
#include <optional>
#include <string>
#include <vector>

#include "nurbsub/mesh/grid_mesh.hpp"
#include "nurbsub/mesh/mesh_types.hpp"

namespace nurbsub {

enum class KnotKind { none, grid, quad };

// grid: the mesh has grid knot data (has_knot_data); quad: it has none but a "nurbsub:degree"
// mesh property or a "nurbsub:interval" edge property; none otherwise.
KnotKind knot_kind(const Mesh& mesh);

// The mesh's knot data as one line of compact JSON for a comment, or nothing when it has none.
// Throws InputError when the data cannot be written as it is (a strip whose edges carry
// different intervals: the message names the face and both edges), so that nothing is written.
// `grid`, if given, is the mesh's grid (as subdivide_mesh's `grid`; grid knot data only), used
// instead of recovering it.
std::optional<std::string> encode_knot_comment(const Mesh& mesh,
                                               const GridTopology* grid = nullptr);

// Sets the knot properties a comment describes (grid or quad, by its "type"); for a grid, the
// mesh's grid is recovered with the stored orientation. Throws InputError (without the file's
// name) for malformed JSON or data that does not fit the mesh. `links`: as for recover_grid.
// `grid`, if given, receives the grid recovered for grid knot data (untouched for quad data), to
// be passed on to subdivide_mesh and the writers instead of recovering it again.
void decode_knot_comment(Mesh& mesh, const std::string& json, LinkCheck links = LinkCheck::full,
                         GridTopology* grid = nullptr);

// The grid surface a grid knot comment describes on the mesh, without setting any property
// (the mesh's own knot properties, if any, are not looked at): the checks of decode_knot_comment
// and mesh_to_surface. InputError for a quad knot comment.
Surface grid_comment_surface(const Mesh& mesh, const std::string& json,
                             LinkCheck links = LinkCheck::full);

// The legacy mesh property of grid knot data (std::string, compact JSON: the fields of
// GridKnotHeader, docs/formats-mesh.md).
inline constexpr const char* kLegacyKnotsProperty = "nurbsub:knots";

// Replaces a legacy "nurbsub:knots" property by the typed mesh properties it describes (the
// edge and vertex properties are the same in both layouts); nothing without one. Throws
// InputError ("knot data (mesh property nurbsub:knots): ...") for malformed data.
void convert_legacy_knot_data(Mesh& mesh);

// The parameter area of each face of a mesh with quad knot data, for viewers (PLY quality and
// colour, as knot_areas gives for grids): a quad's two adjacent edges' intervals multiplied, a
// face that is not a quad the square of its edges' mean interval. Empty for other meshes.
std::vector<double> quad_face_areas(const Mesh& mesh);

// Whether a comment's JSON holds quad knot data (its "type" is "quad"); false for anything else,
// including text that is not JSON.
bool is_quad_knot_comment(const std::string& json);

}  // namespace nurbsub
