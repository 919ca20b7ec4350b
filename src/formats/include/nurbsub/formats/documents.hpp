#pragma once
// Reading and writing every format the CLI knows, chosen by file extension (and, for .obj, by
// content: free-form geometry if it has a `cstype` statement, a polygonal mesh otherwise).
#include <string>

#include "nurbsub/formats/model.hpp"

namespace nurbsub {

enum class Format { json, obj_mesh, obj_freeform, off, om, ply, svg };

// The formats written as a mesh (surface_to_mesh of a surface).
inline bool is_mesh_format(Format f) {
  return f == Format::obj_mesh || f == Format::off || f == Format::om || f == Format::ply;
}

struct Document {
  Model model;
  Format format = Format::json;  // what it was read from
};

struct ReadOptions {
  int degree_u = 3, degree_v = 3;  // for plain meshes without knot data
};

Format format_for_output(const std::string& path, Format input, bool freeform);
const char* to_string(Format f);

Document read_document(const std::string& path, const ReadOptions& opt);

// Writes atomically: a temporary in the target's directory, renamed when complete.
// `levels` (curves only, for .svg) are the control polygons to draw with the exact curve.
void write_document(const std::string& path, Format format, const Model& model,
                    const std::vector<Curve>& levels = {});

}  // namespace nurbsub
