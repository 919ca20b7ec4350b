#pragma once
// The JSON model format (docs/formats-json.md): curves and surfaces with their knot data,
// written so that every coordinate, weight and knot interval reads back bit for bit.
#include <memory>
#include <optional>
#include <string>

#include "nurbsub/formats/model.hpp"
#include "nurbsub/mesh/mesh_types.hpp"

namespace nurbsub {

// Parses and checks a model. Every problem throws InputError naming `source_name`, the JSON
// location (e.g. "points[3][1]", "u.knots[7]") and what is wrong.
Model read_json_model(const std::string& text, const std::string& source_name);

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

// Reads the file at `path` (IoError if it cannot be read) and parses it as above.
Model load_json_model(const std::string& path);

// The model as JSON text. Open directions are written with both "knots" (absolute, for people
// and other tools) and "intervals" (exact, authoritative when read back).
// Throws ValidationError if the model is inconsistent (e.g. a non-finite coordinate).
std::string write_json_model(const Model& model);

}  // namespace nurbsub
