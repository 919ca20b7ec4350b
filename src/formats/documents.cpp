#include "nurbsub/formats/documents.hpp"

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstring>
#include <filesystem>

#include "nurbsub/formats/atomic_file.hpp"
#include "nurbsub/formats/cad.hpp"
#include "nurbsub/formats/json_mesh.hpp"
#include "nurbsub/formats/json_model.hpp"
#include "nurbsub/mesh/sharp_features.hpp"
#include "nurbsub/formats/knot_codec.hpp"
#include "nurbsub/formats/mesh_files.hpp"
#include "nurbsub/formats/obj_freeform.hpp"
#include "nurbsub/formats/svg.hpp"
#include "nurbsub/kernel/errors.hpp"
#include "mesh_text.hpp"

namespace nurbsub {

namespace {

constexpr std::array<FormatInfo, 10> kFormats{{
    {Format::json, "json", ".json", "JSON model", true, true, true, true},
    {Format::obj_mesh, "obj", ".obj", "OBJ mesh", true, false, true, true},
    {Format::obj_freeform, "obj", ".obj", "OBJ free-form", true, true, true, true},
    {Format::off, "off", ".off", "OFF mesh", true, false, true, true},
    {Format::om, "om", ".om", "OpenMesh .om", true, false, true, true},
    {Format::ply, "ply", ".ply", "PLY mesh", true, false, true, true},
    {Format::svg, "svg", ".svg", "SVG drawing", false, true, true, true},
    {Format::png, "png", ".png", "PNG picture", false, true, true, true},
    {Format::step, "step", ".step", "STEP (AP214) B-spline geometry", true, true, true, true},
    {Format::iges, "iges", ".iges", "IGES B-spline geometry", true, true, true, true},
}};

// Other extensions of a format: the key find_format looks up instead.
std::string canonical(const std::string& key) {
  if (key == "stp") return "step";
  if (key == "igs") return "iges";
  return key;
}

CadFormat cad_of(Format f) { return f == Format::step ? CadFormat::step : CadFormat::iges; }

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return s;
}

std::string extension(const std::string& path) {
  return lower(std::filesystem::path(path).extension().string());
}

std::string display_name(const std::string& path) { return path == "-" ? "<stdin>" : path; }

// The format named by --format or by the extension: the first row with that name (for "obj" the
// mesh row; which OBJ it is comes from the content or the document).
const FormatInfo* find_format(const std::string& path, const std::optional<std::string>& name,
                              const char* direction) {
  std::string key;
  if (name) {
    key = lower(*name);
    if (!key.empty() && key[0] == '.') key.erase(0, 1);
  } else if (path == "-") {
    // The formats that can be read, or written, there: all of them.
    const bool output = std::strcmp(direction, "output") == 0;
    std::string names;
    for (const FormatInfo& f : kFormats)
      if ((output || f.readable) && names.find(f.name) == std::string::npos)
        names += (names.empty() ? "" : ", ") + std::string(f.name);
    throw UsageError(std::string("standard ") + direction + " needs --format (" + names + ")");
  } else {
    key = extension(path);
    if (!key.empty()) key.erase(0, 1);
  }
  key = canonical(key);
  for (const FormatInfo& f : kFormats)
    if (key == f.name) return &f;
  return nullptr;
}

// What the first bytes of a file say it is, when they plainly say so; empty when they do not.
std::string looks_like(std::string_view bytes) {
  auto starts = [&](std::string_view p) { return bytes.substr(0, p.size()) == p; };
  std::string_view head = bytes.substr(0, 4096);
  if (starts("\xEF\xBB\xBF")) head.remove_prefix(3);
  const std::size_t first = head.find_first_not_of(" \t\r\n");
  const std::string_view text = first == std::string_view::npos ? std::string_view() : head.substr(first);
  if (starts("ply\n") || starts("ply\r")) return "a PLY file";
  if (starts("OM") && bytes.size() >= 4 && (bytes[2] == 'T' || bytes[2] == 'Q' || bytes[2] == 'P'))
    return "an OpenMesh .om file";
  if (text.substr(0, 10) == "OFF BINARY" || text.substr(0, 11) == "COFF BINARY" ||
      text.substr(0, 11) == "NOFF BINARY")
    return "a binary OFF file (nurbsub reads ASCII OFF; convert it to ASCII OFF or PLY)";
  if (starts("\x89PNG")) return "a PNG image";
  if (text.substr(0, 12) == "ISO-10303-21") return "a STEP file";
  if (text.substr(0, 5) == "solid" && head.find("facet") != std::string_view::npos) return "an STL file";
  if (!text.empty() && (text[0] == '{' || text[0] == '[')) return "a JSON document";
  if (text.substr(0, 5) == "<?xml" || text.substr(0, 4) == "<svg") return "an XML/SVG document";
  if (head.find('\0') != std::string_view::npos) return "binary data";
  return {};
}

// Refuses, with what the file looks like, content that is plainly not `f`.
void check_looks_like(std::string_view bytes, Format f, const std::string& name) {
  const std::string seen = looks_like(bytes);
  if (seen.empty()) return;
  const bool fits = (f == Format::ply && seen == "a PLY file") ||
                    (f == Format::json && seen == "a JSON document") ||
                    (f == Format::om && seen == "an OpenMesh .om file");
  if (!fits)
    throw InputError(name + ": this looks like " + seen + ", not " + to_string(f) +
                     " text; give the file the extension of its format or name it with --format");
}

MeshFormat mesh_format_of(Format f) {
  switch (f) {
    case Format::obj_mesh: return MeshFormat::obj;
    case Format::off: return MeshFormat::off;
    case Format::om: return MeshFormat::om;
    default: return MeshFormat::ply;
  }
}

std::string names_that_write(bool curve, bool surface, bool mesh) {
  std::string out;
  for (const FormatInfo& f : kFormats) {
    if (f.format == Format::obj_freeform) continue;  // .obj is listed once
    const bool ok = (curve && f.writes_curves) || (surface && f.writes_surfaces) || (mesh && f.writes_meshes) ||
                    (f.format == Format::obj_mesh && curve);
    if (!ok) continue;
    if (!out.empty()) out += ", ";
    out += f.extension;
  }
  return out;
}

}  // namespace

std::span<const FormatInfo> format_table() { return kFormats; }

const FormatInfo& format_info(Format f) {
  for (const FormatInfo& i : kFormats)
    if (i.format == f) return i;
  return kFormats[0];
}

const char* to_string(Format f) { return format_info(f).description; }

const char* content_name(const Document& d) {
  return d.is_curve() ? "curve" : d.is_surface() ? "surface" : "mesh";
}

namespace {

// An error of the same class with another message.
[[noreturn]] void rethrow_as(ErrorKind kind, const std::string& what) {
  switch (kind) {
    case ErrorKind::usage: throw UsageError(what);
    case ErrorKind::input: throw InputError(what);
    case ErrorKind::validation: throw ValidationError(what);
    case ErrorKind::io: throw IoError(what);
    case ErrorKind::resource: throw ResourceError(what);
  }
  throw Error(kind, what);
}

// `read(path)` for a reader that reads by name (OCCT's, the .om reader): given standard input
// ("-"), on a temporary copy of it, its messages naming <stdin> instead of the copy.
template <class Read>
auto read_by_name(const std::string& path, const char* extension, Read read) {
  if (path != "-") return read(path);
  const FileBytes in(path);
  const TemporaryCopy copy(in.text(), extension);
  try {
    return read(copy.path());
  } catch (const Error& e) {
    std::string what = e.what();
    for (std::size_t at = what.find(copy.path()); at != std::string::npos; at = what.find(copy.path(), at))
      what.replace(at, copy.path().size(), "<stdin>");
    rethrow_as(e.kind(), what);
  }
}

}  // namespace

Document read_document(const std::string& path, const ReadOptions& opt) {
  const std::string name = display_name(path);
  std::error_code ec;
  if (path != "-" && std::filesystem::is_directory(path, ec))
    throw IoError("cannot read " + path + ": it is a directory, not a file");
  const FormatInfo* f = find_format(path, opt.format, "input");
  if (!f || !f->readable) {
    if (path != "-" && !opt.format && !std::filesystem::exists(path)) throw IoError(path + ": no such file");
    throw UsageError(name + ": unknown input format '" + (opt.format ? *opt.format : extension(path)) +
                     "' (nurbsub reads .json, .obj, .off, .om, .ply, .step/.stp and .iges/.igs)");
  }
  if (opt.entity != 0 && f->format != Format::step && f->format != Format::iges)
    throw UsageError(name + ": --entity chooses an entity of a STEP or IGES file, not of " + to_string(f->format));
  if (f->format == Format::step || f->format == Format::iges) {
    Model m = read_by_name(path, f->extension, [&](const std::string& p) { return read_cad_model(p, opt.entity, cad_of(f->format)); });
    if (is_curve(m)) return {f->format, std::move(std::get<Curve>(m)), name};
    return {f->format, std::move(std::get<Surface>(m)), name};
  }
  if (f->format == Format::om) {
    return {Format::om, MeshPtr(new Mesh(read_by_name(path, ".om", [](const std::string& p) { return read_mesh(p); }))), name};
  }
  const FileBytes file(path);
  const std::string_view bytes = file.text();
  if (f->format == Format::json) {
    check_looks_like(bytes, Format::json, name);
    JsonDocument j = read_json_document(std::string(bytes), name);
    if (j.mesh) return {Format::json, MeshPtr(std::move(j.mesh)), name};
    Model& m = *j.model;
    if (is_curve(m)) return {Format::json, std::move(std::get<Curve>(m)), name};
    return {Format::json, std::move(std::get<Surface>(m)), name};
  }
  if (f->format == Format::obj_mesh) {
    check_looks_like(bytes, Format::obj_mesh, name);
    const std::string text(bytes);
    if (looks_like_obj_freeform(text)) {
      Model m = read_obj_freeform(text, name);
      if (is_curve(m)) return {Format::obj_freeform, std::move(std::get<Curve>(m)), name};
      return {Format::obj_freeform, std::move(std::get<Surface>(m)), name};
    }
  } else {
    check_looks_like(bytes, f->format, name);
  }
  auto text = std::make_shared<MeshText>(f->format == Format::obj_mesh ? parse_obj(bytes, name)
                                          : f->format == Format::off    ? parse_off(bytes, name)
                                                                        : parse_ply(bytes, name));
  auto grid = std::make_shared<GridTopology>();
  Document d{f->format, MeshPtr(new Mesh(build_mesh(*text, name, grid.get()))), name};
  if (grid->nu > 0) d.grid = std::move(grid);
  d.element_line = [text](MeshElementError::Element e, int index) {
    const LineTable& lines = e == MeshElementError::Element::vertex ? text->vertex_lines : text->face_lines;
    return index >= 0 && std::size_t(index) < lines.size() ? lines[std::size_t(index)] : 0;
  };
  return d;
}

Format output_format(const std::string& path, const Document& doc, const WriteOptions& opt) {
  check_output_path(path);  // a directory is refused before the work, not after it
  const FormatInfo* f = find_format(path, opt.format, "output");
  const std::string name = path == "-" ? "<stdout>" : path;
  const std::string can = names_that_write(doc.is_curve(), doc.is_surface(), doc.is_mesh());
  if (!f)
    throw UsageError(name + ": unknown output format '" + (opt.format ? *opt.format : extension(path)) +
                     "' (a " + content_name(doc) + " can be written as " + can + ")");
  Format out = f->format;
  if (out == Format::obj_mesh) {
    if (doc.is_curve()) {
      if (opt.polygon_mesh)
        throw UsageError(name + ": a curve has no polygon mesh; without --polygon-mesh, .obj holds it as OBJ free-form");
      out = Format::obj_freeform;
    } else if (doc.is_surface()) {
      if (!opt.polygon_mesh) out = Format::obj_freeform;
    } else if (opt.freeform) {
      out = Format::obj_freeform;
    }
  }
  const FormatInfo& i = format_info(out);
  const bool ok = (doc.is_curve() && i.writes_curves) || (doc.is_surface() && i.writes_surfaces) ||
                  (doc.is_mesh() && i.writes_meshes);
  if (!ok)
    throw UsageError(name + ": " + i.description + " cannot hold a " + content_name(doc) + "; a " +
                     content_name(doc) + " can be written as " + can);
  return out;
}

void write_document(const std::string& path, const Document& doc, const WriteOptions& opt) {
  const Format format = output_format(path, doc, opt);
  switch (format) {
    case Format::json:
    case Format::obj_freeform: {
      // A mesh with quad knot data, or without knot data and not a grid: the JSON mesh model
      // (a grid mesh is written as the surface it describes).
      if (format == Format::json && doc.is_mesh() && knot_kind(doc.mesh()) != KnotKind::grid) {
        // (A plain grid with sharp features stays a mesh: the surface model has no place for them.)
        bool grid = false;
        const SharpFeatures sharp = read_sharp_features(doc.mesh());
        const bool has_sharp = sharp.any_sharp() || sharp.boundary ||
                               sharp.crease_method != CreaseMethod::uniform ||
                               sharp.triangles != TriangleRule::catmark;
        if (knot_kind(doc.mesh()) == KnotKind::none && !has_sharp) {
          try {
            (void)recover_grid(doc.mesh());
            grid = true;
          } catch (const InputError&) {
          }
        }
        if (!grid) {
          write_output(path, write_json_mesh(doc.mesh()), opt.before_commit);
          return;
        }
      }
      Model m;
      if (doc.is_curve()) m = std::get<Curve>(doc.content);
      else m = document_surface(doc);
      write_output(path, format == Format::json ? write_json_model(m) : write_obj_freeform(m), opt.before_commit);
      return;
    }
    case Format::svg:
    case Format::png: {
      if (doc.is_curve()) {
        const Curve& c = std::get<Curve>(doc.content);
        const std::vector<Curve> all = opt.levels.empty() ? std::vector<Curve>{c} : opt.levels;
        write_output(path, format == Format::svg ? curve_levels_svg(all, all.front(), 400)
                                                 : curve_levels_png(all, all.front(), 400, opt.png_width),
                     opt.before_commit);
        return;
      }
      const std::vector<Surface> all =
          opt.surface_levels.empty() ? std::vector<Surface>{document_surface(doc)} : opt.surface_levels;
      write_output(path, format == Format::svg ? surface_levels_svg(all, opt.picture)
                                               : surface_levels_png(all, opt.png_width, opt.picture),
                   opt.before_commit);
      return;
    }
    case Format::step:
    case Format::iges: {
      Model m;
      if (doc.is_curve()) m = std::get<Curve>(doc.content);
      else m = document_surface(doc);
      write_output(path, cad_text(m, cad_of(format), path == "-" ? "<stdout>" : path), opt.before_commit);
      return;
    }
    case Format::obj_mesh:
    case Format::off:
    case Format::om:
    case Format::ply:
    {
      // PLY is binary unless `ply_ascii` asks for text.
      const auto write = [&](std::FILE* f, const Mesh& mesh, const GridTopology* grid) {
        if (format == Format::ply && opt.ply_ascii) return write_mesh_ply(f, mesh, false, grid);
        write_mesh(f, mesh_format_of(format), mesh, grid);
      };
      if (doc.is_mesh()) {
        write_output(path, [&](std::FILE* f) { write(f, doc.mesh(), doc.grid.get()); }, opt.before_commit);
      } else {
        const Mesh mesh = surface_to_mesh(std::get<Surface>(doc.content));
        write_output(path, [&](std::FILE* f) { write(f, mesh, nullptr); }, opt.before_commit);
      }
      return;
    }
  }
}

InputError located(const Document& d, const InputError& e) {
  std::string where = d.source;
  if (const auto* m = dynamic_cast<const MeshElementError*>(&e)) {
    const int line = d.element_line ? d.element_line(m->element, m->index) : 0;
    if (line > 0) {
      where += ':';
      where += std::to_string(line);
    }
    where += ": ";
    where += e.what();
    return MeshElementError(m->element, m->index, where);
  }
  where += ": ";
  where += e.what();
  return InputError(where);
}

Surface document_surface(const Document& doc, const MeshDefaults& defaults) {
  if (doc.is_surface()) return std::get<Surface>(doc.content);
  if (doc.is_curve()) throw InputError(doc.source + ": a curve, not a surface");
  try {
    return mesh_to_surface(doc.mesh(), defaults);
  } catch (const InputError& e) {
    throw located(doc, e);
  }
}

}  // namespace nurbsub
