#pragma once
// Every file format, in one table, and one reader and one writer for all of them. A document is
// what a file holds: a curve or a surface model (JSON, OBJ free-form, STEP, IGES), or a mesh with
// its knot properties (OBJ polygons, OFF, PLY, .om). SVG and PNG are pictures, written only. A
// file is read once; `-` is standard input or output, with the format named explicitly.
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "nurbsub/formats/model.hpp"
#include "nurbsub/formats/svg.hpp"
#include "nurbsub/mesh/knot_properties.hpp"

namespace nurbsub {

enum class Format { json, obj_mesh, obj_freeform, off, om, ply, svg, png, step, iges };

struct FormatInfo {
  Format format;
  const char* name;         // as given to --format: "json", "obj", "off", "om", "ply", "svg", "png", "step", "iges"
  const char* extension;    // ".json", ...: the two OBJ formats share ".obj"; .stp and .igs are aliases
  const char* description;  // "JSON model", "OBJ mesh", ...
  bool readable;
  bool writes_curves, writes_surfaces, writes_meshes;
};

// The table, one row per format.
std::span<const FormatInfo> format_table();
const FormatInfo& format_info(Format f);
const char* to_string(Format f);  // its description

// The formats written as a polygon mesh.
inline bool is_mesh_format(Format f) {
  return f == Format::obj_mesh || f == Format::off || f == Format::om || f == Format::ply;
}

// A mesh read from a file, shared so that documents can be moved (OpenMesh meshes cannot).
using MeshPtr = std::shared_ptr<Mesh>;

struct Document {
  Format format = Format::json;               // what it was read from (or is to be written as)
  std::variant<Curve, Surface, MeshPtr> content;
  std::string source;                         // the file's name, for messages ("<stdin>" for -)
  // For a mesh read from text: the line defining vertex or face `index` (0 when unknown).
  std::function<int(MeshElementError::Element, int index)> element_line = {};
  // For a grid mesh, its grid when it is known (as subdivide_mesh's `grid`): recovered once
  // while reading the knot comment, or made by the subdivision that made the mesh. Passed on
  // so that it is not recovered again; null when unknown. Whoever changes the mesh's
  // connectivity or its stored orientation resets it.
  std::shared_ptr<const GridTopology> grid = {};
  bool is_curve() const { return std::holds_alternative<Curve>(content); }
  bool is_surface() const { return std::holds_alternative<Surface>(content); }
  bool is_mesh() const { return std::holds_alternative<MeshPtr>(content); }
  const Mesh& mesh() const { return *std::get<MeshPtr>(content); }
};

// The error with the document's source and, for an element of a mesh read from text, the line
// defining it in front: "file:line: what".
InputError located(const Document& d, const InputError& e);

// The kind of content, for messages: "curve", "surface", "mesh".
const char* content_name(const Document& d);

struct ReadOptions {
  // The format by name (as --format takes it); required for "-", otherwise it overrides the
  // extension.
  std::optional<std::string> format;
  // STEP and IGES: the entity to read (read_cad_model's index); 0: the file's only B-spline
  // surface, else its only B-spline curve.
  int entity = 0;
};

// Reads a whole file (or standard input for "-"). The format comes from `opt.format` or the
// extension (case-insensitive); .obj is free-form geometry when it has a `cstype` statement, a
// polygon mesh otherwise. A file whose content is plainly another format than its name says
// (a PLY or .om file named .obj, binary OFF, JSON named .off, ...) gets a message saying what it
// looks like. Throws UsageError for an unknown format, IoError if the file cannot be read,
// InputError ("path:line: ...") if it is malformed.
Document read_document(const std::string& path, const ReadOptions& opt = {});

struct WriteOptions {
  std::optional<std::string> format;  // by name; required for "-", else overrides the extension
  bool freeform = false;      // .obj of a mesh document: OBJ free-form geometry of its grid surface
  bool polygon_mesh = false;  // .obj of a surface model: its control net as a polygon mesh
  bool ply_ascii = false;     // .ply: ASCII instead of binary little-endian
  std::vector<Curve> levels;  // .svg of a curve: the control polygons to draw with the exact curve
  // .svg or .png of a surface or grid mesh: the levels to draw side by side (default: the
  // document alone), and how (surface_levels_svg in svg.hpp).
  std::vector<Surface> surface_levels;
  NetPictureOptions picture;
  int png_width = 1600;  // pixels
  // Called once the output is written and flushed, before it replaces the file (for standard
  // output: before anything is written); if it throws, nothing is written (write_file_atomic).
  std::function<void()> before_commit;
};

// The format a document is written in to `path`: from the options or the extension. A curve or
// surface model to .obj is OBJ free-form (a polygon mesh with `polygon_mesh`), a mesh to .obj a
// polygon mesh (free-form with `freeform`). Throws UsageError naming the formats that can hold
// the document when the one asked for cannot, or when the name is unknown.
Format output_format(const std::string& path, const Document& doc, const WriteOptions& opt = {});

// Writes the document in output_format(path, doc, opt): atomically to a file (write_file_atomic),
// or to standard output for "-".
void write_document(const std::string& path, const Document& doc, const WriteOptions& opt = {});

// The grid surface of a document: the model itself, or the surface a grid mesh describes (its
// knot data, else uniform intervals with `defaults`). Throws InputError for a curve or a mesh
// that is not a grid, located as `located` does.
Surface document_surface(const Document& doc, const MeshDefaults& defaults = {});

}  // namespace nurbsub
