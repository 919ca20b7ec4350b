#pragma once
// The JSON model format (docs/formats-json.md): curves and surfaces with their knot data,
// written so that every coordinate, weight and knot interval reads back bit for bit. The JSON
// mesh model is in json_mesh.hpp (apart, so that this header needs no OpenMesh).
#include <string>

#include "nurbsub/formats/model.hpp"

namespace nurbsub {

// Parses and checks a model. Every problem throws InputError naming `source_name`, the JSON
// location (e.g. "points[3][1]", "u.knots[7]") and what is wrong.
Model read_json_model(const std::string& text, const std::string& source_name);

// Reads the file at `path` (IoError if it cannot be read) and parses it as above.
Model load_json_model(const std::string& path);

// The model as JSON text. Open directions are written with both "knots" (absolute, for people
// and other tools) and "intervals" (exact, authoritative when read back).
// Throws ValidationError if the model is inconsistent (e.g. a non-finite coordinate).
std::string write_json_model(const Model& model);

}  // namespace nurbsub
