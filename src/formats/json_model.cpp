#include "nurbsub/formats/json_model.hpp"

#include <charconv>
#include <cmath>
#include <nlohmann/json.hpp>
#include <string_view>

#include "nurbsub/formats/atomic_file.hpp"
#include "nurbsub/formats/json_mesh.hpp"
#include "nurbsub/kernel/errors.hpp"
#include "nurbsub/kernel/numbers.hpp"
#include "nurbsub/quad/quad_mesh.hpp"
#include "json_read.hpp"
#include "knot_json.hpp"
#include "sharp_text.hpp"

namespace nurbsub {

namespace {

using json = nlohmann::json;

class Reader : public JsonReader {
 public:
  using JsonReader::JsonReader;

  Model model(const json& doc) const {
    if (!doc.is_object()) fail("", "expected a JSON object at the top level, got " + json_what_is(doc));
    const json& type = require(doc, "", "type");
    if (!type.is_string())
      fail("type", "expected the string \"curve\" or \"surface\", got " + json_what_is(type));
    const std::string t = type.get<std::string>();
    if (t == "curve") return curve(doc);
    if (t == "surface") return surface(doc);
    if (t == "mesh") fail("type", "a mesh, not a curve or surface model (read it with read_json_document)");
    fail("type", "unknown model type \"" + t + "\" (expected \"curve\", \"surface\" or \"mesh\")");
  }

  // The JSON mesh model: points and faces through mesh_from_polygons (which names non-manifold
  // edges, inconsistent orientation, non-orientable surfaces), then the quad knot data.
  std::shared_ptr<Mesh> mesh(const json& doc) const {
    only_keys(doc, "", {"type", "note", "degree", "points", "faces", "intervals", "ratios", "weights",
                        "boundary", "creases", "corners", "crease_method", "triangles"});
    const json& pts = array(require(doc, "", "points"), "points", "points [x, y, z]");
    std::vector<std::array<double, 3>> points;
    points.reserve(pts.size());
    for (std::size_t i = 0; i < pts.size(); ++i) {
      const std::string where = json_element("points", i);
      const json& p = array(pts[i], where, "coordinates");
      if (p.size() != 3) fail(where, "expected 3 coordinates [x, y, z], got " + std::to_string(p.size()));
      points.push_back({number(p[0], json_element(where, 0)), number(p[1], json_element(where, 1)),
                        number(p[2], json_element(where, 2))});
    }
    const json& fs = array(require(doc, "", "faces"), "faces", "faces (lists of vertex indices)");
    std::vector<std::vector<int>> faces;
    faces.reserve(fs.size());
    const int nv = int(std::min<std::size_t>(points.size(), 0x7fffffff));
    for (std::size_t f = 0; f < fs.size(); ++f) {
      const std::string where = json_element("faces", f);
      const json& c = array(fs[f], where, "vertex indices");
      std::vector<int> corners;
      for (std::size_t k = 0; k < c.size(); ++k)
        corners.push_back(integer(c[k], json_element(where, k), 0, nv - 1));
      faces.push_back(std::move(corners));
    }
    if (faces.empty()) fail("faces", "a mesh needs at least one face");
    std::shared_ptr<Mesh> m;
    try {
      m.reset(new Mesh(mesh_from_polygons(points, faces)));  // in place: make_shared would copy
    } catch (const InputError& e) {
      fail("", e.what());
    }
    apply_quad_knots(*m, doc, source_ + ": ");
    sharp_features(*m, doc);
    return m;
  }

 private:
  // The counts of knot data and points agree, then the kernel's own checks (multiplicities,
  // empty domain) with the source and location in front of its message.
  void check_direction(const DirectionRead& r, Index points, const std::string& points_where,
                       const std::string& along) const {
    const Direction& dir = r.dir;
    const Index d = dir.degree;
    const std::string pts = std::to_string(points);
    if (dir.periodic) {
      if (points < 2) fail(points_where, "a periodic direction needs at least 2 points" + along + ", got " + pts);
      if (Index(dir.intervals.size()) != points)
        fail(r.count_key, "expected " + pts + " intervals (one per point" + along + "), got " +
                              std::to_string(dir.intervals.size()));
    } else {
      if (points < d + 1)
        fail(points_where, "degree " + std::to_string(d) + " needs at least " + std::to_string(d + 1) +
                               " points" + along + ", got " + pts);
      const Index knots = points + d + 1;
      const bool as_knots = r.from_knots;
      const Index got = Index(dir.intervals.size()) + (as_knots ? 1 : 0);
      const Index want = as_knots ? knots : knots - 1;
      if (got != want)
        fail(r.count_key, "expected " + std::to_string(want) + (as_knots ? " knots" : " intervals") +
                              " for " + pts + " points" + along + " of degree " + std::to_string(d) +
                              " (points + degree + 1 knots), got " + std::to_string(got));
    }
    validate(dir, source_ + ": " + r.count_key);
  }

  PointArray points(const json& j, const std::string& where) const {
    array(j, where, "points");
    if (j.empty()) fail(where, "no points");
    PointArray p;
    for (std::size_t i = 0; i < j.size(); ++i) {
      const std::string w = json_element(where, i);
      const json& pt = j[i];
      if (!pt.is_array()) fail(w, "expected a point (an array of coordinates), got " + json_what_is(pt));
      if (pt.empty()) fail(w, "a point needs at least one coordinate");
      if (i == 0) p = PointArray(Index(j.size()), int(pt.size()));
      if (Index(pt.size()) != p.dim)
        fail(w, "has " + std::to_string(pt.size()) + " coordinates, but " + json_element(where, 0) +
                    " has " + std::to_string(p.dim));
      for (std::size_t k = 0; k < pt.size(); ++k) p.point(Index(i))[k] = number(pt[k], json_element(w, k));
    }
    return p;
  }

  Grid grid(const json& j, const std::string& where) const {
    array(j, where, "rows of points (points[i][j]: i along u, j along v)");
    if (j.empty()) fail(where, "no points");
    Grid g;
    for (std::size_t i = 0; i < j.size(); ++i) {
      const std::string row_where = json_element(where, i);
      const json& row = j[i];
      array(row, row_where, "points (one row of the grid)");
      if (row.empty()) fail(row_where, "empty row");
      if (i > 0 && Index(row.size()) != g.nv)
        fail(row_where, "row has " + std::to_string(row.size()) + " points, but " +
                            json_element(where, 0) + " has " + std::to_string(g.nv));
      for (std::size_t jj = 0; jj < row.size(); ++jj) {
        const std::string w = json_element(row_where, jj);
        const json& pt = row[jj];
        if (!pt.is_array()) fail(w, "expected a point (an array of coordinates), got " + json_what_is(pt));
        if (pt.empty()) fail(w, "a point needs at least one coordinate");
        if (i == 0 && jj == 0) g = Grid(Index(j.size()), Index(row.size()), int(pt.size()));
        if (Index(pt.size()) != g.dim)
          fail(w, "has " + std::to_string(pt.size()) + " coordinates, but " + where +
                      "[0][0] has " + std::to_string(g.dim));
        for (std::size_t k = 0; k < pt.size(); ++k)
          g.point(Index(i), Index(jj))[k] = number(pt[k], json_element(w, k));
      }
    }
    return g;
  }

  // "boundary", "crease_method", "triangles" (names), "creases" [[i, j, s], ...], "corners"
  // [[v, s], ...]; each optional.
  void sharp_features(Mesh& m, const json& doc) const {
    SharpFeatures f;
    auto rule = [&](const char* key, auto from_string, const char* names) {
      const json* j = optional(doc, key);
      if (!j) return decltype(from_string(std::string()))();
      if (!j->is_string()) fail(key, std::string("expected ") + names + ", got " + json_what_is(*j));
      auto r = from_string(j->get<std::string>());
      if (!r) fail(key, "\"" + j->get<std::string>() + "\" is not one of " + names);
      return r;
    };
    f.boundary = rule("boundary", boundary_rule_from_string, "\"clamped\", \"edge-only\", \"edge-and-corner\"");
    f.crease_method = rule("crease_method", crease_method_from_string, "\"uniform\", \"chaikin\"")
                          .value_or(CreaseMethod::uniform);
    f.triangles = rule("triangles", triangle_rule_from_string, "\"catmark\", \"smooth\"")
                      .value_or(TriangleRule::catmark);
    const int nv = int(m.n_vertices());
    auto sharpness = [&](const json& j, const std::string& where) {
      if (!j.is_number()) fail(where, "expected a sharpness (a number), got " + json_what_is(j));
      const float s = float_from_double_text(j.get<double>());
      if (const std::string why = sharpness_problem(s); !why.empty()) fail(where, why);
      return s;
    };
    if (const json* cs = optional(doc, "creases")) {
      array(*cs, "creases", "creases [i, j, sharpness]");
      f.edge.assign(m.n_edges(), 0.0f);
      for (std::size_t k = 0; k < cs->size(); ++k) {
        const std::string where = json_element("creases", k);
        const json& c = array((*cs)[k], where, "[i, j, sharpness]");
        if (c.size() != 3) fail(where, "expected [i, j, sharpness], got " + std::to_string(c.size()) + " values");
        const int a = integer(c[0], json_element(where, 0), 0, nv - 1);
        const int b = integer(c[1], json_element(where, 1), 0, nv - 1);
        const auto h = m.find_halfedge(Mesh::VertexHandle(a), Mesh::VertexHandle(b));
        if (!h.is_valid())
          fail(where, "edge (" + std::to_string(a) + ", " + std::to_string(b) + ") is not an edge of the mesh");
        f.edge[std::size_t(m.edge_handle(h).idx())] = sharpness(c[2], json_element(where, 2));
      }
    }
    if (const json* cs = optional(doc, "corners")) {
      array(*cs, "corners", "corners [v, sharpness]");
      f.vertex.assign(m.n_vertices(), 0.0f);
      for (std::size_t k = 0; k < cs->size(); ++k) {
        const std::string where = json_element("corners", k);
        const json& c = array((*cs)[k], where, "[v, sharpness]");
        if (c.size() != 2) fail(where, "expected [v, sharpness], got " + std::to_string(c.size()) + " values");
        const int v = integer(c[0], json_element(where, 0), 0, nv - 1);
        f.vertex[std::size_t(v)] = sharpness(c[1], json_element(where, 1));
      }
    }
    write_sharp_features(m, f);
  }

  double weight(const json& j, const std::string& where) const {
    double w = number(j, where);
    if (!(w > 0)) fail(where, "weight " + shortest(w) + " is not positive");
    return w;
  }

  Curve curve(const json& doc) const {
    only_keys(doc, "", {"type", "note", "degree", "periodic", "knots", "intervals", "origin", "points",
                        "weights"});
    Curve c;
    DirectionRead knots = direction(doc, "");
    c.points = points(require(doc, "", "points"), "points");
    check_direction(knots, c.points.count, "points", "");
    c.knots = std::move(knots.dir);
    if (const json* w = optional(doc, "weights")) {
      array(*w, "weights", "numbers");
      if (Index(w->size()) != c.points.count)
        fail("weights", "expected " + std::to_string(c.points.count) + " weights (one per point), got " +
                            std::to_string(w->size()));
      for (std::size_t i = 0; i < w->size(); ++i) c.weights.push_back(weight((*w)[i], json_element("weights", i)));
    }
    validate(c, source_);
    return c;
  }

  Surface surface(const json& doc) const {
    only_keys(doc, "", {"type", "note", "u", "v", "points", "weights"});
    Surface s;
    const json& u = require(doc, "", "u");
    const json& v = require(doc, "", "v");
    if (!u.is_object()) fail("u", "expected an object with the u direction's degree and knots, got " + json_what_is(u));
    if (!v.is_object()) fail("v", "expected an object with the v direction's degree and knots, got " + json_what_is(v));
    DirectionRead du = direction(u, "u"), dv = direction(v, "v");
    s.points = grid(require(doc, "", "points"), "points");
    check_direction(du, s.points.nu, "points", " along u");
    check_direction(dv, s.points.nv, "points[0]", " along v");
    s.u = std::move(du.dir);
    s.v = std::move(dv.dir);
    if (const json* w = optional(doc, "weights")) {
      array(*w, "weights", "rows of weights (weights[i][j] for points[i][j])");
      if (Index(w->size()) != s.points.nu)
        fail("weights", "expected " + std::to_string(s.points.nu) + " rows of weights, got " +
                            std::to_string(w->size()));
      for (std::size_t i = 0; i < w->size(); ++i) {
        const std::string rw = json_element("weights", i);
        const json& row = array((*w)[i], rw, "numbers");
        if (Index(row.size()) != s.points.nv)
          fail(rw, "expected " + std::to_string(s.points.nv) + " weights, got " + std::to_string(row.size()));
        for (std::size_t jj = 0; jj < row.size(); ++jj) s.weights.push_back(weight(row[jj], json_element(rw, jj)));
      }
    }
    validate(s, source_);
    return s;
  }
};

// ---- Locating syntax errors ------------------------------------------------------------------

// A second, SAX pass over text that failed to parse: it follows the path of keys and indices,
// so the error can be reported at e.g. points[1][0] (nlohmann's own exception for a number
// beyond the double range carries no position at all).
class LocatingSax : public nlohmann::json_sax<json> {
 public:
  bool null() override { return scalar(); }
  bool boolean(bool) override { return scalar(); }
  bool number_integer(number_integer_t) override { return scalar(); }
  bool number_unsigned(number_unsigned_t) override { return scalar(); }
  bool number_float(number_float_t, const string_t&) override { return scalar(); }
  bool string(string_t&) override { return scalar(); }
  bool binary(binary_t&) override { return scalar(); }
  bool start_object(std::size_t) override { return open(false); }
  bool key(string_t& k) override {
    frames_.back().key = k;
    return true;
  }
  bool end_object() override { return close(); }
  bool start_array(std::size_t) override { return open(true); }
  bool end_array() override { return close(); }
  bool parse_error(std::size_t position, const std::string&, const nlohmann::detail::exception& ex) override {
    failed_ = true;
    position_ = position;
    id_ = ex.id;
    message_ = ex.what();
    for (std::size_t f = 0; f < frames_.size(); ++f) {
      const Frame& fr = frames_[f];
      // The innermost array has not started the failing element: it is the next one.
      if (fr.array)
        path_ = json_element(path_, std::size_t(f + 1 == frames_.size() ? fr.index + 1 : fr.index));
      else if (!fr.key.empty())
        path_ = json_member(path_, fr.key);
    }
    return false;
  }

  bool failed_ = false;
  std::size_t position_ = 0;
  int id_ = 0;
  std::string message_, path_;

 private:
  struct Frame {
    bool array;
    long long index;  // last element started (arrays)
    std::string key;  // key whose value is being read (objects), empty between members
  };
  void begin_value() {
    if (!frames_.empty() && frames_.back().array) ++frames_.back().index;
  }
  void end_value() {
    if (!frames_.empty() && !frames_.back().array) frames_.back().key.clear();
  }
  bool scalar() {
    begin_value();
    end_value();
    return true;
  }
  bool open(bool array) {
    begin_value();
    frames_.push_back({array, -1, {}});
    return true;
  }
  bool close() {
    frames_.pop_back();
    end_value();
    return true;
  }
  std::vector<Frame> frames_;
};

// nlohmann's messages start with a tag such as "[json.exception.parse_error.101] ".
std::string without_tag(std::string msg) {
  if (msg.rfind("[json.exception.", 0) == 0) {
    auto close = msg.find("] ");
    if (close != std::string::npos) msg = msg.substr(close + 2);
  }
  return msg;
}

InputError located_parse_error(const std::string& text, const std::string& source,
                               const json::exception& original) {
  LocatingSax sax;
  json::sax_parse(text, &sax);
  if (!sax.failed_) return InputError(source + ": invalid JSON: " + without_tag(original.what()));
  // Line and column of the character where parsing stopped, counted from 1.
  const std::size_t end = std::min(sax.position_, text.size());
  std::size_t line = 1, column = 1;
  for (std::size_t i = 0; i < end; ++i) {
    if (text[i] == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  const std::string where = (sax.path_.empty() ? "" : sax.path_ + ": ");
  const std::string at = "line " + std::to_string(line) + ", column " + std::to_string(column);
  std::string msg = without_tag(sax.message_);
  if (sax.id_ == 406)  // number overflow: JSON has no infinity, and 1e999 is no double
    return InputError(source + ": " + where + "the number is too large for a double (" + at + "): " + msg);
  return InputError(source + ": " + where + "invalid JSON (byte " + std::to_string(sax.position_) + "): " + msg);
}

// ---- Writing ----------------------------------------------------------------------------------

class Writer {
 public:
  std::string take() { return std::move(out_); }

  void model(const Model& m) {
    if (const Curve* c = std::get_if<Curve>(&m))
      curve(*c);
    else
      surface(std::get<Surface>(m));
  }

 private:
  void number(double x) {
    char buf[kShortestChars];
    std::string_view s(buf, std::size_t(write_shortest(buf, buf + sizeof buf, x) - buf));
    out_ += s;
    // Keep doubles recognisable as such ("1.0", not "1"); the value is the same either way.
    if (s.find_first_of(".e") == std::string_view::npos) out_ += ".0";
  }
  void numbers(const double* p, std::size_t n) {
    out_ += '[';
    for (std::size_t i = 0; i < n; ++i) {
      if (i) out_ += ", ";
      number(p[i]);
    }
    out_ += ']';
  }
  void numbers(const std::vector<double>& v) { numbers(v.data(), v.size()); }

  // The keys of a direction, separated by `sep` ("\n  " at the top level, " " inline); after
  // other keys unless `first`.
  void direction_keys(const Direction& d, const char* sep, bool first) {
    if (!first) {
      out_ += ',';
      out_ += sep;
    }
    out_ += "\"degree\": " + std::to_string(d.degree);
    if (d.periodic) {
      out_ += ',';
      out_ += sep;
      out_ += "\"periodic\": true,";
    } else {
      out_ += ',';
      out_ += sep;
      out_ += "\"knots\": ";
      numbers(d.knots());
      out_ += ',';
    }
    out_ += sep;
    out_ += "\"intervals\": ";
    numbers(d.intervals);
  }

  void curve(const Curve& c) {
    out_ += "{\n  \"type\": \"curve\"";
    direction_keys(c.knots, "\n  ", false);
    out_ += ",\n  \"points\": [";
    for (Index i = 0; i < c.points.count; ++i) {
      out_ += i ? ",\n    " : "\n    ";
      numbers(c.points.point(i), std::size_t(c.points.dim));
    }
    out_ += "\n  ]";
    if (c.rational()) {
      out_ += ",\n  \"weights\": ";
      numbers(c.weights);
    }
    out_ += "\n}\n";
  }

  void surface(const Surface& s) {
    out_ += "{\n  \"type\": \"surface\",\n  \"u\": {";
    direction_keys(s.u, " ", true);
    out_ += "},\n  \"v\": {";
    direction_keys(s.v, " ", true);
    out_ += "},\n  \"points\": [";
    const Grid& g = s.points;
    for (Index i = 0; i < g.nu; ++i) {
      out_ += i ? ",\n    [" : "\n    [";
      for (Index j = 0; j < g.nv; ++j) {
        out_ += j ? ",\n      " : "\n      ";
        numbers(g.point(i, j), std::size_t(g.dim));
      }
      out_ += "\n    ]";
    }
    out_ += "\n  ]";
    if (s.rational()) {
      out_ += ",\n  \"weights\": [";
      for (Index i = 0; i < g.nu; ++i) {
        out_ += i ? ",\n    " : "\n    ";
        numbers(s.weights.data() + i * g.nv, std::size_t(g.nv));
      }
      out_ += "\n  ]";
    }
    out_ += "\n}\n";
  }

  std::string out_;
};

}  // namespace

namespace {

json parse_located(const std::string& text, const std::string& source_name) {
  try {
    return json::parse(text);
  } catch (const json::exception& e) {
    throw located_parse_error(text, source_name, e);
  }
}

}  // namespace

Model read_json_model(const std::string& text, const std::string& source_name) {
  return Reader(source_name, &text).model(parse_located(text, source_name));
}

JsonDocument read_json_document(const std::string& text, const std::string& source_name) {
  const json doc = parse_located(text, source_name);
  const Reader r(source_name, &text);
  JsonDocument d;
  if (doc.is_object()) {
    auto t = doc.find("type");
    if (t != doc.end() && t->is_string() && t->get<std::string>() == "mesh") {
      d.mesh = r.mesh(doc);
      return d;
    }
  }
  d.model = r.model(doc);
  return d;
}

std::string write_json_mesh(const Mesh& mesh) {
  std::string out = "{\n  \"type\": \"mesh\"";
  if (const std::optional<int> d = stored_degree(mesh)) out += ",\n  \"degree\": " + std::to_string(*d);
  // The knot data first: data that cannot be written stops before anything is.
  std::string knots;
  append_quad_knots(knots, mesh, true, ",\n  ", false);
  const SharpOut sharp = sharp_out(mesh);
  auto number = [&](double x) {
    const std::string s = shortest(x);
    out += s;
    if (s.find_first_of(".en") == std::string::npos) out += ".0";
  };
  out += ",\n  \"points\": [";
  for (auto v : mesh.vertices()) {
    const auto& p = mesh.point(v);
    if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2]))
      throw ValidationError("cannot write JSON: vertex " + std::to_string(v.idx()) + " has a coordinate that is not finite");
    out += v.idx() ? ",\n    [" : "\n    [";
    number(p[0]);
    out += ", ";
    number(p[1]);
    out += ", ";
    number(p[2]);
    out += ']';
  }
  out += "\n  ],\n  \"faces\": [";
  for (auto f : mesh.faces()) {
    out += f.idx() ? ",\n    [" : "\n    [";
    bool first = true;
    for (auto v : mesh.fv_range(f)) {
      if (!first) out += ", ";
      first = false;
      out += std::to_string(v.idx());
    }
    out += ']';
  }
  out += "\n  ]";
  out += knots;
  if (sharp.f.boundary) out += ",\n  \"boundary\": \"" + to_string(*sharp.f.boundary) + '"';
  if (sharp.f.crease_method != CreaseMethod::uniform)
    out += ",\n  \"crease_method\": \"" + to_string(sharp.f.crease_method) + '"';
  if (sharp.f.triangles != TriangleRule::catmark)
    out += ",\n  \"triangles\": \"" + to_string(sharp.f.triangles) + '"';
  if (!sharp.edges.empty()) {
    out += ",\n  \"creases\": [";
    for (std::size_t k = 0; k < sharp.edges.size(); ++k) {
      const SharpOut::Edge& e = sharp.edges[k];
      out += (k ? ",\n    [" : "\n    [") + std::to_string(e.a) + ", " + std::to_string(e.b) + ", " +
             shortest_float(e.s) + ']';
    }
    out += "\n  ]";
  }
  if (sharp.any_corner) {
    out += ",\n  \"corners\": [";
    bool first = true;
    for (std::size_t v = 0; v < sharp.f.vertex.size(); ++v) {
      if (sharp.f.vertex[v] == 0) continue;
      out += (first ? "\n    [" : ",\n    [") + std::to_string(v) + ", " + shortest_float(sharp.f.vertex[v]) + ']';
      first = false;
    }
    out += "\n  ]";
  }
  out += "\n}\n";
  return out;
}

Model load_json_model(const std::string& path) { return read_json_model(read_file(path), path); }

std::string write_json_model(const Model& model) {
  try {
    // Multiplicities are not checked: the `grow` policy legitimately makes high ones.
    validate(model, "model", false);
  } catch (const InputError& e) {
    throw ValidationError(std::string("cannot write JSON: ") + e.what());
  }
  Writer w;
  w.model(model);
  return w.take();
}

}  // namespace nurbsub
