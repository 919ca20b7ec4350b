#pragma once
// The JSON mesh model (docs/formats-json.md), read and written with the curve and surface models
// (json_model.cpp).
#include <memory>
#include <optional>
#include <string>

#include "nurbsub/formats/model.hpp"
#include "nurbsub/mesh/mesh_types.hpp"

namespace nurbsub {

// A JSON document: a model, or (type "mesh", the JSON mesh model of docs/formats-json.md) a
// polygon mesh with its quad knot data: {"type": "mesh", "degree": d, "points": [[x, y, z], ...],
// "faces": [[i, j, k, l], ...], "intervals": [[i, j, h], ...], "ratios": [[i, j, r], ...],
// "weights": [w, ...]}, indices from 0, every key but "type", "points" and "faces" optional
// (unknown keys are ignored).
// Mesh errors name the element (face index, edge (i, j), intervals[k]) after `source_name`.
struct JsonDocument {
  std::optional<Model> model;
  std::shared_ptr<Mesh> mesh;
};
JsonDocument read_json_document(const std::string& text, const std::string& source_name);

// A mesh as the JSON mesh model: one "intervals" entry per strip, its degree if it has one,
// ratios and weights if it has them. Throws InputError for knot data that cannot be written (a
// strip whose edges carry different intervals).
std::string write_json_mesh(const Mesh& mesh);

}  // namespace nurbsub
