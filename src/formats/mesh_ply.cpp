// PLY reader (ASCII and binary): own, so that double coordinates read back exactly (OpenMesh's
// PLY reader goes through single precision) and every error names the line or the element.
#include <algorithm>
#include <bit>
#include <cstdint>
#include <utility>

#include "mesh_text.hpp"
#include "text_scan.hpp"

namespace nurbsub {

using namespace scan;

namespace {

enum class Type { i8, u8, i16, u16, i32, u32, f32, f64 };

bool type_named(std::string_view s, Type& t) {
  static constexpr std::pair<std::string_view, Type> names[] = {
      {"char", Type::i8},   {"int8", Type::i8},     {"uchar", Type::u8},   {"uint8", Type::u8},
      {"short", Type::i16}, {"int16", Type::i16},   {"ushort", Type::u16}, {"uint16", Type::u16},
      {"int", Type::i32},   {"int32", Type::i32},   {"uint", Type::u32},   {"uint32", Type::u32},
      {"float", Type::f32}, {"float32", Type::f32}, {"double", Type::f64}, {"float64", Type::f64}};
  for (const auto& [n, type] : names)
    if (n == s) {
      t = type;
      return true;
    }
  return false;
}

std::size_t size_of(Type t) {
  switch (t) {
    case Type::i8:
    case Type::u8:
      return 1;
    case Type::i16:
    case Type::u16:
      return 2;
    case Type::i32:
    case Type::u32:
    case Type::f32:
      return 4;
    case Type::f64:
      return 8;
  }
  return 8;
}

bool integral(Type t) { return t != Type::f32 && t != Type::f64; }

struct Property {
  std::string name;
  Type type = Type::f64;
  bool list = false;
  Type count_type = Type::u8;
};

struct Element {
  std::string name;
  unsigned long long count = 0;
  std::vector<Property> properties;
  int line = 0;
};

// Values of a binary body, each converted to double (exact for every PLY type).
class Binary {
 public:
  Binary(std::string_view data, std::size_t pos, bool swap) : data_(data), pos_(pos), swap_(swap) {}
  bool read(Type t, double& x) {
    const std::size_t n = size_of(t);
    if (data_.size() - pos_ < n) return false;
    unsigned char b[8];
    std::memcpy(b, data_.data() + pos_, n);
    if (swap_) std::reverse(b, b + n);
    pos_ += n;
    switch (t) {
      case Type::i8: x = get<std::int8_t>(b); break;
      case Type::u8: x = get<std::uint8_t>(b); break;
      case Type::i16: x = get<std::int16_t>(b); break;
      case Type::u16: x = get<std::uint16_t>(b); break;
      case Type::i32: x = get<std::int32_t>(b); break;
      case Type::u32: x = get<std::uint32_t>(b); break;
      case Type::f32: x = get<float>(b); break;
      case Type::f64: x = get<double>(b); break;
    }
    return true;
  }
  std::size_t remaining() const { return data_.size() - pos_; }

 private:
  template <class T>
  static double get(const unsigned char* b) {
    T v;
    std::memcpy(&v, b, sizeof v);
    return static_cast<double>(v);
  }
  std::string_view data_;
  std::size_t pos_;
  bool swap_;
};

// The role of each property of the vertex, face and edge elements.
struct Roles {
  int x = -1, y = -1, z = -1;  // property indices in the vertex element
  int corner = -1;             // the vertex element's corner sharpness
  int indices = -1;            // list property index in the face element
  int vertex1 = -1, vertex2 = -1, crease = -1;  // in the edge element (with a crease property)
};

}  // namespace

MeshText parse_ply(std::string_view bytes, const std::string& name) {
  MeshText t;
  Lines lines(bytes);
  std::string_view line, tok;
  if (!lines.next(line) || trim(line) != "ply") fail(name, 1, "not a PLY file: it does not start with 'ply'");
  enum class Encoding { none, ascii, little, big } encoding = Encoding::none;
  std::vector<Element> elements;
  bool ended = false;
  int last_knot_line = -1;  // line of the latest knot comment or continuation
  while (lines.next(line)) {
    const int ln = lines.number();
    Tokens tokens(line);
    if (!tokens.next(tok)) continue;
    if (tok == "end_header") {
      ended = true;
      break;
    }
    if (tok == "comment" || tok == "obj_info") {
      std::string_view rest = trim(line.substr(std::size_t(tok.data() + tok.size() - line.data())));
      static constexpr std::string_view tag = "nurbsub-knots";
      static constexpr std::string_view more = "nurbsub-knots+";
      if (rest.substr(0, more.size()) == more && (rest.size() == more.size() || is_space(rest[more.size()]))) {
        if (t.knot_json.empty() || last_knot_line != ln - 1)
          fail(name, ln, "a knot comment continuation (nurbsub-knots+) without the comment before it");
        t.knot_json += std::string(trim(rest.substr(more.size())));
        last_knot_line = ln;
      } else if (rest.substr(0, tag.size()) == tag && (rest.size() == tag.size() || is_space(rest[tag.size()]))) {
        if (!t.knot_json.empty())
          fail(name, ln, cat("a second knot comment (the first is on line ", t.knot_line, ")"));
        t.knot_json = std::string(trim(rest.substr(tag.size())));
        if (t.knot_json.empty()) fail(name, ln, "malformed knot comment: no JSON after nurbsub-knots");
        t.knot_line = last_knot_line = ln;
      } else {
        parse_sharp_comment(rest, ln, name, t.sharp);
      }
    } else if (tok == "format") {
      std::string_view kind;
      tokens.next(kind);
      encoding = kind == "ascii"                  ? Encoding::ascii
                 : kind == "binary_little_endian" ? Encoding::little
                 : kind == "binary_big_endian"    ? Encoding::big
                                                  : Encoding::none;
      if (encoding == Encoding::none) fail(name, ln, cat("unknown PLY format ", quoted(kind)));
    } else if (tok == "element") {
      Element e;
      std::string_view n, count;
      long long c = -1;
      if (!tokens.next(n) || !tokens.next(count) || !parse_integer(count, c) || c < 0)
        fail(name, ln, cat("bad element line ", quoted(line)));
      e.name = std::string(n);
      e.count = static_cast<unsigned long long>(c);
      e.line = ln;
      elements.push_back(std::move(e));
    } else if (tok == "property") {
      if (elements.empty()) fail(name, ln, "a property before any element");
      Property p;
      std::string_view a, b, c;
      tokens.next(a);
      if (a == "list") {
        p.list = true;
        if (!tokens.next(a) || !tokens.next(b) || !tokens.next(c) || !type_named(a, p.count_type) ||
            !type_named(b, p.type) || !integral(p.count_type))
          fail(name, ln, cat("bad list property ", quoted(line)));
        p.name = std::string(c);
      } else {
        if (!type_named(a, p.type) || !tokens.next(b)) fail(name, ln, cat("bad property ", quoted(line)));
        p.name = std::string(b);
      }
      elements.back().properties.push_back(std::move(p));
    } else {
      fail(name, ln, cat("unknown PLY header line ", quoted(line)));
    }
  }
  if (!ended) fail(name, lines.number(), "the PLY header has no end_header line");
  if (encoding == Encoding::none) fail(name, lines.number(), "the PLY header has no format line");

  // Roles, and counts checked against the bytes left before anything is allocated for them.
  Roles roles;
  const Element* vertices = nullptr;
  const Element* faces = nullptr;
  const Element* edges = nullptr;  // with sharpness: "edge" with a crease property
  unsigned long long room = lines.remaining() + 1, needed = 0;
  for (const Element& e : elements) {
    unsigned long long least = 0;
    for (const Property& p : e.properties)
      least += encoding == Encoding::ascii ? 2 : size_of(p.list ? p.count_type : p.type);
    least = std::max<unsigned long long>(least, 1);
    if (e.count > room / least || needed + e.count * least > room)
      fail(name, e.line, cat("element ", quoted(e.name), " declares ", e.count,
                             " entries, more than the remaining ", lines.remaining(),
                             " bytes of the file can hold"));
    needed += e.count * least;
    if (e.name == "vertex") vertices = &e;
    if (e.name == "face") faces = &e;
    if (e.name == "edge")
      for (const Property& p : e.properties)
        if (p.name == "crease") edges = &e;
  }
  if (!vertices) fail(name, lines.number(), "the PLY file has no vertex element");
  for (int k = 0; k < int(vertices->properties.size()); ++k) {
    const Property& p = vertices->properties[std::size_t(k)];
    int* role = p.name == "x" ? &roles.x : p.name == "y" ? &roles.y : p.name == "z" ? &roles.z : nullptr;
    if (p.name == "corner") role = &roles.corner;
    if (role && !p.list) *role = k;
  }
  if (roles.x < 0 || roles.y < 0 || roles.z < 0)
    fail(name, vertices->line, "the vertex element lacks one of the properties x, y, z");
  if (faces) {
    for (int k = 0; k < int(faces->properties.size()); ++k) {
      const Property& p = faces->properties[std::size_t(k)];
      if (p.list && (p.name == "vertex_indices" || p.name == "vertex_index")) roles.indices = k;
    }
    if (roles.indices < 0)
      fail(name, faces->line, "the face element has no list property vertex_indices");
    if (!integral(faces->properties[std::size_t(roles.indices)].type))
      fail(name, faces->line, "the face element's vertex indices are not of an integer type");
  }
  if (edges) {
    for (int k = 0; k < int(edges->properties.size()); ++k) {
      const Property& p = edges->properties[std::size_t(k)];
      int* role = p.name == "vertex1" ? &roles.vertex1 : p.name == "vertex2" ? &roles.vertex2
                  : p.name == "crease" ? &roles.crease : nullptr;
      if (role && p.list) fail(name, edges->line, cat("the edge element's ", p.name, " is a list, not one value"));
      if (role) *role = k;
    }
    if (roles.vertex1 < 0 || roles.vertex2 < 0)
      fail(name, edges->line, "the edge element has a crease property but lacks vertex1 or vertex2");
    for (int k : {roles.vertex1, roles.vertex2})
      if (!integral(edges->properties[std::size_t(k)].type))
        fail(name, edges->line, "the edge element's vertex1 and vertex2 are not of an integer type");
  }
  if (vertices->count > unsigned(INT_MAX) || (faces && faces->count > unsigned(INT_MAX)))
    fail(name, vertices->line, "too many elements for a mesh");
  t.points.reserve(std::size_t(vertices->count));
  if (faces) t.corners.reserve(std::size_t(4 * faces->count));

  // Entries: vertex coordinates and face indices are kept, other values checked and skipped.
  if (encoding == Encoding::ascii) {
    for (const Element& e : elements) {
      const bool is_vertex = &e == vertices, is_face = &e == faces, is_edge = &e == edges;
      for (unsigned long long k = 0; k < e.count; ++k) {
        std::string_view body;
        do {
          if (!lines.next(line))
            fail(name, lines.number(), cat("the file ends after ", k, " of the ", e.count, " ",
                                           quoted(e.name), " entries"));
          body = trim(line);
        } while (body.empty());
        const int ln = lines.number();
        Tokens tokens(body);
        double xyz[3] = {0, 0, 0};
        long long ends[2] = {0, 0};
        float sharpness = 0;
        for (int p = 0; p < int(e.properties.size()); ++p) {
          const Property& prop = e.properties[std::size_t(p)];
          if (!tokens.next(tok)) fail(name, ln, cat("missing value for property ", quoted(prop.name)));
          if (prop.list) {
            long long n = 0;
            if (!parse_integer(tok, n) || n < 0) fail(name, ln, cat(quoted(tok), " is not a list length"));
            for (long long i = 0; i < n; ++i) {
              if (!tokens.next(tok)) fail(name, ln, cat("the list has ", i, " of its ", n, " values"));
              long long index = 0;
              double ignored = 0;
              if (is_face && p == roles.indices) {
                if (!parse_integer(tok, index)) fail(name, ln, cat(quoted(tok), " is not a vertex index"));
                if (index < 0 || static_cast<unsigned long long>(index) >= vertices->count)
                  fail(name, ln, cat("vertex index ", index, " is out of range: the file has ",
                                     vertices->count, " vertices (indices from 0)"));
                t.corners.push_back(int(index));
              } else if (parse_double(tok, ignored) != Number::ok) {
                fail(name, ln, cat(quoted(tok), " is not a number"));
              }
            }
          } else if (is_vertex && (p == roles.x || p == roles.y || p == roles.z)) {
            xyz[p == roles.x ? 0 : p == roles.y ? 1 : 2] = coordinate(tok, name, ln);
          } else if ((is_vertex && p == roles.corner) || (is_edge && p == roles.crease)) {
            const std::optional<float> x = parse_float_token(tok);
            if (!x) fail(name, ln, cat(quoted(tok), " is not a number (in range for a float)"));
            if (const std::string why = sharpness_problem(*x); !why.empty())
              fail(name, ln, cat(is_vertex ? "corner " : "crease ", why));
            sharpness = *x;
          } else if (is_edge && (p == roles.vertex1 || p == roles.vertex2)) {
            long long& v = ends[p == roles.vertex1 ? 0 : 1];
            if (!parse_integer(tok, v)) fail(name, ln, cat(quoted(tok), " is not a vertex index"));
            if (v < 0 || static_cast<unsigned long long>(v) >= vertices->count)
              fail(name, ln, cat("vertex index ", v, " is out of range: the file has ",
                                 vertices->count, " vertices (indices from 0)"));
          } else {
            double ignored = 0;
            if (parse_double(tok, ignored) != Number::ok) fail(name, ln, cat(quoted(tok), " is not a number"));
          }
        }
        if (tokens.next(tok)) fail(name, ln, cat("more values than the header declares: ", quoted(tok)));
        if (is_vertex) {
          if (sharpness != 0) t.sharp.corners.push_back({int(t.vertex_count()), sharpness, ln});
          add_vertex(t, xyz, ln, name);
        }
        if (is_face) end_face(t, ln, name);
        if (is_edge) t.sharp.creases.push_back({int(ends[0]), int(ends[1]), sharpness, ln, (long long)k});
      }
    }
    while (lines.next(line))
      if (!trim(line).empty())
        fail(name, lines.number(), cat("unexpected data after the last element: ", quoted(line)));
  } else {
    Binary in(bytes, lines.offset(), (encoding == Encoding::big) != (std::endian::native == std::endian::big));
    for (const Element& e : elements) {
      const bool is_vertex = &e == vertices, is_face = &e == faces, is_edge = &e == edges;
      for (unsigned long long k = 0; k < e.count; ++k) {
        auto truncated = [&] {
          fail(name, 0, cat("the file ends inside ", e.name, " ", k, " of ", e.count));
        };
        double xyz[3] = {0, 0, 0}, x = 0;
        double ends[2] = {0, 0};
        float sharpness = 0;
        for (int p = 0; p < int(e.properties.size()); ++p) {
          const Property& prop = e.properties[std::size_t(p)];
          if (!prop.list) {
            if (!in.read(prop.type, x)) truncated();
            if (is_vertex && (p == roles.x || p == roles.y || p == roles.z)) {
              if (!std::isfinite(x)) fail(name, 0, cat("vertex ", k, " has a non-finite coordinate"));
              xyz[p == roles.x ? 0 : p == roles.y ? 1 : 2] = x;
            } else if ((is_vertex && p == roles.corner) || (is_edge && p == roles.crease)) {
              sharpness = static_cast<float>(x);  // exact for a float property
              if (const std::string why = sharpness_problem(sharpness); !why.empty())
                fail(name, 0, cat(e.name, " ", k, ": ", is_vertex ? "corner " : "crease ", why));
            } else if (is_edge && (p == roles.vertex1 || p == roles.vertex2)) {
              if (x < 0 || x >= double(vertices->count))
                fail(name, 0, cat("edge ", k, ": vertex index ", x, " is out of range: the file has ",
                                  vertices->count, " vertices (indices from 0)"));
              ends[p == roles.vertex1 ? 0 : 1] = x;
            }
            continue;
          }
          double n = 0;
          if (!in.read(prop.count_type, n)) truncated();
          if (n < 0) fail(name, 0, cat(e.name, " ", k, " has a negative list length"));
          for (double i = 0; i < n; ++i) {
            if (!in.read(prop.type, x)) truncated();
            if (is_face && p == roles.indices) {
              if (x < 0 || x >= double(vertices->count))
                fail(name, 0, cat("face ", k, ": vertex index ", x, " is out of range: the file has ",
                                  vertices->count, " vertices (indices from 0)"));
              t.corners.push_back(int(x));
            }
          }
        }
        if (is_vertex) {
          if (sharpness != 0) t.sharp.corners.push_back({int(t.vertex_count()), sharpness, 0});
          add_vertex(t, xyz, 0, name);
        }
        if (is_edge) t.sharp.creases.push_back({int(ends[0]), int(ends[1]), sharpness, 0, (long long)k});
        if (is_face) {
          if (Index(t.corners.size()) - t.face_starts.back() < 3)
            fail(name, 0, cat("face ", k, " has fewer than 3 vertices"));
          end_face(t, 0, name);
        }
      }
    }
    if (in.remaining() != 0)
      fail(name, 0, cat(in.remaining(), " bytes after the last element the header declares"));
  }
  return t;
}

}  // namespace nurbsub
