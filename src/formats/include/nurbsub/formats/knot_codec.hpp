#pragma once
// The knot-data codec of the mesh formats: one place that turns a mesh's knot properties into
// the text that OBJ, OFF and PLY carry in a comment (and the JSON mesh model in its own keys),
// and back. Two kinds of knot data exist:
// - grid knot data (nurbsub/mesh/knot_properties.hpp): a structured grid's two directions, with
//   the "nurbsub:knots" mesh property; its comment is {"version": 1, "points": ..., "u": ...};
// - quad knot data (nurbsub/quad/quad_mesh.hpp): per-strip intervals, ratios, a degree and
//   weights on any quad mesh; its comment is {"type": "quad", "version": 1, "degree": d,
//   "intervals": [[i, j, h], ...], "ratios": [[i, j, r], ...], "weights": [...]}, every entry
//   keyed by vertex indices (docs/formats-mesh.md gives the exact layout).
// .om files store both kinds as persistent properties, as they are in memory.
#include <optional>
#include <string>
#include <vector>

#include "nurbsub/mesh/grid_mesh.hpp"
#include "nurbsub/mesh/mesh_types.hpp"

namespace nurbsub {

enum class KnotKind { none, grid, quad };

// grid: the mesh has "nurbsub:knots"; quad: it has no "nurbsub:knots" but a "nurbsub:degree"
// mesh property or a "nurbsub:interval" edge property; none otherwise.
KnotKind knot_kind(const Mesh& mesh);

// The mesh's knot data as one line of compact JSON for a comment, or nothing when it has none.
// Throws InputError when the data cannot be written as it is (a strip whose edges carry
// different intervals: the message names the face and both edges), so that nothing is written.
std::optional<std::string> encode_knot_comment(const Mesh& mesh);

// Sets the knot properties a comment describes (grid or quad, by its "type"). Throws InputError
// (without the file's name) for malformed JSON or data that does not fit the mesh.
void decode_knot_comment(Mesh& mesh, const std::string& json, LinkCheck links = LinkCheck::full);

// The parameter area of each face of a mesh with quad knot data, for viewers (PLY quality and
// colour, as knot_areas gives for grids): a quad's two adjacent edges' intervals multiplied, a
// face that is not a quad the square of its edges' mean interval. Empty for other meshes.
std::vector<double> quad_face_areas(const Mesh& mesh);

// Whether a comment's JSON holds quad knot data (its "type" is "quad"); false for anything else,
// including text that is not JSON.
bool is_quad_knot_comment(const std::string& json);

}  // namespace nurbsub
