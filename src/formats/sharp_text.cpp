#include "sharp_text.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>

#include "nurbsub/mesh/grid_mesh.hpp"
#include "out_buffer.hpp"
#include "text_scan.hpp"

namespace nurbsub {

using namespace scan;

std::string shortest_float(float x) {
  char buf[32];
  return std::string(buf, std::to_chars(buf, buf + sizeof buf, x).ptr);
}

float float_from_double_text(double x) {
  const float near = static_cast<float>(x);
  if (!std::isfinite(near)) return near;
  for (float c : {near, std::nextafter(near, -INFINITY), std::nextafter(near, INFINITY)}) {
    const std::string s = shortest_float(c);
    double back = 0;
    std::from_chars(s.data(), s.data() + s.size(), back);
    if (back == x) return c;
  }
  return near;
}

std::optional<float> parse_float_token(std::string_view tok) {
  const char* b = tok.data();
  const char* e = b + tok.size();
  if (b != e && *b == '+') ++b;
  float x = 0;
  const auto r = std::from_chars(b, e, x);
  if (b == e || r.ptr != e || r.ec != std::errc()) return std::nullopt;  // (out of range too)
  return x;
}

std::string sharpness_problem(float s) {
  if (std::isnan(s)) return "sharpness nan is not a number";
  if (std::isinf(s))
    return "sharpness " + shortest_float(s) +
           " is not finite (10 or more is infinitely sharp)";
  if (s < 0) return "sharpness " + shortest_float(s) + " is negative (0 is smooth)";
  return "";
}

namespace {

// The values of a tag line, as its counts "nint/nfloat/nstring" declare them.
struct TagValues {
  std::vector<long long> ints;
  std::vector<float> floats;
  std::vector<std::string_view> strings;
};

bool count_part(std::string_view s, long long& n) { return parse_integer(s, n) && n >= 0 && n < (1 << 30); }

TagValues tag_values(Tokens& tokens, std::string_view tag, int line, const std::string& name) {
  std::string_view counts;
  if (!tokens.next(counts))
    fail(name, line, cat("t ", tag, ": no counts (expected nint/nfloat/nstring, e.g. 2/1/0)"));
  const std::size_t s1 = counts.find('/');
  const std::size_t s2 = s1 == std::string_view::npos ? s1 : counts.find('/', s1 + 1);
  long long n[3] = {0, 0, 0};
  if (s2 == std::string_view::npos || !count_part(counts.substr(0, s1), n[0]) ||
      !count_part(counts.substr(s1 + 1, s2 - s1 - 1), n[1]) || !count_part(counts.substr(s2 + 1), n[2]))
    fail(name, line, cat("t ", tag, ": ", quoted(counts),
                         " is not the counts nint/nfloat/nstring (e.g. 2/1/0)"));
  TagValues v;
  std::string_view tok;
  for (long long k = 0; k < n[0]; ++k) {
    long long x = 0;
    if (!tokens.next(tok))
      fail(name, line, cat("t ", tag, ": the counts declare ", n[0], " integers, the line has ", k));
    if (!parse_integer(tok, x)) fail(name, line, cat("t ", tag, ": ", quoted(tok), " is not an integer"));
    v.ints.push_back(x);
  }
  for (long long k = 0; k < n[1]; ++k) {
    if (!tokens.next(tok))
      fail(name, line, cat("t ", tag, ": the counts declare ", n[1], " numbers after the ", n[0],
                           " integers, the line has ", k));
    const std::optional<float> x = parse_float_token(tok);
    if (!x) fail(name, line, cat("t ", tag, ": ", quoted(tok), " is not a number (in range for a float)"));
    v.floats.push_back(*x);
  }
  for (long long k = 0; k < n[2]; ++k) {
    if (!tokens.next(tok))
      fail(name, line, cat("t ", tag, ": the counts declare ", n[2], " strings, the line has ", k));
    v.strings.push_back(tok);
  }
  if (tokens.next(tok))
    fail(name, line, cat("t ", tag, ": more values than the counts ", counts, " declare: ", quoted(tok)));
  return v;
}

void expect_counts(const TagValues& v, std::string_view tag, std::size_t ints, std::size_t floats,
                   std::size_t strings, std::string_view what, int line, const std::string& name) {
  if (v.ints.size() != ints || v.floats.size() != floats || v.strings.size() != strings)
    fail(name, line, cat("t ", tag, ": expected ", ints, "/", floats, "/", strings, " (", what, "), got ",
                         v.ints.size(), "/", v.floats.size(), "/", v.strings.size()));
}

int vertex_index(long long x, std::string_view tag, int line, const std::string& name) {
  if (x < 0 || x > INT32_MAX)
    fail(name, line, cat("t ", tag, ": vertex ", x, " is out of range (vertex indices count from 0)"));
  return int(x);
}

float sharpness(float s, std::string_view tag, int line, const std::string& name) {
  if (const std::string p = sharpness_problem(s); !p.empty()) fail(name, line, cat("t ", tag, ": ", p));
  return s;
}

// A rule set once.
template <class T>
void set_once(std::optional<T>& slot, int& slot_line, T value, std::string_view what, int line,
              const std::string& name) {
  if (slot) fail(name, line, cat("the ", what, " is given twice (first on line ", slot_line, ")"));
  slot = value;
  slot_line = line;
}

}  // namespace

void parse_obj_tag(std::string_view body, int line, const std::string& name, SharpText& out) {
  Tokens tokens(body);
  std::string_view tok, tag;
  tokens.next(tok);  // "t"
  if (!tokens.next(tag)) fail(name, line, "a t line without a tag name");
  if (tag == "hole")
    fail(name, line, "t hole: holes are not supported (faces cannot be marked as holes)");
  if (tag == "vertexedit" || tag == "edgeedit" || tag == "faceedit")
    fail(name, line, cat("t ", tag, ": hierarchical edits are not supported"));
  const bool known = tag == "crease" || tag == "corner" || tag == "interpolateboundary" ||
                     tag == "creasemethod" || tag == "smoothtriangles" ||
                     tag == "facevaryinginterpolateboundary" || tag == "facevaryingpropagatecorners";
  if (!known)
    fail(name, line, cat("unknown tag ", quoted(tag), " (known: crease, corner, interpolateboundary, "
                         "creasemethod, smoothtriangles, facevaryinginterpolateboundary)"));
  const TagValues v = tag_values(tokens, tag, line, name);
  if (tag == "crease") {
    const std::size_t pairs = v.ints.size() / 2;
    if (v.ints.empty() || v.ints.size() % 2 != 0 || v.strings.size() != 0 ||
        (v.floats.size() != 1 && v.floats.size() != pairs))
      fail(name, line, cat("t crease: expected vertex pairs and one sharpness for all or one per pair "
                           "(2k/1/0 or 2k/k/0), got ", v.ints.size(), "/", v.floats.size(), "/",
                           v.strings.size()));
    for (std::size_t p = 0; p < pairs; ++p) {
      const int a = vertex_index(v.ints[2 * p], tag, line, name);
      const int b = vertex_index(v.ints[2 * p + 1], tag, line, name);
      const float s = sharpness(v.floats[v.floats.size() == 1 ? 0 : p], tag, line, name);
      out.creases.push_back({a, b, s, line, -1});
    }
  } else if (tag == "corner") {
    if (v.ints.empty() || v.strings.size() != 0 || (v.floats.size() != 1 && v.floats.size() != v.ints.size()))
      fail(name, line, cat("t corner: expected vertices and one sharpness for all or one per vertex "
                           "(n/1/0 or n/n/0), got ", v.ints.size(), "/", v.floats.size(), "/",
                           v.strings.size()));
    for (std::size_t k = 0; k < v.ints.size(); ++k) {
      const int vx = vertex_index(v.ints[k], tag, line, name);
      out.corners.push_back({vx, sharpness(v.floats[v.floats.size() == 1 ? 0 : k], tag, line, name), line});
    }
  } else if (tag == "interpolateboundary") {
    expect_counts(v, tag, 1, 0, 0, "one integer", line, name);
    BoundaryRule r;
    switch (v.ints[0]) {
      case 0:
        fail(name, line, "t interpolateboundary 0 (OpenSubdiv's \"none\": the faces at the boundary "
                         "become holes): holes are not supported");
      case 1:
        r = BoundaryRule::edge_and_corner;
        break;
      case 2:
        r = BoundaryRule::edge_only;
        break;
      default:
        fail(name, line, cat("t interpolateboundary: ", v.ints[0],
                             " is not a boundary rule (1: edge and corner, 2: edge only)"));
    }
    set_once(out.boundary, out.boundary_line, r, "boundary rule", line, name);
  } else if (tag == "creasemethod") {
    expect_counts(v, tag, 0, 0, 1, "one string", line, name);
    const std::string_view s = v.strings[0];
    if (s != "normal" && s != "chaikin")
      fail(name, line, cat("t creasemethod: ", quoted(s), " is not a crease method (normal or chaikin)"));
    set_once(out.crease_method, out.crease_method_line,
             s == "chaikin" ? CreaseMethod::chaikin : CreaseMethod::uniform, "crease method", line, name);
  } else if (tag == "smoothtriangles") {
    expect_counts(v, tag, 0, 0, 1, "one string", line, name);
    const std::string_view s = v.strings[0];
    if (s != "catmark" && s != "smooth")
      fail(name, line, cat("t smoothtriangles: ", quoted(s), " is not a triangle rule (catmark or smooth)"));
    set_once(out.triangles, out.triangles_line,
             s == "smooth" ? TriangleRule::smooth : TriangleRule::catmark, "triangle rule", line, name);
  }
  // facevaryinginterpolateboundary, facevaryingpropagatecorners: face-varying data is not read.
}

bool parse_sharp_comment(std::string_view text, int line, const std::string& name, SharpText& out) {
  static constexpr std::string_view keys[] = {"nurbsub-boundary", "nurbsub-crease-method",
                                              "nurbsub-triangles"};
  Tokens tokens(text);
  std::string_view key, value, extra;
  if (!tokens.next(key) || std::find(std::begin(keys), std::end(keys), key) == std::end(keys))
    return false;
  if (!tokens.next(value) || tokens.next(extra))
    fail(name, line, cat("malformed ", key, " comment: expected one name after ", key));
  const std::string v(value);
  if (key == keys[0]) {
    const std::optional<BoundaryRule> r = boundary_rule_from_string(v);
    if (!r)
      fail(name, line, cat(key, ": ", quoted(value),
                           " is not a boundary rule (clamped, edge-only or edge-and-corner)"));
    set_once(out.boundary, out.boundary_line, *r, "boundary rule", line, name);
  } else if (key == keys[1]) {
    const std::optional<CreaseMethod> m = crease_method_from_string(v);
    if (!m) fail(name, line, cat(key, ": ", quoted(value), " is not a crease method (uniform or chaikin)"));
    set_once(out.crease_method, out.crease_method_line, *m, "crease method", line, name);
  } else {
    const std::optional<TriangleRule> r = triangle_rule_from_string(v);
    if (!r) fail(name, line, cat(key, ": ", quoted(value), " is not a triangle rule (catmark or smooth)"));
    set_once(out.triangles, out.triangles_line, *r, "triangle rule", line, name);
  }
  return true;
}

void apply_sharp_text(Mesh& mesh, const SharpText& text, const std::string& name) {
  if (text.empty()) return;
  SharpFeatures f;
  const long long nv = static_cast<long long>(mesh.n_vertices());
  // "t crease: " on OBJ lines, "edge k: " for an entry of the PLY edge element.
  auto where = [](const SharpText::Crease& c) {
    return c.row < 0 ? std::string("t crease: ") : cat("edge ", c.row, ": ");
  };
  if (!text.creases.empty()) f.edge.assign(mesh.n_edges(), 0.0f);
  for (const SharpText::Crease& c : text.creases) {
    for (int v : {c.a, c.b})
      if (v >= nv)
        fail(name, c.line, cat(where(c), "vertex ", v, " is out of range (the mesh has ", nv,
                               " vertices, numbered from 0)"));
    const auto h = mesh.find_halfedge(Mesh::VertexHandle(c.a), Mesh::VertexHandle(c.b));
    if (!h.is_valid())
      fail(name, c.line, cat(where(c), "edge (", c.a, ", ", c.b, ") is not an edge of the mesh"));
    f.edge[std::size_t(mesh.edge_handle(h).idx())] = c.s;  // a later entry wins, as in OpenSubdiv
  }
  if (!text.corners.empty()) f.vertex.assign(mesh.n_vertices(), 0.0f);
  for (const SharpText::Corner& c : text.corners) {
    if (c.v >= nv)
      fail(name, c.line, cat(c.line > 0 ? "t corner: " : "", "vertex ", c.v,
                             " is out of range (the mesh has ", nv, " vertices, numbered from 0)"));
    f.vertex[std::size_t(c.v)] = c.s;
  }
  f.boundary = text.boundary;
  f.crease_method = text.crease_method.value_or(CreaseMethod::uniform);
  f.triangles = text.triangles.value_or(TriangleRule::catmark);
  write_sharp_features(mesh, f);
}

SharpOut sharp_out(const Mesh& mesh) {
  SharpOut out;
  out.f = read_sharp_features(mesh);
  for (std::size_t e = 0; e < out.f.edge.size(); ++e) {
    const float s = out.f.edge[e];
    if (s == 0) continue;
    const auto h = mesh.halfedge_handle(Mesh::EdgeHandle(int(e)), 0);
    int a = mesh.from_vertex_handle(h).idx(), b = mesh.to_vertex_handle(h).idx();
    if (a > b) std::swap(a, b);
    if (!std::isfinite(s))
      throw InputError(cat("edge (", a, ", ", b, ") has sharpness ", shortest_float(s),
                           ", which only .om files hold (10 or more is infinitely sharp)"));
    out.edges.push_back({a, b, s});
  }
  std::sort(out.edges.begin(), out.edges.end(),
            [](const SharpOut::Edge& x, const SharpOut::Edge& y) { return x.a != y.a ? x.a < y.a : x.b < y.b; });
  for (std::size_t v = 0; v < out.f.vertex.size(); ++v) {
    const float s = out.f.vertex[v];
    if (s == 0) continue;
    if (!std::isfinite(s))
      throw InputError(cat("vertex ", v, " has corner sharpness ", shortest_float(s),
                           ", which only .om files hold (10 or more is infinitely sharp)"));
    out.any_corner = true;
  }
  return out;
}

void write_edge_text(OutBuffer& out, const SharpOut::Edge& e) {
  out.integer(e.a);
  out.ch(' ');
  out.integer(e.b);
  out.ch(' ');
  out.text(shortest_float(e.s));
  out.ch('\n');
}

void write_obj_tags(OutBuffer& out, const SharpOut& s, const char* prefix) {
  // Every `t` line after `prefix` (OFF: "# nurbsub-", a comment its reader takes back).
  auto tag = [&](const char* text) {
    out.text(prefix);
    out.text(text);
  };
  for (const SharpOut::Edge& e : s.edges) {
    tag("t crease 2/1/0 ");
    write_edge_text(out, e);
  }
  for (std::size_t v = 0; v < s.f.vertex.size(); ++v) {
    if (s.f.vertex[v] == 0) continue;
    tag("t corner 1/1/0 ");
    out.integer(static_cast<long long>(v));
    out.ch(' ');
    out.text(shortest_float(s.f.vertex[v]));
    out.ch('\n');
  }
  if (s.f.boundary) {
    switch (*s.f.boundary) {
      case BoundaryRule::edge_and_corner:
        tag("t interpolateboundary 1/0/0 1\n");
        break;
      case BoundaryRule::edge_only:
        tag("t interpolateboundary 1/0/0 2\n");
        break;
      case BoundaryRule::clamped:  // OpenSubdiv has no such rule: a comment its reader skips
        out.text("# nurbsub-boundary clamped\n");
        break;
    }
  }
  if (s.f.crease_method == CreaseMethod::chaikin) tag("t creasemethod 0/0/1 chaikin\n");
  if (s.f.triangles == TriangleRule::smooth) tag("t smoothtriangles 0/0/1 smooth\n");
}

}  // namespace nurbsub
