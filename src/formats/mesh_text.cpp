#include "mesh_text.hpp"

#include <algorithm>
#include <charconv>
#include <climits>
#include <cmath>
#include <cstring>
#include <sstream>
#include <set>
#include <stdexcept>
#include <unordered_map>

#include "nurbsub/formats/knot_codec.hpp"
#include "nurbsub/mesh/knot_properties.hpp"
#include "nurbsub/mesh/mesh_build.hpp"
#include "text_scan.hpp"

namespace nurbsub {

using namespace scan;

namespace {

using VH = Mesh::VertexHandle;
using FH = Mesh::FaceHandle;
using HH = Mesh::HalfedgeHandle;

// The JSON of a "# nurbsub-knots {...}" comment line, or nothing for other comments.
bool knot_comment(std::string_view body, std::string_view& json) {
  static constexpr std::string_view tag = "nurbsub-knots";
  std::string_view s = trim(body.substr(1));
  if (s.substr(0, tag.size()) != tag) return false;
  s.remove_prefix(tag.size());
  if (!s.empty() && !is_space(s[0])) return false;
  json = trim(s);
  return true;
}

// Comment and blank lines are skipped; a knot comment is kept in `t`, and (OBJ: `sharp`) a
// comment naming a sharp-feature rule.
bool skip_line(std::string_view line, int number, MeshText& t, const std::string& name,
               std::string_view& body, bool sharp = false) {
  body = trim(line);
  if (body.empty()) return true;
  if (body[0] != '#') {
    if (auto hash = body.find('#'); hash != std::string_view::npos) body = trim(body.substr(0, hash));
    return false;
  }
  std::string_view json;
  if (knot_comment(body, json)) {
    if (!t.knot_json.empty())
      fail(name, number, cat("a second knot comment (the first is on line ", t.knot_line, ")"));
    if (json.empty()) fail(name, number, "malformed knot comment: no JSON after nurbsub-knots");
    t.knot_json = std::string(json);
    t.knot_line = number;
  } else if (sharp) {
    const std::string_view text = trim(body.substr(1));
    if (text.substr(0, 10) == "nurbsub-t ")  // OFF's sharp features: an OBJ `t` line
      parse_obj_tag(text.substr(8), number, name, t.sharp);
    else
      parse_sharp_comment(text, number, name, t.sharp);
  }
  return true;
}

bool is_freeform_keyword(std::string_view kw) {
  static constexpr std::string_view words[] = {"cstype", "deg",  "bmat",  "step", "curv",
                                               "curv2",  "surf", "parm",  "trim", "hole",
                                               "scrv",   "sp",   "end",   "con"};
  return std::find(std::begin(words), std::end(words), kw) != std::end(words);
}

// An OBJ statement that goes on on the next line: its last character (before trailing white space)
// is a backslash. Comments do not continue.
bool ends_with_continuation(std::string_view line) {
  const std::string_view t = trim(line);
  return !t.empty() && t.back() == '\\' && t.front() != '#';
}

// The vertex index of an OBJ face corner that is not a number alone: v/vt, v//vn or v/vt/vn.
// Only v matters, the others must still be numbers.
long long slashed_index(std::string_view tok, const std::string& name, int line) {
  std::string_view rest = tok;
  std::size_t slash = rest.find('/');
  long long index = 0;
  if (!parse_integer(rest.substr(0, slash), index))
    fail(name, line, cat(quoted(tok), " is not a vertex index"));
  for (int part = 0; slash != std::string_view::npos; ++part) {
    rest.remove_prefix(slash + 1);
    slash = rest.find('/');
    long long other = 0;
    std::string_view field = rest.substr(0, slash);
    if (part >= 2 || (!field.empty() && !parse_integer(field, other)))
      fail(name, line, cat(quoted(tok), " is not a vertex index"));
  }
  return index;
}

// OBJ gives no counts, and growing the arrays by doubling copies them into fresh memory each
// time, a large part of parsing a large file. Instead, once the first `kSample`
// vertices (or faces) are in, room is reserved for as many as the rest of the text holds at the
// average length of their lines. An estimate only: beyond it the arrays grow as usual, and room
// that is not used is never touched (it costs address space, not memory). So that it cannot
// cost much address space either, no more is reserved than the rest of the text's size.
constexpr std::size_t kSample = 1000;

// The estimated total: `count` (kSample) elements read, the first line of which ended at text
// offset `first_end`, the last at the current one; each takes `bytes` in the arrays.
std::size_t estimated_total(const Lines& lines, std::size_t first_end, std::size_t count,
                            std::size_t bytes) {
  const std::size_t per_line = (lines.offset() - first_end) / (count - 1);
  return count + lines.remaining() / std::max(per_line, bytes);
}

}  // namespace

MeshText parse_obj(std::string_view text, const std::string& name) {
  MeshText t;
  Lines lines(text);
  std::string_view line, body, tok;
  int largest = -1;  // corner
  std::size_t first_vertex_end = 0, first_face_end = 0;  // text offsets, for estimated_total
  std::string joined;  // a statement continued over several lines by a trailing backslash
  while (lines.next(line)) {
    const int ln = lines.number();  // a continued statement is named by its first line
    if (ends_with_continuation(line)) {
      const std::string_view first = trim(line);
      joined.assign(first.substr(0, first.size() - 1));  // without the backslash
      std::string_view more;
      while (lines.next(more)) {
        joined += ' ';
        if (!ends_with_continuation(more)) {
          joined += more;
          break;
        }
        const std::string_view m = trim(more);
        joined.append(m.substr(0, m.size() - 1));
      }
      line = joined;
    }
    if (skip_line(line, ln, t, name, body, true)) continue;
    Tokens tokens(body);
    tokens.next(tok);
    if (tok == "v") {
      double xyz[3], x;
      Number n;
      int count = 0;
      while (tokens.next_double(tok, x, n)) {
        x = coordinate(tok, n, x, name, ln);
        if (count < 3) xyz[count] = x;
        ++count;  // a 4th value (rational weight) or colours are read and ignored
      }
      if (count < 3) fail(name, ln, cat("a vertex needs 3 coordinates, this one has ", count));
      add_vertex(t, xyz, ln, name);
      if (t.vertex_count() == 1)
        first_vertex_end = lines.offset();
      else if (std::size_t(t.vertex_count()) == kSample)
        t.points.reserve(estimated_total(lines, first_vertex_end, kSample, sizeof(Mesh::Point)));
    } else if (tok == "f" || tok == "fo") {
      const long long so_far = t.vertex_count();
      long long index = 0;
      bool plain;  // a number alone
      while (tokens.next_integer(tok, index, plain)) {
        if (!plain) index = slashed_index(tok, name, ln);
        if (index == 0) fail(name, ln, "vertex index 0: OBJ indices start at 1");
        const long long zero_based = index > 0 ? index - 1 : so_far + index;
        if (zero_based < 0)
          fail(name, ln, cat("relative vertex index ", index, " points before the first vertex (",
                             so_far, " vertices so far)"));
        if (zero_based >= INT_MAX) fail(name, ln, cat("vertex index ", index, " is out of range"));
        t.corners.push_back(int(zero_based));
        largest = std::max(largest, int(zero_based));
      }
      end_face(t, ln, name);
      if (t.face_count() == 1) {
        first_face_end = lines.offset();
      } else if (std::size_t(t.face_count()) == kSample) {
        const std::size_t corners_per_face = t.corners.size() / kSample + 1;  // (rounded up)
        const std::size_t faces = estimated_total(lines, first_face_end, kSample,
                                                  sizeof(Index) + corners_per_face * sizeof(int));
        t.face_starts.reserve(faces + 1);
        t.corners.reserve(faces * corners_per_face);
      }
    } else if (tok == "t") {
      parse_obj_tag(body, ln, name, t.sharp);
    } else if (is_freeform_keyword(tok)) {
      fail(name, ln, cat("free-form geometry (", quoted(tok),
                         ") is not a polygonal mesh; read it as a free-form model"));
    }
    // Everything else (vt, vn, vp, g, o, s, usemtl, mtllib, l, p, unknown keywords) does not
    // concern the mesh, as for other OBJ readers.
  }
  // Positive indices may refer to vertices defined later in the file; the face to name is the
  // first with one beyond the last vertex.
  if (largest < t.vertex_count()) return t;
  for (Index f = 0; f < t.face_count(); ++f)
    for (Index c = t.face_starts[std::size_t(f)]; c < t.face_starts[std::size_t(f + 1)]; ++c)
      if (t.corners[std::size_t(c)] >= t.vertex_count())
        fail(name, t.face_lines[std::size_t(f)],
             cat("vertex index ", t.corners[std::size_t(c)] + 1, " is out of range: the file has ",
                 t.vertex_count(), " vertices"));
  return t;
}

MeshText parse_off(std::string_view text, const std::string& name) {
  MeshText t;
  Lines lines(text);
  std::string_view line, body, tok;
  auto next_content = [&]() {
    while (lines.next(line))
      if (!skip_line(line, lines.number(), t, name, body, true)) return true;
    return false;
  };
  if (!next_content()) fail(name, std::max(lines.number(), 1), "empty file: no OFF header");
  Tokens header(body);
  header.next(tok);
  std::string_view counts_line = body;
  int counts_number = lines.number();
  long long probe = 0;
  if (tok.size() >= 3 && tok.substr(tok.size() - 3) == "OFF") {
    // Prefixes: C (colours), N (normals), ST (texture coordinates) add values per vertex.
    const std::string_view prefix = tok.substr(0, tok.size() - 3);
    if (prefix.find_first_not_of("STCN") != std::string_view::npos)
      fail(name, lines.number(), cat("unsupported OFF variant ", quoted(tok),
                                     " (only 3D vertices: OFF, COFF, NOFF, STOFF and the like)"));
    std::string_view after;
    Tokens probe_counts(header);
    if (probe_counts.next(after)) {
      counts_line = body.substr(std::size_t(after.data() - body.data()));  // counts on the header line
    } else {
      if (!next_content()) fail(name, lines.number(), "the file ends before the counts line");
      counts_line = body;
      counts_number = lines.number();
    }
  } else if (!parse_integer(tok, probe)) {
    fail(name, lines.number(), cat("not an OFF file: starts with ", quoted(tok), ", not OFF"));
  }
  // Counts: vertices, faces, edges (the last is ignored and may be missing).
  unsigned long long counts[3] = {0, 0, 0};
  {
    Tokens ct(counts_line);
    int k = 0;
    while (ct.next(tok)) {
      const char* e = tok.data() + tok.size();
      auto r = std::from_chars(tok.data(), e, counts[std::min(k, 2)]);
      if (k >= 3 || r.ec != std::errc() || r.ptr != e)
        fail(name, counts_number,
             cat("bad counts line: expected 'vertices faces edges', got ", quoted(counts_line)));
      ++k;
    }
    if (k < 2)
      fail(name, counts_number,
           cat("bad counts line: expected 'vertices faces edges', got ", quoted(counts_line)));
  }
  const unsigned long long nv = counts[0], nf = counts[1];
  // Every vertex line takes at least 6 bytes ("0 0 0\n"), every face line 8 ("3 0 1 2\n"):
  // refuse absurd counts before allocating anything for them.
  const unsigned long long room = lines.remaining() + 1;
  if (nv > room / 6 || nf > room / 8 || nv * 6 + nf * 8 > room || nv > unsigned(INT_MAX))
    fail(name, counts_number,
         cat("the header declares ", nv, " vertices and ", nf, " faces, more than the remaining ",
             lines.remaining(), " bytes of the file can hold"));
  t.points.reserve(std::size_t(nv));
  t.face_starts.reserve(std::size_t(nf + 1));
  t.corners.reserve(std::size_t(4 * nf));
  for (unsigned long long i = 0; i < nv; ++i) {
    if (!next_content())
      fail(name, lines.number(), cat("the file ends after ", i, " of the ", nv, " vertices"));
    Tokens tokens(body);
    double xyz[3], x;
    Number n;
    int count = 0;
    while (tokens.next_double(tok, x, n)) {
      x = coordinate(tok, n, x, name, lines.number());
      if (count < 3) xyz[count] = x;
      ++count;  // colours, normals or texture coordinates of the variants are ignored
    }
    if (count < 3)
      fail(name, lines.number(), cat("a vertex needs 3 coordinates, this one has ", count));
    add_vertex(t, xyz, lines.number(), name);
  }
  for (unsigned long long f = 0; f < nf; ++f) {
    if (!next_content())
      fail(name, lines.number(), cat("the file ends after ", f, " of the ", nf, " faces"));
    const int ln = lines.number();
    Tokens tokens(body);
    long long k = 0;
    bool ok = false;
    tokens.next_integer(tok, k, ok);
    if (!ok || k < 0) fail(name, ln, cat(quoted(tok), " is not a vertex count"));
    for (long long c = 0; c < k; ++c) {
      long long index = 0;
      if (!tokens.next_integer(tok, index, ok))
        fail(name, ln, cat("the face has ", c, " of the ", k, " vertex indices it declares"));
      if (!ok) fail(name, ln, cat(quoted(tok), " is not a vertex index"));
      if (index < 0 || (unsigned long long)index >= nv)
        fail(name, ln, cat("vertex index ", index, " is out of range: the file has ", nv,
                           " vertices (indices from 0)"));
      t.corners.push_back(int(index));
    }
    // Colour values may follow (MeshLab writes them); they must still be numbers.
    double ignored = 0;
    Number n;
    while (tokens.next_double(tok, ignored, n))
      if (n != Number::ok)
        fail(name, ln, cat(quoted(tok), " after the face's vertex indices is not a number"));
    end_face(t, ln, name);
  }
  if (next_content())
    fail(name, lines.number(),
         cat("unexpected data after the last of the ", nf, " faces the header declares: ",
             quoted(body)));
  return t;
}

MeshElementError locate(const MeshElementError& e, const std::string& name, const MeshText& t) {
  const auto& lines = e.element == MeshElementError::Element::vertex ? t.vertex_lines : t.face_lines;
  std::ostringstream where;
  where << name;
  if (e.index >= 0 && std::size_t(e.index) < lines.size() && lines[std::size_t(e.index)] > 0)
    where << ':' << lines[std::size_t(e.index)];
  where << ": " << e.what();
  return MeshElementError(e.element, e.index, where.str());
}

namespace {

// " (line N)" for a face of a text file.
std::string line_note(const MeshText& t, FH f) {
  const int line = t.face_lines[std::size_t(f.idx())];
  return line > 0 ? cat(" (line ", line, ")") : std::string();
}

// An existing face on exactly the same vertices, if any (faces around the first vertex only).
// `want` and `have` are scratch space, kept by the caller to spare allocations.
FH find_duplicate(const Mesh& m, const std::vector<VH>& face, std::vector<int>& want,
                  std::vector<int>& have) {
  want.clear();
  for (VH v : face) want.push_back(v.idx());
  std::sort(want.begin(), want.end());
  for (FH g : m.vf_range(face[0])) {
    if (m.valence(g) != face.size()) continue;
    have.clear();
    for (VH v : m.fv_range(g)) have.push_back(v.idx());
    std::sort(have.begin(), have.end());
    if (have == want) return g;
  }
  return FH();
}

// An edge of three or more faces, named at the line of its third face. Run before any face
// is added: of three faces on an edge two run the same way along it, and face by face the
// second of those would look like an orientation fault.
void check_edge_faces(const MeshText& t, const std::string& name) {
  std::unordered_map<std::uint64_t, std::vector<Index>> faces_of;
  std::set<std::vector<int>> seen;  // faces by their vertices: a duplicate is named face by face
  std::vector<int> corners;
  for (Index f = 0; f < t.face_count(); ++f) {
    const Index b = t.face_starts[std::size_t(f)], e = t.face_starts[std::size_t(f + 1)];
    corners.assign(t.corners.begin() + b, t.corners.begin() + e);
    std::sort(corners.begin(), corners.end());
    if (!seen.insert(corners).second) continue;
    for (Index c = b; c < e; ++c) {
      const int u = t.corners[std::size_t(c)], w = t.corners[std::size_t(c + 1 < e ? c + 1 : b)];
      if (u == w) continue;  // (a repeated vertex, named face by face)
      const int lo = std::min(u, w), hi = std::max(u, w);
      std::vector<Index>& fs = faces_of[std::uint64_t(std::uint32_t(lo)) << 32 | std::uint32_t(hi)];
      if (!fs.empty() && fs.back() == f) continue;
      fs.push_back(f);
      if (fs.size() == 3)
        fail(name, t.face_lines[std::size_t(f)],
             cat("face ", f, ": the edge between vertices ", lo, " and ", hi,
                 " has 3 faces (non-manifold edge): faces ", fs[0], line_note(t, FH(int(fs[0]))),
                 ", ", fs[1], line_note(t, FH(int(fs[1]))), " and ", f));
    }
  }
}

}  // namespace

Mesh build_plain_mesh(MeshText& t, const std::string& name) {
  Mesh m;  // the only mesh returned, so that it is never copied (OpenMesh meshes do not move)
  if (t.points.size() != std::size_t(t.vertex_count()))  // (built once already?)
    throw std::logic_error("build_plain_mesh: the soup's points and vertex lines disagree");
  if (t.face_starts.size() == std::size_t(t.face_count()) + 1 &&
      build_manifold_mesh(t.points, t.face_starts, t.corners, m))
    return m;
  // Anything else (m is still empty) face by face, which finds the fault or accepts what
  // add_face accepts beyond (such as a vertex where two fans meet).
  check_edge_faces(t, name);
  m.reserve(std::size_t(t.vertex_count()), std::size_t(2 * t.corners.size() / 3 + 4),
            std::size_t(t.face_count()));
  for (const Mesh::Point& p : t.points) m.add_vertex(p);
  t.points = {};  // as the direct build leaves it
  std::vector<VH> face;
  std::vector<int> want, have;
  const QuietOpenMeshErrors quiet;
  for (Index f = 0; f < t.face_count(); ++f) {
    const int ln = t.face_lines[std::size_t(f)];
    face.clear();
    for (Index c = t.face_starts[std::size_t(f)]; c < t.face_starts[std::size_t(f + 1)]; ++c)
      face.push_back(m.vertex_handle(unsigned(t.corners[std::size_t(c)])));
    const std::size_t k = face.size();
    for (std::size_t a = 0; a < k; ++a)
      for (std::size_t b = a + 1; b < k; ++b)
        if (face[a] == face[b])
          fail(name, ln, cat("face ", f, " uses vertex ", face[a].idx(), " twice"));
    if (FH d = find_duplicate(m, face, want, have); d.is_valid())
      fail(name, ln, cat("face ", f, " duplicates face ", d.idx(), line_note(t, d)));
    // Say which element is at fault where OpenMesh's add_face would just fail.
    for (std::size_t a = 0; a < k; ++a) {
      VH from = face[a], to = face[(a + 1) % k];
      HH h = m.find_halfedge(from, to);
      if (h.is_valid() && !m.is_boundary(h)) {
        FH other = m.face_handle(h);
        if (!m.is_boundary(m.opposite_halfedge_handle(h)))
          fail(name, ln, cat("face ", f, ": edge ", from.idx(), "-", to.idx(),
                             " already has two faces (non-manifold edge)"));
        fail(name, ln, cat("face ", f, " runs along edge ", from.idx(), "-", to.idx(),
                           " the same way as face ", other.idx(), line_note(t, other),
                           ": their orientations disagree"));
      }
    }
    for (VH v : face)
      if (!m.is_isolated(v) && !m.is_boundary(v))
        fail(name, ln, cat("face ", f, ": vertex ", v.idx(),
                           " is already surrounded by faces (non-manifold vertex)"));
    if (!m.add_face(face).is_valid())
      fail(name, ln, cat("face ", f, " cannot be added: it would make a non-manifold vertex"));
  }
  return m;
}

Mesh build_mesh(MeshText& t, const std::string& name, GridTopology* grid) {
  Mesh m = build_plain_mesh(t, name);
  if (!t.knot_json.empty()) {
    try {
      decode_knot_comment(m, t.knot_json, LinkCheck::trusted, grid);  // just built
    } catch (const MeshElementError& e) {
      throw locate(e, name, t);
    } catch (const InputError& e) {
      fail(name, t.knot_line, e.what());
    }
  }
  apply_sharp_text(m, t.sharp, name);
  return m;
}

}  // namespace nurbsub
