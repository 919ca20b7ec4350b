// Writers for OBJ, OFF and PLY (own, buffered, shortest round-trip numbers) and .om (own, in
// OpenMesh's format: mesh_om.cpp).
// The knot data goes where viewers ignore it: a comment after the last face (OBJ, OFF), a header
// comment (PLY), persistent properties (.om).
#include <OpenMesh/Core/IO/MeshIO.hh>
#include <algorithm>
#include <array>
#include <cmath>
#include <bit>
#include <cerrno>
#include <charconv>
#include <cstdint>
#include <cstring>
#include <iterator>
#include <limits>
#include <optional>
#include <sstream>

#include "nurbsub/formats/knot_codec.hpp"
#include "nurbsub/formats/mesh_files.hpp"
#include "nurbsub/formats/mesh_om.hpp"
#include "area_colour.hpp"
#include "out_buffer.hpp"
#include "sharp_text.hpp"

namespace nurbsub {

namespace {

void require_compact(const Mesh& m) {
  if (std::size_t(std::distance(m.vertices().begin(), m.vertices().end())) != m.n_vertices() ||
      std::size_t(std::distance(m.faces().begin(), m.faces().end())) != m.n_faces())
    throw InputError("the mesh has deleted elements; call garbage_collection() before writing");
}

void points_as_text(OutBuffer& out, const Mesh& m, std::string_view prefix) {
  for (auto v : m.vertices()) {
    const auto& p = m.point(v);
    out.text(prefix);
    out.number(p[0]);
    out.ch(' ');
    out.number(p[1]);
    out.ch(' ');
    out.number(p[2]);
    out.ch('\n');
  }
}

void knot_comment(OutBuffer& out, const std::optional<std::string>& knots) {
  if (!knots) return;
  out.text("# nurbsub-knots ");
  out.text(*knots);
  out.ch('\n');
}

}  // namespace

void write_mesh_obj(std::FILE* f, const Mesh& m, const GridTopology* grid) {
  require_compact(m);
  // The knot comment is computed first: a mesh whose knot data is inconsistent writes nothing.
  std::optional<std::string> knots = encode_knot_comment(m, grid);
  const SharpOut sharp = sharp_out(m);  // (likewise)
  OutBuffer out(f);
  points_as_text(out, m, "v ");
  for (auto face : m.faces()) {
    out.ch('f');
    for (auto v : m.fv_range(face)) {
      out.ch(' ');
      out.integer(v.idx() + 1);
    }
    out.ch('\n');
  }
  write_obj_tags(out, sharp);
  knot_comment(out, knots);
  out.flush();
}

// Faces as "count i0 i1 ..." lines, 0-based: the body of OFF and of ASCII PLY.
static void faces_counted_as_text(OutBuffer& out, const Mesh& m) {
  for (auto face : m.faces()) {
    out.integer(m.valence(face));
    for (auto v : m.fv_range(face)) {
      out.ch(' ');
      out.integer(v.idx());
    }
    out.ch('\n');
  }
}

void write_mesh_off(std::FILE* f, const Mesh& m, const GridTopology* grid) {
  require_compact(m);
  std::optional<std::string> knots = encode_knot_comment(m, grid);
  const SharpOut sharp = sharp_out(m);  // (likewise: an error writes nothing)
  OutBuffer out(f);
  // Counts on their own line (OpenMesh misreads them on the OFF line) and no comment before
  // them (its reader then reads nothing).
  out.text("OFF\n");
  out.integer(static_cast<long long>(m.n_vertices()));
  out.ch(' ');
  out.integer(static_cast<long long>(m.n_faces()));
  out.text(" 0\n");
  points_as_text(out, m, "");
  faces_counted_as_text(out, m);
  knot_comment(out, knots);
  write_obj_tags(out, sharp, "# nurbsub-");
  out.flush();
}

void write_mesh_ply(std::FILE* f, const Mesh& m, bool binary, const GridTopology* grid) {
  require_compact(m);
  for (auto face : m.faces())
    if (m.valence(face) > 255)
      throw InputError("face " + std::to_string(face.idx()) + " has more than 255 vertices");
  std::optional<std::string> knots = encode_knot_comment(m, grid);
  const SharpOut sharp = sharp_out(m);
  OutBuffer out(f);
  out.text("ply\nformat ");
  out.text(binary ? "binary_little_endian" : "ascii");
  out.text(" 1.0\ncomment written by nurbsub\n");
  if (knots) {
    // MeshLab rejects PLY header lines longer than about 500 characters: split the JSON over
    // continuation comments ("nurbsub-knots+"), which the reader joins. Compact JSON has no
    // white space, so no character is lost at a split.
    constexpr std::size_t kChunk = 400;
    for (std::size_t at = 0; at < knots->size(); at += kChunk) {
      out.text(at == 0 ? "comment nurbsub-knots " : "comment nurbsub-knots+ ");
      out.text(std::string_view(*knots).substr(at, kChunk));
      out.ch('\n');
    }
  }
  // Sharp features: the rules as comments, corner sharpness as a vertex property, the sharp
  // edges as an edge element (vertex1, vertex2, crease).
  if (sharp.f.boundary) {
    out.text("comment nurbsub-boundary ");
    out.text(to_string(*sharp.f.boundary));
    out.ch('\n');
  }
  if (sharp.f.crease_method != CreaseMethod::uniform) {
    out.text("comment nurbsub-crease-method ");
    out.text(to_string(sharp.f.crease_method));
    out.ch('\n');
  }
  if (sharp.f.triangles != TriangleRule::catmark) {
    out.text("comment nurbsub-triangles ");
    out.text(to_string(sharp.f.triangles));
    out.ch('\n');
  }
  // What MeshLab keeps of a PLY file's attributes: per-face quality (the face's parameter area
  // h_u x h_v, or the product of a quad's two adjacent strip intervals) and colour (a map of
  // that area), per-vertex quality (for even grid degrees).
  KnotAreas areas = knot_areas(m);
  if (areas.face.empty()) areas.face = quad_face_areas(m);  // quad knot data: per strip
  const bool face_quality = !areas.face.empty(), vertex_quality = !areas.vertex.empty();
  // Face colours: area_colour between the smallest and largest nonzero areas, as in pictures.
  double lo = std::numeric_limits<double>::infinity(), hi = 0;
  for (double a : areas.face)
    if (a > 0) lo = std::min(lo, a), hi = std::max(hi, a);
  out.text("element vertex ");
  out.integer(static_cast<long long>(m.n_vertices()));
  out.text("\nproperty double x\nproperty double y\nproperty double z\n");
  if (vertex_quality) out.text("property double quality\n");
  if (sharp.any_corner) out.text("property float corner\n");
  out.text("element face ");
  out.integer(static_cast<long long>(m.n_faces()));
  out.text("\nproperty list uchar int vertex_indices\n");
  if (face_quality) out.text("property double quality\nproperty uchar red\nproperty uchar green\nproperty uchar blue\n");
  if (!sharp.edges.empty()) {
    out.text("element edge ");
    out.integer(static_cast<long long>(sharp.edges.size()));
    out.text("\nproperty int vertex1\nproperty int vertex2\nproperty float crease\n");
  }
  out.text("end_header\n");
  for (auto v : m.vertices()) {
    const auto& p = m.point(v);
    if (binary) {
      for (int c = 0; c < 3; ++c) out.little_endian(p[c]);
      if (vertex_quality) out.little_endian(areas.vertex[std::size_t(v.idx())]);
      if (sharp.any_corner) out.little_endian(sharp.f.vertex[std::size_t(v.idx())]);
    } else {
      for (int c = 0; c < 3; ++c) {
        if (c) out.ch(' ');
        out.number(p[c]);
      }
      if (vertex_quality) {
        out.ch(' ');
        out.number(areas.vertex[std::size_t(v.idx())]);
      }
      if (sharp.any_corner) {
        out.ch(' ');
        out.text(shortest_float(sharp.f.vertex[std::size_t(v.idx())]));
      }
      out.ch('\n');
    }
  }
  for (auto face : m.faces()) {
    const std::size_t k = std::size_t(face.idx());
    const std::array<unsigned char, 3> rgb = face_quality ? area_colour(areas.face[k], lo, hi)
                                                          : std::array<unsigned char, 3>{};
    if (binary) {
      out.little_endian(static_cast<unsigned char>(m.valence(face)));
      for (auto v : m.fv_range(face)) out.little_endian(std::int32_t(v.idx()));
      if (face_quality) {
        out.little_endian(areas.face[k]);
        for (unsigned char c : rgb) out.little_endian(c);
      }
    } else {
      out.integer(static_cast<long long>(m.valence(face)));
      for (auto v : m.fv_range(face)) {
        out.ch(' ');
        out.integer(v.idx());
      }
      if (face_quality) {
        out.ch(' ');
        out.number(areas.face[k]);
        for (unsigned char c : rgb) {
          out.ch(' ');
          out.integer(c);
        }
      }
      out.ch('\n');
    }
  }
  for (const SharpOut::Edge& e : sharp.edges) {
    if (binary) {
      out.little_endian(std::int32_t(e.a));
      out.little_endian(std::int32_t(e.b));
      out.little_endian(e.s);
    } else {
      write_edge_text(out, e);
    }
  }
  out.flush();
}

void write_mesh_om(std::FILE* f, const Mesh& m) {
  require_compact(m);
  write_om_chunks(f, m);
}

void write_mesh(std::FILE* f, MeshFormat format, const Mesh& m, const GridTopology* grid) {
  switch (format) {
    case MeshFormat::obj:
      return write_mesh_obj(f, m, grid);
    case MeshFormat::off:
      return write_mesh_off(f, m, grid);
    case MeshFormat::ply:
      return write_mesh_ply(f, m, true, grid);
    case MeshFormat::om:
      return write_mesh_om(f, m);
  }
}

}  // namespace nurbsub
