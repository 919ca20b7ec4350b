#pragma once
// OBJ, OFF and PLY, parsed into a polygon soup first (so that every later error can name the
// line that defines the element at fault), then built into a mesh.
#include <algorithm>
#include <string>
#include <string_view>
#include <vector>

#include "nurbsub/mesh/grid_mesh.hpp"
#include "sharp_text.hpp"

namespace nurbsub {

// The lines (from 1; 0 for none, in binary files) defining a file's vertices or faces, in
// order. Kept as runs of consecutive lines: a mesh file defines its elements one a line, so a
// handful of runs stand for millions of lines (where a table of them all took fresh memory and
// time while a large file was read, for the rare message). Element k's line is looked up by
// binary search.
class LineTable {
 public:
  void push_back(int line) {
    if (!runs_.empty()) {
      const Run& last = runs_.back();
      if (line == (last.line == 0 ? 0 : last.line + int(size_ - last.first))) {
        ++size_;
        return;
      }
    }
    runs_.push_back({size_++, line});
  }
  int operator[](std::size_t k) const {
    auto run = std::upper_bound(runs_.begin(), runs_.end(), k,
                                [](std::size_t i, const Run& r) { return i < r.first; });
    --run;  // the last run starting at or before k (the first starts at 0)
    return run->line == 0 ? 0 : run->line + int(k - run->first);
  }
  std::size_t size() const { return size_; }

 private:
  struct Run {
    std::size_t first;  // element
    int line;           // of that element; the next ones follow on the next lines
  };
  std::vector<Run> runs_;
  std::size_t size_ = 0;
};

struct MeshText {
  std::vector<Mesh::Point> points;   // per vertex, in file order
  std::vector<Index> face_starts{0};  // face f uses corners[face_starts[f] .. face_starts[f + 1])
  std::vector<int> corners;          // vertex indices counted from 0
  LineTable vertex_lines, face_lines;  // line defining each vertex and face
  std::string knot_json;             // the "# nurbsub-knots" comment's JSON, empty if none
  int knot_line = 0;
  SharpText sharp;                   // OBJ `t` lines, PLY edge element and comments

  Index vertex_count() const { return Index(vertex_lines.size()); }
  Index face_count() const { return Index(face_lines.size()); }
};

// Parsers. `name` (the file's path) starts every message: "name:line: what". They accept CRLF
// line endings, a UTF-8 byte order mark, comments and blank lines; OBJ also `vt`/`vn`, `f a/b/c`
// indices, negative (relative) indices and grouping/material lines, which are ignored, and the
// sharp features of OpenSubdiv's `t` tag lines and a "# nurbsub-boundary NAME" comment
// (sharp_text.hpp).
// Throws InputError for non-numeric or non-finite numbers, indices out of range, faces with
// fewer than 3 vertices, a second knot comment, and (OFF) a missing or absurd header, a
// truncated file or data after the last face.
MeshText parse_obj(std::string_view text, const std::string& name);
MeshText parse_off(std::string_view text, const std::string& name);
// PLY, ASCII or binary (either byte order): x, y, z of element "vertex" (any scalar type),
// list "vertex_indices" (or "vertex_index") of element "face"; other elements and properties
// are skipped, a "comment nurbsub-knots {JSON}" header line is the knot comment; sharp features
// from an element "edge" with vertex1, vertex2 and crease, a vertex property "corner" and
// "comment nurbsub-boundary NAME" (and -crease-method, -triangles) lines. Errors name
// the line (ASCII) or the element (binary); counts are checked against the file's size.
MeshText parse_ply(std::string_view bytes, const std::string& name);

// The mesh of a soup (vertex and face handles in file order), with knot properties from the
// knot comment if there is one. The points are moved into the mesh, not copied (a copy is a
// good part of building a large mesh): `text.points` is left empty, the rest of `text` stays
// (for messages that name lines). Throws InputError ("name:line: ...") for a face that repeats
// a vertex, duplicates another face, or cannot be added because it would make an edge or vertex
// non-manifold or its orientation disagrees with a neighbour's; errors from the knot comment
// name the comment's line or the element's; then the sharp features, errors naming their line.
// `grid`, if given, receives the grid recovered for
// a grid knot comment (as decode_knot_comment's).
Mesh build_mesh(MeshText& text, const std::string& name, GridTopology* grid = nullptr);

// The same without looking at the knot comment: no knot properties.
Mesh build_plain_mesh(MeshText& text, const std::string& name);

// The same error with "name:line: " in front, the line being the one defining the element
// ("name: " alone where the element has no line).
MeshElementError locate(const MeshElementError& e, const std::string& name, const MeshText& text);

}  // namespace nurbsub
