#pragma once
// Quad knot data as members of a JSON object, shared by the knot comment of the mesh formats and
// the JSON mesh model (knot_codec.cpp): "degree", "intervals" [[i, j, h], ...], "ratios"
// [[i, j, r], ...], "weights" [w, ...], every entry keyed by vertex indices (0-based).
#include <nlohmann/json.hpp>
#include <string>

#include "nurbsub/mesh/mesh_types.hpp"

namespace nurbsub {

// Appends the members (after others: each starts with `sep`, e.g. "," or ",\n  "). Intervals:
// one entry per strip when `every_strip`, else only the strips whose interval is not 1.
// Ratios: one entry per strip that has one; weights only for rational meshes; the degree (when
// `with_degree`) if the mesh has one. Throws InputError naming the
// face and both edges for a strip whose edges carry different intervals, or the edge whose
// interval is not finite.
void append_quad_knots(std::string& out, const Mesh& mesh, bool every_strip, const char* sep,
                       bool with_degree = true);

// Sets the quad knot properties from those members of `obj` (each optional). Errors throw
// InputError("<prefix><member>[k]: what"), e.g. prefix "mesh.json: ", naming the entry and the
// edge (i, j): an index out of range, (i, j) not an edge, a non-finite or negative interval, two
// entries for one strip with different values (naming the face of the second edge and both
// edges), a ratio outside (0, 1), a weight count that is not the vertex count.
void apply_quad_knots(Mesh& mesh, const nlohmann::json& obj, const std::string& prefix);

}  // namespace nurbsub
