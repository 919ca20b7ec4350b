#include "nurbsub/formats/obj_freeform.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <optional>
#include <string_view>

#include "nurbsub/kernel/errors.hpp"
#include "nurbsub/kernel/numbers.hpp"
#include "nurbsub/kernel/evaluate.hpp"

namespace nurbsub {

namespace {

// One statement: its words and the line it starts on (a trailing backslash continues a line).
struct Statement {
  std::size_t line = 0;
  std::vector<std::string_view> words;
};

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v'; }

std::vector<std::string_view> split_words(std::string_view s) {
  std::vector<std::string_view> w;
  std::size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && is_space(s[i])) ++i;
    std::size_t j = i;
    while (j < s.size() && !is_space(s[j])) ++j;
    if (j > i) w.push_back(s.substr(i, j - i));
    i = j;
  }
  return w;
}

// Calls `on_statement` for each non-empty statement, comments removed. The words point into a
// buffer reused for the next statement: they are valid only during the call.
template <class F>
void for_each_statement(const std::string& text, F&& on_statement) {
  std::size_t pos = 0, line = 0;
  std::string joined;
  while (pos < text.size()) {
    joined.clear();
    const std::size_t first_line = line + 1;
    for (;;) {
      std::size_t nl = text.find('\n', pos);
      std::string_view l(text.data() + pos, (nl == std::string::npos ? text.size() : nl) - pos);
      pos = nl == std::string::npos ? text.size() : nl + 1;
      ++line;
      if (auto hash = l.find('#'); hash != std::string_view::npos) l = l.substr(0, hash);
      while (!l.empty() && is_space(l.back())) l.remove_suffix(1);
      if (!l.empty() && l.back() == '\\') {
        joined.append(l.substr(0, l.size() - 1));
        joined += ' ';
        if (pos < text.size()) continue;  // a backslash on the last line continues nothing
        break;
      }
      joined.append(l);
      break;
    }
    Statement s{first_line, split_words(joined)};
    if (!s.words.empty()) on_statement(s);
  }
}

// A curv or surf element as read, resolved into a model once the whole file is known.
struct Element {
  bool surface = false;
  std::size_t line = 0;
  bool rational = false;
  int du = 0, dv = 0;
  std::vector<long long> vertices;  // 0-based, checked against the vertex count at the end
  std::optional<std::vector<double>> parm_u, parm_v;
  std::size_t parm_u_line = 0, parm_v_line = 0;
};

class ObjReader {
 public:
  explicit ObjReader(const std::string& source) : source_(source) {}

  Model read(const std::string& text) {
    for_each_statement(text, [this](const Statement& s) { statement(s); });
    if (in_element_)
      fail(open_line_, std::string(open_kind_) + " has no matching end statement");
    if (!element_) throw InputError(source_ + ": no curv or surf element (nothing to read)");
    return build(*element_);
  }

 private:
  [[noreturn]] void fail(std::size_t line, const std::string& what) const {
    throw InputError(source_ + ":" + std::to_string(line) + ": " + what);
  }

  double number(const Statement& s, std::size_t k) const {
    std::string_view w = s.words[k];
    if (!w.empty() && w.front() == '+') w.remove_prefix(1);  // from_chars takes no plus sign
    double x = 0;
    auto r = std::from_chars(w.data(), w.data() + w.size(), x);
    if (r.ec == std::errc::result_out_of_range)
      fail(s.line, "'" + std::string(s.words[k]) + "' is out of the range of a double");
    if (r.ec != std::errc() || r.ptr != w.data() + w.size())
      fail(s.line, "expected a number, got '" + std::string(s.words[k]) + "'");
    if (!std::isfinite(x)) fail(s.line, "'" + std::string(s.words[k]) + "' is not a finite number");
    return x;
  }
  long long integer(const Statement& s, std::size_t k, std::string_view word) const {
    long long x = 0;
    auto r = std::from_chars(word.data(), word.data() + word.size(), x);
    if (r.ec != std::errc() || r.ptr != word.data() + word.size())
      fail(s.line, "expected an integer, got '" + std::string(s.words[k]) + "'");
    return x;
  }
  int degree(const Statement& s, std::size_t k) const {
    long long d = integer(s, k, s.words[k]);
    if (d < 1 || d > kMaxDegree)
      fail(s.line, "degree " + std::to_string(d) + " is outside 1.." + std::to_string(kMaxDegree));
    return int(d);
  }

  void statement(const Statement& s) {
    const std::string_view key = s.words[0];
    const std::size_t args = s.words.size() - 1;
    if (key == "v") {
      // x y z [w]; "x y z r g b" (vertex colours, a common extension) is accepted too.
      if (args != 3 && args != 4 && args != 6)
        fail(s.line, "v needs x y z and an optional weight w, got " + std::to_string(args) + " numbers");
      std::array<double, 4> v{0, 0, 0, 1};
      for (std::size_t k = 0; k < 3; ++k) v[k] = number(s, k + 1);
      if (args == 4) v[3] = number(s, 4);
      vertices_.push_back(v);
      vertex_lines_.push_back(s.line);
    } else if (key == "cstype") {
      if (in_element_) fail(s.line, "cstype inside an element (before its end statement)");
      if (args == 2 && s.words[1] == "rat") {
        rational_ = true;
        cstype_ = std::string(s.words[2]);
      } else if (args == 1) {
        rational_ = false;
        cstype_ = std::string(s.words[1]);
      } else {
        fail(s.line, "cstype needs a type, optionally after 'rat'");
      }
      cstype_line_ = s.line;
    } else if (key == "deg") {
      if (args != 1 && args != 2) fail(s.line, "deg needs one degree (curves) or two (surfaces)");
      deg_u_ = degree(s, 1);
      deg_v_ = args == 2 ? degree(s, 2) : 0;
    } else if (key == "curv" || key == "surf") {
      begin_element(s, key == "surf");
    } else if (key == "curv2") {
      // A trimming curve in parameter space: its body and end belong to it, and are skipped.
      if (in_element_) fail(s.line, "curv2 inside an element (missing end at line " + std::to_string(open_line_) + "?)");
      in_element_ = true;
      skipping_ = true;
      open_line_ = s.line;
      open_kind_ = "curv2";
    } else if (key == "parm") {
      parm(s);
    } else if (key == "end") {
      if (!in_element_) fail(s.line, "end without a curv or surf element");
      in_element_ = false;
      skipping_ = false;
    }
    // Everything else (f, l, p, vt, vn, vp, g, o, s, mg, usemtl, mtllib, trim, hole, scrv, sp,
    // con, step, bmat, ctech, stech, ...) does not describe the curve or surface: skipped.
  }

  void begin_element(const Statement& s, bool surface) {
    const char* kind = surface ? "surf" : "curv";
    if (in_element_)
      fail(s.line, std::string(kind) + " inside another element (missing end after line " +
                       std::to_string(open_line_) + "?)");
    if (element_)
      fail(s.line, std::string("a second ") + kind + " element: a file holds one curve or surface (the first is at line " +
                       std::to_string(element_->line) + ")");
    if (cstype_.empty()) fail(s.line, std::string(kind) + " before any cstype statement");
    if (cstype_ != "bspline")
      fail(s.line, "cstype " + std::string(rational_ ? "rat " : "") + cstype_ + " (line " +
                       std::to_string(cstype_line_) +
                       ") is not supported: nurbsub reads 'bspline' and 'rat bspline'");
    if (deg_u_ == 0) fail(s.line, std::string(kind) + " before any deg statement");
    if (surface && deg_v_ == 0) fail(s.line, "surf needs two degrees (deg du dv)");
    const std::size_t params = surface ? 4 : 2;
    if (s.words.size() < 1 + params + 2)
      fail(s.line, std::string(kind) + " needs " + (surface ? "s0 s1 t0 t1" : "u0 u1") +
                       " and at least two control vertices");
    for (std::size_t k = 1; k <= params; ++k) number(s, k);  // the range is checked, not used
    Element e;
    e.surface = surface;
    e.line = s.line;
    e.rational = rational_;
    e.du = deg_u_;
    e.dv = surface ? deg_v_ : 0;
    const long long count = static_cast<long long>(vertices_.size());
    for (std::size_t k = 1 + params; k < s.words.size(); ++k) {
      std::string_view w = s.words[k];
      w = w.substr(0, w.find('/'));  // v/vt/vn: only the vertex matters
      long long idx = integer(s, k, w);
      if (idx == 0) fail(s.line, "vertex index 0 (OBJ indices start at 1)");
      // Negative indices count back from the latest vertex; positive ones are checked at the end.
      if (idx < 0) {
        if (-idx > count)
          fail(s.line, "vertex index " + std::to_string(idx) + " reaches before the first vertex (" +
                           std::to_string(count) + " defined so far)");
        idx = count + idx;
      } else {
        idx -= 1;
      }
      e.vertices.push_back(idx);
    }
    element_ = std::move(e);
    in_element_ = true;
    open_line_ = s.line;
    open_kind_ = kind;
  }

  void parm(const Statement& s) {
    if (!in_element_) fail(s.line, "parm outside a curv or surf element");
    if (skipping_) return;
    if (args_of(s) < 1 || (s.words[1] != "u" && s.words[1] != "v"))
      fail(s.line, "parm needs 'u' or 'v' and the knot values");
    const bool is_u = s.words[1] == "u";
    if (!is_u && !element_->surface) fail(s.line, "parm v in a curve (curves have only u)");
    auto& target = is_u ? element_->parm_u : element_->parm_v;
    if (target) fail(s.line, std::string("a second parm ") + (is_u ? "u" : "v") + " for this element");
    std::vector<double> k;
    for (std::size_t i = 2; i < s.words.size(); ++i) {
      k.push_back(number(s, i));
      if (k.size() > 1 && k.back() < k[k.size() - 2])
        fail(s.line, "parm " + std::string(s.words[1]) + ": knot " + std::to_string(k.size() - 1) + " (" +
                         std::string(s.words[i]) + ") is less than the knot before it");
    }
    target = std::move(k);
    (is_u ? element_->parm_u_line : element_->parm_v_line) = s.line;
  }
  static std::size_t args_of(const Statement& s) { return s.words.size() - 1; }

  // Knot data of one direction with `points` control points.
  Direction direction(const Element& e, bool u, Index points) const {
    const auto& parm = u ? e.parm_u : e.parm_v;
    const char* name = u ? "u" : "v";
    const int d = u ? e.du : e.dv;
    if (!parm) fail(e.line, std::string("element has no parm ") + name + " statement (its knot vector)");
    const std::size_t line = u ? e.parm_u_line : e.parm_v_line;
    const Index want = points + d + 1;
    if (Index(parm->size()) != want)
      fail(line, std::string("parm ") + name + " has " + std::to_string(parm->size()) + " knots; " +
                     std::to_string(points) + " control points of degree " + std::to_string(d) +
                     " need points + degree + 1 = " + std::to_string(want));
    Direction dir = Direction::open_from_knots(d, *parm);
    validate(dir, source_ + ":" + std::to_string(line) + ": parm " + name);
    return dir;
  }

  const std::array<double, 4>& vertex(const Element& e, long long idx) const {
    if (idx >= static_cast<long long>(vertices_.size()))
      fail(e.line, "vertex index " + std::to_string(idx + 1) + " does not exist (the file has " +
                       std::to_string(vertices_.size()) + " vertices)");
    const auto& v = vertices_[std::size_t(idx)];
    if (e.rational && !(v[3] > 0))
      fail(vertex_lines_[std::size_t(idx)], "weight " + shortest(v[3]) +
                                                 " of a rational control point is not positive");
    return v;
  }

  Model build(const Element& e) const {
    const Index n = Index(e.vertices.size());
    if (!e.surface) {
      // The count of control vertices fixes the knot count, which parm u must match.
      if (n < e.du + 1)
        fail(e.line, "degree " + std::to_string(e.du) + " needs at least " + std::to_string(e.du + 1) +
                         " control vertices, got " + std::to_string(n));
      Curve c;
      c.knots = direction(e, true, n);
      c.points = PointArray(n, 3);
      for (Index i = 0; i < n; ++i) {
        const auto& v = vertex(e, e.vertices[std::size_t(i)]);
        for (int k = 0; k < 3; ++k) c.points.point(i)[k] = v[std::size_t(k)];
        if (e.rational) c.weights.push_back(v[3]);
      }
      validate(c, source_ + ":" + std::to_string(e.line));
      return c;
    }
    // The knot vectors fix the grid; the control vertices are listed u fastest.
    if (!e.parm_u) fail(e.line, "element has no parm u statement (its knot vector)");
    if (!e.parm_v) fail(e.line, "element has no parm v statement (its knot vector)");
    const Index nu = Index(e.parm_u->size()) - e.du - 1, nv = Index(e.parm_v->size()) - e.dv - 1;
    if (nu < e.du + 1)
      fail(e.parm_u_line, "parm u has " + std::to_string(e.parm_u->size()) + " knots: too few for degree " +
                              std::to_string(e.du) + " (at least " + std::to_string(2 * e.du + 2) + ")");
    if (nv < e.dv + 1)
      fail(e.parm_v_line, "parm v has " + std::to_string(e.parm_v->size()) + " knots: too few for degree " +
                              std::to_string(e.dv) + " (at least " + std::to_string(2 * e.dv + 2) + ")");
    if (nu * nv != n)
      fail(e.line, "surf lists " + std::to_string(n) + " control vertices, but the knot vectors describe " +
                       std::to_string(nu) + " x " + std::to_string(nv) + " = " + std::to_string(nu * nv));
    Surface s;
    s.u = direction(e, true, nu);
    s.v = direction(e, false, nv);
    s.points = Grid(nu, nv, 3);
    if (e.rational) s.weights.resize(std::size_t(nu * nv));
    for (Index j = 0; j < nv; ++j)
      for (Index i = 0; i < nu; ++i) {
        const auto& v = vertex(e, e.vertices[std::size_t(i + j * nu)]);
        for (int k = 0; k < 3; ++k) s.points.point(i, j)[k] = v[std::size_t(k)];
        if (e.rational) s.weights[std::size_t(i * nv + j)] = v[3];
      }
    validate(s, source_ + ":" + std::to_string(e.line));
    return s;
  }

  const std::string& source_;
  std::vector<std::array<double, 4>> vertices_;
  std::vector<std::size_t> vertex_lines_;
  std::string cstype_;
  std::size_t cstype_line_ = 0;
  bool rational_ = false;
  int deg_u_ = 0, deg_v_ = 0;
  std::optional<Element> element_;
  bool in_element_ = false, skipping_ = false;
  std::size_t open_line_ = 0;
  const char* open_kind_ = "";
};

// ---- Writing ----------------------------------------------------------------------------------

void append_number(std::string& out, double x) { out += shortest(x); }

// An open direction to write, with the periodic point each open point copies.
struct OpenForm {
  Direction dir;
  std::vector<Index> source;
};

OpenForm open_form(const Direction& d) {
  if (d.periodic) {
    Unwrapped u = unwrap_periodic(d);
    return {std::move(u.knots), std::move(u.source)};
  }
  OpenForm f{d, {}};
  for (Index i = 0; i < d.point_count(); ++i) f.source.push_back(i);
  return f;
}

void append_vertex(std::string& out, const double* p, int dim, const double* w) {
  out += 'v';
  for (int k = 0; k < 3; ++k) {
    out += ' ';
    append_number(out, k < dim ? p[k] : 0.0);
  }
  if (w) {
    out += ' ';
    append_number(out, *w);
  }
  out += '\n';
}

void append_parm(std::string& out, const char* name, const Direction& d) {
  out += "parm ";
  out += name;
  for (double k : d.knots()) {
    out += ' ';
    append_number(out, k);
  }
  out += '\n';
}

void append_range(std::string& out, const Direction& d) {
  auto [a, b] = domain(d);
  out += ' ';
  append_number(out, a);
  out += ' ';
  append_number(out, b);
}

}  // namespace

bool looks_like_obj_freeform(const std::string& text) {
  std::size_t pos = 0;
  while (pos < text.size()) {
    std::size_t nl = text.find('\n', pos);
    std::string_view l(text.data() + pos, (nl == std::string::npos ? text.size() : nl) - pos);
    pos = nl == std::string::npos ? text.size() : nl + 1;
    std::size_t i = 0;
    while (i < l.size() && is_space(l[i])) ++i;
    l.remove_prefix(i);
    if (l.size() > 6 && l.substr(0, 6) == "cstype" && is_space(l[6])) return true;
  }
  return false;
}

Model read_obj_freeform(const std::string& text, const std::string& source_name) {
  return ObjReader(source_name).read(text);
}

std::string write_obj_freeform(const Model& model) {
  try {
    validate(model, "model", false);
  } catch (const InputError& e) {
    throw ValidationError(std::string("cannot write OBJ: ") + e.what());
  }
  const int dim = dimension(model);
  if (dim > 3)
    throw InputError("cannot write OBJ: OBJ vertices hold 3 coordinates, the model has " +
                     std::to_string(dim));
  std::string out = "# nurbsub model: " + describe(model) + "\n";
  const bool rat = rational(model);
  if (const Curve* c = std::get_if<Curve>(&model)) {
    if (c->knots.periodic)
      out += "# periodic: written as the equivalent open B-spline over one period\n";
    for (Index i = 0; i < c->points.count; ++i)
      append_vertex(out, c->points.point(i), dim, rat ? &c->weights[std::size_t(i)] : nullptr);
    const OpenForm f = open_form(c->knots);
    out += rat ? "cstype rat bspline\n" : "cstype bspline\n";
    out += "deg " + std::to_string(f.dir.degree) + "\ncurv";
    append_range(out, f.dir);
    // Negative (relative) indices would also work; absolute ones are easier to read.
    for (Index s : f.source) out += ' ' + std::to_string(s + 1);
    out += '\n';
    append_parm(out, "u", f.dir);
    out += "end\n";
    return out;
  }
  const Surface& s = std::get<Surface>(model);
  if (s.u.periodic || s.v.periodic)
    out += "# periodic: written as the equivalent open B-spline over one period\n";
  const Grid& g = s.points;
  for (Index i = 0; i < g.nu; ++i)
    for (Index j = 0; j < g.nv; ++j)
      append_vertex(out, g.point(i, j), dim, rat ? &s.weights[std::size_t(i * g.nv + j)] : nullptr);
  const OpenForm fu = open_form(s.u), fv = open_form(s.v);
  out += rat ? "cstype rat bspline\n" : "cstype bspline\n";
  out += "deg " + std::to_string(fu.dir.degree) + " " + std::to_string(fv.dir.degree) + "\nsurf";
  append_range(out, fu.dir);
  append_range(out, fv.dir);
  // Vertices were written row-major (i * nv + j); OBJ lists control points u fastest.
  for (Index jv : fv.source)
    for (Index iu : fu.source) out += ' ' + std::to_string(iu * g.nv + jv + 1);
  out += '\n';
  append_parm(out, "u", fu.dir);
  append_parm(out, "v", fv.dir);
  out += "end\n";
  return out;
}

}  // namespace nurbsub
