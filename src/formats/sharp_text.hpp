#pragma once
// Sharp features (nurbsub/mesh/sharp_features.hpp) as the text formats hold them (internal to
// the formats layer): OBJ `t` tag lines as OpenSubdiv's regression shapes write them, the PLY
// edge element and header comments, and the `# nurbsub-boundary clamped` comment for the one
// rule OpenSubdiv's tags cannot say. Parsed into a list first (the vertices may come later in
// the file), applied once the mesh is built, so that every error names the line (or, in binary
// PLY, the element) at fault. docs/formats-mesh.md, "Sharp features".
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "nurbsub/mesh/sharp_features.hpp"

namespace nurbsub {

class OutBuffer;

struct SharpText {
  struct Crease {
    int a, b;       // vertex indices, 0-based
    float s;
    int line;       // 0 in binary files
    long long row;  // the entry of the PLY edge element (binary files' messages); -1 for OBJ
  };
  struct Corner {
    int v;
    float s;
    int line;
  };
  std::vector<Crease> creases;
  std::vector<Corner> corners;
  std::optional<BoundaryRule> boundary;
  std::optional<CreaseMethod> crease_method;
  std::optional<TriangleRule> triangles;
  int boundary_line = 0, crease_method_line = 0, triangles_line = 0;
  // Whether the file said anything of sharp features.
  bool empty() const {
    return creases.empty() && corners.empty() && !boundary && !crease_method && !triangles;
  }
};

// The shortest text that reads back (as a float) as the same float.
std::string shortest_float(float x);
// A float written as shortest_float and read back as the double `x` (as a JSON parser reads it):
// the float whose shortest text is the nearest to `x`, so the round trip is bit-exact; for other
// text, x rounded to float.
float float_from_double_text(double x);
// A sharpness read from a token: from_chars as a float; nullopt if it is not a number. The
// caller refuses what is not finite or negative (check_sharpness_text).
std::optional<float> parse_float_token(std::string_view tok);
// "" if s is a sharpness a file may hold (finite, 0 or more), else why not.
std::string sharpness_problem(float s);

// An OBJ line starting with the keyword `t` (`body` the whole statement): parsed into `out`.
// Throws InputError("name:line: ...") for an unknown tag, counts that disagree with the values,
// a value that is not a number or not a valid sharpness, an unsupported tag (hole, vertexedit,
// edgeedit, faceedit, interpolateboundary 0), a rule given twice. facevaryinginterpolateboundary
// (and the other face-varying tags) are accepted and ignored.
void parse_obj_tag(std::string_view body, int line, const std::string& name, SharpText& out);

// A comment (text after '#', or a PLY "comment" line's text) naming a rule: "nurbsub-boundary
// NAME", "nurbsub-crease-method NAME", "nurbsub-triangles NAME" (the names of to_string).
// Returns false for other comments; throws InputError for a malformed one or a rule given twice.
bool parse_sharp_comment(std::string_view text, int line, const std::string& name, SharpText& out);

// Sets the sharp-feature properties of a mesh built from the file's vertices and faces.
// InputError naming the line (or the PLY edge entry) for a vertex out of range or an edge that
// is not an edge of the mesh.
void apply_sharp_text(Mesh& mesh, const SharpText& text, const std::string& name);

// What a writer writes: the features, checked (InputError naming the edge or vertex whose
// sharpness is not finite: text formats cannot hold it), and the sharp edges as vertex pairs,
// smaller index first, in increasing order (so the text depends on vertices and faces only).
struct SharpOut {
  SharpFeatures f;
  struct Edge {
    int a, b;
    float s;
  };
  std::vector<Edge> edges;              // sharpness not 0
  bool any_corner = false;              // some vertex sharpness not 0
  bool has_rules() const {
    return f.boundary || f.crease_method != CreaseMethod::uniform || f.triangles != TriangleRule::catmark;
  }
  bool empty() const { return edges.empty() && !any_corner && !has_rules(); }
};
SharpOut sharp_out(const Mesh& mesh);

// One sharp edge as text, "a b s\n" (its vertices, then its sharpness as shortest_float): the
// OBJ crease line's tail and an ASCII PLY edge entry.
void write_edge_text(OutBuffer& out, const SharpOut::Edge& e);

// OBJ: the `t` lines (and the clamped comment) for `s`, each `t` line after `prefix` (OFF writes
// them as comments, "# nurbsub-t ...", which its reader takes back).
void write_obj_tags(OutBuffer& out, const SharpOut& s, const char* prefix = "");

}  // namespace nurbsub
