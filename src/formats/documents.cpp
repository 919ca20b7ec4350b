#include "nurbsub/formats/documents.hpp"

#include <algorithm>
#include <filesystem>

#include "nurbsub/formats/atomic_file.hpp"
#include "nurbsub/formats/json_model.hpp"
#include "nurbsub/formats/obj_freeform.hpp"
#include "nurbsub/formats/svg.hpp"
#include "nurbsub/kernel/errors.hpp"
#include "nurbsub/mesh/grid_mesh.hpp"
#include "nurbsub/mesh/knot_properties.hpp"
#include "nurbsub/formats/mesh_files.hpp"

namespace nurbsub {

namespace {
std::string extension(const std::string& path) {
  std::string e = std::filesystem::path(path).extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return e;
}
}  // namespace

const char* to_string(Format f) {
  switch (f) {
    case Format::json: return "JSON model";
    case Format::obj_mesh: return "OBJ mesh";
    case Format::obj_freeform: return "OBJ free-form";
    case Format::off: return "OFF mesh";
    case Format::om: return "OpenMesh .om";
    case Format::ply: return "PLY mesh";
    case Format::svg: return "SVG drawing";
  }
  return "?";
}

Format format_for_output(const std::string& path, Format input, bool freeform) {
  const std::string e = extension(path);
  if (e == ".json") return Format::json;
  if (e == ".obj") return freeform || input == Format::obj_freeform ? Format::obj_freeform : Format::obj_mesh;
  if (e == ".off") return Format::off;
  if (e == ".om") return Format::om;
  if (e == ".ply") return Format::ply;
  if (e == ".svg") return Format::svg;
  throw UsageError(path + ": unknown output format '" + e +
                   "' (use .json, .obj, .off, .om, .ply or .svg)");
}

Document read_document(const std::string& path, const ReadOptions& opt) {
  const std::string e = extension(path);
  MeshDefaults defaults;
  defaults.degree_u = opt.degree_u;
  defaults.degree_v = opt.degree_v;
  if (e == ".json") return {load_json_model(path), Format::json};
  if (e == ".obj") {
    std::string text = read_file(path);
    if (looks_like_obj_freeform(text)) return {read_obj_freeform(text, path), Format::obj_freeform};
    return {load_mesh_surface(path, defaults), Format::obj_mesh};
  }
  if (e == ".off") return {load_mesh_surface(path, defaults), Format::off};
  if (e == ".om") return {load_mesh_surface(path, defaults), Format::om};
  if (e == ".ply") return {load_mesh_surface(path, defaults), Format::ply};
  if (!std::filesystem::exists(path)) throw IoError(path + ": no such file");
  throw UsageError(path + ": unknown input format '" + e + "' (use .json, .obj, .off, .om or .ply)");
}

void write_document(const std::string& path, Format format, const Model& model,
                    const std::vector<Curve>& levels) {
  switch (format) {
    case Format::json:
      write_file_atomic(path, write_json_model(model));
      return;
    case Format::obj_freeform:
      write_file_atomic(path, write_obj_freeform(model));
      return;
    case Format::svg: {
      if (!is_curve(model)) throw UsageError(path + ": SVG output is for curves; write surfaces as .obj, .off, .om, .ply or .json");
      const Curve& c = std::get<Curve>(model);
      std::vector<Curve> all = levels.empty() ? std::vector<Curve>{c} : levels;
      write_file_atomic(path, curve_levels_svg(all, all.front(), 400));
      return;
    }
    case Format::obj_mesh:
    case Format::off:
    case Format::om:
    case Format::ply:
      if (!is_surface(model))
        throw UsageError(path + ": a curve cannot be written as a mesh; use .json, .obj (free-form) or .svg");
      save_mesh_surface(path, std::get<Surface>(model));
      return;
  }
}

}  // namespace nurbsub
