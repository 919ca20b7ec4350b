#include "nurbsub/mesh/knot_properties.hpp"

#include "nurbsub/kernel/numbers.hpp"

#include <bit>
#include <charconv>
#include <cstdint>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "nurbsub/mesh/sample.hpp"

namespace nurbsub {

namespace {

using VH = Mesh::VertexHandle;
using json = nlohmann::ordered_json;

template <class... T>
std::string cat(const T&... parts) {
  std::ostringstream s;
  (s << ... << parts);
  return s.str();
}

bool same_bits(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

// Intervals [lo, hi) of a direction's full vector sit on the mesh (c = lo + element index);
// the others are kept in the mesh property.
struct Layout {
  Index lo = 0, hi = 0;
};
Layout layout(int degree, bool periodic, Index n) {
  if (periodic) return {0, n};
  const Index m = degree / 2;
  return degree % 2 == 1 ? Layout{m + 1, n + m} : Layout{m, n + m};
}

// A view of the grid along one direction: node(e, k) is point e of line k.
struct Axis {
  const GridTopology& g;
  bool along_u;
  const char* name() const { return along_u ? "u" : "v"; }
  Index points() const { return along_u ? g.nu : g.nv; }
  Index lines() const { return along_u ? g.nv : g.nu; }
  bool periodic() const { return along_u ? g.periodic_u : g.periodic_v; }
  VH node(Index e, Index k) const { return along_u ? g.node(e, k) : g.node(k, e); }
  // The edge from point e to e + 1 of line k.
  Mesh::EdgeHandle edge(Index e, Index k) const {
    return along_u ? g.u_edge(e, k) : g.v_edge(k, e);
  }
  Index cells() const { return along_u ? g.cells_u() : g.cells_v(); }
  // Calls f(e, k) for e < count and every line k in the grid's row-major order, so that large
  // property arrays are walked through rather than jumped across.
  template <class F>
  void for_each(Index count, F f) const {
    if (along_u) {
      for (Index e = 0; e < count; ++e)
        for (Index k = 0; k < lines(); ++k) f(e, k);
    } else {
      for (Index k = 0; k < lines(); ++k)
        for (Index e = 0; e < count; ++e) f(e, k);
    }
  }
};

// The value of line 0 for each e < count, once every line has been found to carry the same
// bits; `explain` (a slow scan that throws naming the element) is called if one does not.
template <class Value, class Explain>
std::vector<double> constant_strips(const Axis& ax, Index count, Value value, Explain explain) {
  std::vector<double> out(static_cast<std::size_t>(count));
  for (Index e = 0; e < count; ++e) out[std::size_t(e)] = value(e, 0);
  bool same = true;
  ax.for_each(count, [&](Index e, Index k) { same &= same_bits(value(e, k), out[std::size_t(e)]); });
  if (!same) explain();
  return out;
}

std::string grid_words(Index nu, Index nv, bool pu, bool pv) {
  return cat(nu, " x ", nv, " (", pu ? "periodic" : "open", " x ", pv ? "periodic" : "open", ")");
}

// Knot data as read from JSON: a direction's header and the intervals the JSON holds.
struct DirectionJson {
  Direction dir;                // degree, periodic, origin; intervals empty
  std::vector<double> before, after, intervals;
};
struct KnotJson {
  Index nu = 0, nv = 0;
  GridOrientation corner;
  DirectionJson u, v;
  std::vector<double> weights;
  bool has_weights = false;
};

const json& member(const json& obj, const char* key, const std::string& where) {
  auto it = obj.find(key);
  if (it == obj.end()) throw InputError(cat(where, ": no \"", key, "\""));
  return *it;
}

Index get_count(const json& obj, const char* key, const std::string& where) {
  const json& x = member(obj, key, where);
  if (!x.is_number_integer()) throw InputError(cat(where, ": \"", key, "\" is not an integer"));
  return x.get<Index>();
}

std::vector<double> get_numbers(const json& obj, const char* key, const std::string& where) {
  const json& x = member(obj, key, where);
  if (!x.is_array()) throw InputError(cat(where, ": \"", key, "\" is not an array"));
  std::vector<double> out;
  out.reserve(x.size());
  for (const json& e : x) {
    if (!e.is_number())
      throw InputError(cat(where, ": \"", key, "\" entry ", out.size(), " is not a number"));
    out.push_back(e.get<double>());
  }
  return out;
}

DirectionJson parse_direction(const json& obj, const char* key, bool full,
                              const std::string& where) {
  const std::string here = cat(where, ": \"", key, "\"");
  const json& d = member(obj, key, where);
  if (!d.is_object()) throw InputError(cat(here, " is not an object"));
  DirectionJson r;
  const json& degree = member(d, "degree", here);
  if (!degree.is_number_integer() || degree.get<Index>() < 1 || degree.get<Index>() > kMaxDegree)
    throw InputError(cat(here, ": \"degree\" is not an integer in 1..", kMaxDegree));
  r.dir.degree = degree.get<int>();
  const json& periodic = member(d, "periodic", here);
  if (!periodic.is_boolean()) throw InputError(cat(here, ": \"periodic\" is not true or false"));
  r.dir.periodic = periodic.get<bool>();
  const json& origin = member(d, "origin", here);
  if (!origin.is_number()) throw InputError(cat(here, ": \"origin\" is not a number"));
  r.dir.origin = origin.get<double>();
  if (full) {
    r.intervals = get_numbers(d, "intervals", here);
  } else {
    r.before = get_numbers(d, "before", here);
    r.after = get_numbers(d, "after", here);
  }
  return r;
}

KnotJson parse_knot_json(const std::string& text, bool full, const std::string& where) {
  json j;
  try {
    j = json::parse(text);
  } catch (const json::exception& e) {
    throw InputError(cat(where, ": not valid JSON (", e.what(), ")"));
  }
  if (!j.is_object()) throw InputError(cat(where, ": not a JSON object"));
  if (get_count(j, "version", where) != 1)
    throw InputError(cat(where, ": unsupported version (this reader knows version 1)"));
  KnotJson k;
  const json& points = member(j, "points", where);
  if (!points.is_array() || points.size() != 2 || !points[0].is_number_integer() ||
      !points[1].is_number_integer())
    throw InputError(cat(where, ": \"points\" is not a pair of integers"));
  k.nu = points[0].get<Index>();
  k.nv = points[1].get<Index>();
  const json& corner = member(j, "corner", where);
  if (!corner.is_array() || corner.size() != 2 || !corner[0].is_number_integer() ||
      !corner[1].is_number_integer())
    throw InputError(cat(where, ": \"corner\" is not a pair of vertex indices"));
  k.corner = {corner[0].get<int>(), corner[1].get<int>()};
  k.u = parse_direction(j, "u", full, where);
  k.v = parse_direction(j, "v", full, where);
  if (full && j.contains("weights")) {
    k.weights = get_numbers(j, "weights", where);
    k.has_weights = true;
  }
  return k;
}

json direction_header(const Direction& d) {
  json j;
  j["degree"] = d.degree;
  j["periodic"] = d.periodic;
  j["origin"] = d.origin;
  return j;
}

template <class Handle>
bool find_property(const Mesh& mesh, Handle& h, const char* name) {
  return mesh.get_property_handle(h, name);
}

std::optional<std::string> knot_text(const Mesh& mesh) {
  OpenMesh::MPropHandleT<std::string> h;
  if (!find_property(mesh, h, kKnotsProperty)) return std::nullopt;
  return mesh.property(h);
}

void check_grid_matches(const GridTopology& g, const KnotJson& k, const std::string& where) {
  if (g.nu != k.nu || g.nv != k.nv || g.periodic_u != k.u.dir.periodic ||
      g.periodic_v != k.v.dir.periodic)
    throw InputError(cat("the mesh is a ", grid_words(g.nu, g.nv, g.periodic_u, g.periodic_v),
                         " grid but its ", where, " describes ",
                         grid_words(k.nu, k.nv, k.u.dir.periodic, k.v.dir.periodic)));
}

// The intervals carried by one direction's edges or vertices, each strip checked to be constant.
std::vector<double> strip_intervals(const Mesh& mesh, const Axis& ax, int degree) {
  const Index n = ax.points(), lines = ax.lines();
  if (degree % 2 == 1) {
    OpenMesh::EPropHandleT<double> h;
    if (!find_property(mesh, h, kEdgeIntervalProperty))
      throw InputError(cat("the mesh has knot data (", kKnotsProperty, ") but no edge property ",
                           kEdgeIntervalProperty, " for the odd degree along ", ax.name()));
    auto value = [&](Index e, Index k) { return mesh.property(h, ax.edge(e, k)); };
    return constant_strips(ax, ax.cells(), value, [&] {
      for (Index e = 0; e < ax.cells(); ++e)
        for (Index k = 1; k < lines; ++k)
          if (!same_bits(value(e, k), value(e, k - 1))) {
            auto f = face_with(mesh, ax.node(e, k), ax.node((e + 1) % n, k), ax.node(e, k - 1));
            throw MeshElementError(
                MeshElementError::Element::face, f.idx(),
                cat("face ", f.idx(), ": its two ", ax.name(),
                    " edges carry different knot intervals (", shortest(value(e, k - 1)), " and ",
                    shortest(value(e, k)), " in ", kEdgeIntervalProperty,
                    "); every edge of a strip must carry the same interval"));
          }
    });
  }
  const char* name = ax.along_u ? kUIntervalProperty : kVIntervalProperty;
  OpenMesh::VPropHandleT<double> h;
  if (!find_property(mesh, h, name))
    throw InputError(cat("the mesh has knot data (", kKnotsProperty, ") but no vertex property ",
                         name, " for the even degree along ", ax.name()));
  auto value = [&](Index e, Index k) { return mesh.property(h, ax.node(e, k)); };
  return constant_strips(ax, n, value, [&] {
    for (Index e = 0; e < n; ++e)
      for (Index k = 1; k < lines; ++k)
        if (!same_bits(value(e, k), value(e, k - 1))) {
          const Index side = e + 1 < n || ax.periodic() ? (e + 1) % n : e - 1;
          auto f = face_with(mesh, ax.node(e, k - 1), ax.node(e, k), ax.node(side, k));
          throw MeshElementError(
              MeshElementError::Element::face, f.idx(),
              cat("face ", f.idx(), ": vertices ", ax.node(e, k - 1).idx(), " and ",
                  ax.node(e, k).idx(), " carry different ", ax.name(), " knot intervals (",
                  shortest(value(e, k - 1)), " and ", shortest(value(e, k)), " in ", name,
                  "); every vertex of a strip must carry the same interval"));
        }
  });
}

Direction direction_from_mesh(const Mesh& mesh, const Axis& ax, const DirectionJson& dj) {
  const Index n = ax.points();
  const Layout lay = layout(dj.dir.degree, dj.dir.periodic, n);
  const Index total = dj.dir.periodic ? n : n + dj.dir.degree;
  const std::string where = cat("knot data (mesh property ", kKnotsProperty, ")");
  if (Index(dj.before.size()) != lay.lo || Index(dj.after.size()) != total - lay.hi)
    throw InputError(cat(where, ": ", ax.name(), " has ", dj.before.size(), " + ", dj.after.size(),
                         " intervals beyond the boundaries, degree ", dj.dir.degree, " ",
                         dj.dir.periodic ? "periodic" : "open", " needs ", lay.lo, " + ",
                         total - lay.hi));
  Direction d = dj.dir;
  d.intervals = dj.before;
  for (double h : strip_intervals(mesh, ax, d.degree)) d.intervals.push_back(h);
  d.intervals.insert(d.intervals.end(), dj.after.begin(), dj.after.end());
  return d;
}

struct GridSurface {
  GridTopology grid;
  Surface surface;
  bool in_place = false;  // surface.points left empty: the mesh's points are the grid
};

// Whether grid node (i, j) is vertex i * nv + j throughout.
bool nodes_in_order(const GridTopology& g) {
  for (std::size_t p = 0; p < g.nodes.size(); ++p)
    if (g.nodes[p].idx() != int(p)) return false;
  return true;
}

// The mesh's points array as a grid (3 doubles per point: checked by build_grid_mesh).
ConstGridView points_view(const Mesh& mesh, const GridTopology& g) {
  return {g.nu, g.nv, 3, mesh.points()->data()};
}

Grid grid_points(const Mesh& mesh, const GridTopology& g) {
  Grid points(g.nu, g.nv, 3);
  for (Index i = 0; i < g.nu; ++i)
    for (Index j = 0; j < g.nv; ++j) {
      const auto& p = mesh.point(g.node(i, j));
      double* q = points.point(i, j);
      q[0] = p[0];
      q[1] = p[1];
      q[2] = p[2];
    }
  return points;
}

// The knot data of a comment laid out on the mesh's grid (recovered with the stored corner).
struct CommentData {
  GridTopology grid;
  Direction u, v;
  std::vector<double> weights;  // by grid node, empty if none
};

CommentData read_comment(const Mesh& mesh, const std::string& text, LinkCheck links) {
  const std::string where = "knot comment";
  const KnotJson k = parse_knot_json(text, true, where);
  CommentData c;
  c.grid = recover_grid(mesh, k.corner, links);
  const GridTopology& g = c.grid;
  check_grid_matches(g, k, where);
  c.u = k.u.dir;
  c.v = k.v.dir;
  for (const Axis& ax : {Axis{g, true}, Axis{g, false}}) {
    const DirectionJson& dj = ax.along_u ? k.u : k.v;
    const Index expected = dj.dir.periodic ? ax.points() : ax.points() + dj.dir.degree;
    if (Index(dj.intervals.size()) != expected)
      throw InputError(cat(where, ": ", dj.intervals.size(), " ", ax.name(), " intervals, degree ",
                           dj.dir.degree, " ", dj.dir.periodic ? "periodic" : "open", " with ",
                           ax.points(), " points needs ", expected));
    (ax.along_u ? c.u : c.v).intervals = dj.intervals;
  }
  if (k.has_weights) {
    if (k.weights.size() != mesh.n_vertices())
      throw InputError(cat(where, ": ", k.weights.size(), " weights for ", mesh.n_vertices(),
                           " vertices"));
    c.weights.resize(std::size_t(g.nu * g.nv));
    for (Index p = 0; p < g.nu * g.nv; ++p)
      c.weights[std::size_t(p)] = k.weights[std::size_t(g.node(p / g.nv, p % g.nv).idx())];
  }
  return c;
}

// With `in_place`, points are left in the mesh when its vertices are the grid's nodes in
// order and there are no weights (GridSurface::in_place tells); they are checked there.
GridSurface read_grid_surface(const Mesh& mesh, const MeshDefaults& defaults,
                              bool in_place = false) {
  const std::optional<std::string> text = knot_text(mesh);
  const std::string where = cat("knot data (mesh property ", kKnotsProperty, ")");
  std::optional<KnotJson> k;
  if (text) k = parse_knot_json(*text, false, where);
  GridSurface r;
  r.grid = recover_grid(mesh, k ? std::optional<GridOrientation>(k->corner) : std::nullopt);
  const GridTopology& g = r.grid;
  Surface& s = r.surface;
  if (k) {
    check_grid_matches(g, *k, where);
    s.u = direction_from_mesh(mesh, Axis{g, true}, k->u);
    s.v = direction_from_mesh(mesh, Axis{g, false}, k->v);
  } else {
    for (const Axis& ax : {Axis{g, true}, Axis{g, false}}) {
      const int d = ax.along_u ? defaults.degree_u : defaults.degree_v;
      if (!ax.periodic() && ax.points() < d + 1)
        throw InputError(cat("the mesh grid has ", ax.points(), " points along ", ax.name(),
                             "; degree ", d, " needs at least ", d + 1));
    }
    s.u = Direction::uniform(defaults.degree_u, g.nu, g.periodic_u, true);
    s.v = Direction::uniform(defaults.degree_v, g.nv, g.periodic_v, true);
  }
  OpenMesh::VPropHandleT<double> w;
  if (in_place && !find_property(mesh, w, kWeightProperty) && nodes_in_order(g)) {
    validate(s.u, s.v, points_view(mesh, g), {}, "mesh", false);
    r.in_place = true;
    return r;
  }
  s.points = grid_points(mesh, g);
  if (find_property(mesh, w, kWeightProperty)) {
    s.weights.resize(std::size_t(g.nu * g.nv));
    for (Index i = 0; i < g.nu; ++i)
      for (Index j = 0; j < g.nv; ++j)
        s.weights[std::size_t(i * g.nv + j)] = mesh.property(w, g.node(i, j));
  }
  // Multiplicities above the degree are legal output of the `grow` policy; subdivision checks
  // them against its own policy.
  validate(s, "mesh", false);
  return r;
}

}  // namespace

bool has_knot_data(const Mesh& mesh) { return knot_text(mesh).has_value(); }

KnotAreas knot_areas(const Mesh& mesh) {
  KnotAreas a;
  if (!has_knot_data(mesh)) return a;
  OpenMesh::EPropHandleT<double> e;
  OpenMesh::VPropHandleT<double> pu, pv;
  const bool edges = find_property(mesh, e, kEdgeIntervalProperty);
  const bool has_u = find_property(mesh, pu, kUIntervalProperty);
  const bool has_v = find_property(mesh, pv, kVIntervalProperty);
  auto edge_h = [&](Mesh::EdgeHandle h) { return edges ? mesh.property(e, h) : std::nan(""); };
  if (has_u || has_v) {
    a.vertex.resize(mesh.n_vertices());
    for (auto v : mesh.vertices()) {
      double odd = 0;
      int n = 0;
      for (auto h : mesh.ve_range(v))
        if (std::isfinite(edge_h(h))) {
          odd += edge_h(h);
          ++n;
        }
      const double mean_odd = n ? odd / n : 1.0;
      a.vertex[std::size_t(v.idx())] =
          (has_u ? mesh.property(pu, v) : mean_odd) * (has_v ? mesh.property(pv, v) : mean_odd);
    }
  }
  a.face.resize(mesh.n_faces());
  for (auto f : mesh.faces()) {
    auto he = mesh.halfedge_handle(f);
    const double h0 = edge_h(mesh.edge_handle(he)), h1 = edge_h(mesh.edge_handle(mesh.next_halfedge_handle(he)));
    if (std::isfinite(h0) && std::isfinite(h1)) {
      a.face[std::size_t(f.idx())] = h0 * h1;
      continue;
    }
    double sum = 0;
    int n = 0;
    for (auto v : mesh.fv_range(f)) {
      sum += a.vertex.empty() ? 0.0 : a.vertex[std::size_t(v.idx())];
      ++n;
    }
    a.face[std::size_t(f.idx())] = n ? sum / n : 0.0;
  }
  return a;
}

std::optional<GridOrientation> stored_orientation(const Mesh& mesh) {
  const std::optional<std::string> text = knot_text(mesh);
  if (!text) return std::nullopt;
  return parse_knot_json(*text, false, cat("knot data (mesh property ", kKnotsProperty, ")")).corner;
}

void remove_knot_data(Mesh& mesh) {
  OpenMesh::EPropHandleT<double> e;
  if (mesh.get_property_handle(e, kEdgeIntervalProperty)) mesh.remove_property(e);
  for (const char* name : {kUIntervalProperty, kVIntervalProperty, kWeightProperty}) {
    OpenMesh::VPropHandleT<double> v;
    if (mesh.get_property_handle(v, name)) mesh.remove_property(v);
  }
  OpenMesh::MPropHandleT<std::string> m;
  if (mesh.get_property_handle(m, kKnotsProperty)) mesh.remove_property(m);
}

void make_knot_data_persistent(Mesh& mesh) {
  OpenMesh::EPropHandleT<double> e;
  if (mesh.get_property_handle(e, kEdgeIntervalProperty)) mesh.property(e).set_persistent(true);
  for (const char* name : {kUIntervalProperty, kVIntervalProperty, kWeightProperty}) {
    OpenMesh::VPropHandleT<double> v;
    if (mesh.get_property_handle(v, name)) mesh.property(v).set_persistent(true);
  }
  OpenMesh::MPropHandleT<std::string> m;
  if (mesh.get_property_handle(m, kKnotsProperty)) mesh.mproperty(m).set_persistent(true);
}

namespace {

template <class Handle>
Handle add_persistent(Mesh& mesh, const char* name) {
  Handle h;
  mesh.add_property(h, name);
  mesh.property(h).set_persistent(true);
  return h;
}

// The (empty, persistent) properties that knot data of these degrees needs.
void add_knot_properties(Mesh& mesh, int degree_u, int degree_v, bool rational) {
  if (degree_u % 2 == 1 || degree_v % 2 == 1)
    add_persistent<OpenMesh::EPropHandleT<double>>(mesh, kEdgeIntervalProperty);
  if (degree_u % 2 == 0) add_persistent<OpenMesh::VPropHandleT<double>>(mesh, kUIntervalProperty);
  if (degree_v % 2 == 0) add_persistent<OpenMesh::VPropHandleT<double>>(mesh, kVIntervalProperty);
  if (rational) add_persistent<OpenMesh::VPropHandleT<double>>(mesh, kWeightProperty);
  OpenMesh::MPropHandleT<std::string> m;
  mesh.add_property(m, kKnotsProperty);
  mesh.mproperty(m).set_persistent(true);
}

// Writes the knot data into the properties add_knot_properties made, in memory order.
void fill_knot_properties(Mesh& mesh, const GridTopology& g, const Direction& u,
                          const Direction& v, const std::vector<double>& weights) {
  OpenMesh::EPropHandleT<double> e;
  if (find_property(mesh, e, kEdgeIntervalProperty)) {
    // Each edge is written once, node by node: its interval, or NaN along an even-degree
    // direction.
    std::vector<double> along[2];
    for (const Axis& ax : {Axis{g, true}, Axis{g, false}}) {
      const Direction& d = ax.along_u ? u : v;
      const Layout lay = layout(d.degree, d.periodic, ax.points());
      for (Index i = 0; i < ax.cells(); ++i)
        along[ax.along_u ? 0 : 1].push_back(d.degree % 2 == 1
                                                 ? d.intervals[std::size_t(lay.lo + i)]
                                                 : std::numeric_limits<double>::quiet_NaN());
    }
    const Index cu = g.cells_u(), cv = g.cells_v();
    for (Index i = 0; i < g.nu; ++i)
      for (Index j = 0; j < g.nv; ++j) {
        if (i < cu) mesh.property(e, g.u_edge(i, j)) = along[0][std::size_t(i)];
        if (j < cv) mesh.property(e, g.v_edge(i, j)) = along[1][std::size_t(j)];
      }
  }
  for (const Axis& ax : {Axis{g, true}, Axis{g, false}}) {
    const Direction& d = ax.along_u ? u : v;
    if (d.degree % 2 == 1) continue;
    OpenMesh::VPropHandleT<double> p;
    find_property(mesh, p, ax.along_u ? kUIntervalProperty : kVIntervalProperty);
    const Layout lay = layout(d.degree, d.periodic, ax.points());
    ax.for_each(ax.points(), [&](Index i, Index k) {
      mesh.property(p, ax.node(i, k)) = d.intervals[std::size_t(lay.lo + i)];
    });
  }
  if (!weights.empty()) {
    OpenMesh::VPropHandleT<double> w;
    find_property(mesh, w, kWeightProperty);
    for (Index i = 0; i < g.nu; ++i)
      for (Index j = 0; j < g.nv; ++j)
        mesh.property(w, g.node(i, j)) = weights[std::size_t(i * g.nv + j)];
  }

  json j;
  j["version"] = 1;
  j["points"] = {g.nu, g.nv};
  j["corner"] = {g.orientation().origin, g.orientation().u_next};
  for (const Axis& ax : {Axis{g, true}, Axis{g, false}}) {
    const Direction& d = ax.along_u ? u : v;
    const Layout lay = layout(d.degree, d.periodic, ax.points());
    json dj = direction_header(d);
    dj["before"] = std::vector<double>(d.intervals.begin(), d.intervals.begin() + lay.lo);
    dj["after"] = std::vector<double>(d.intervals.begin() + lay.hi, d.intervals.end());
    j[ax.name()] = dj;
  }
  OpenMesh::MPropHandleT<std::string> m;
  find_property(mesh, m, kKnotsProperty);
  mesh.property(m) = j.dump();
}

void check_knots_fit(const GridTopology& g, const Direction& u, const Direction& v,
                     const std::vector<double>& weights) {
  for (const Axis& ax : {Axis{g, true}, Axis{g, false}}) {
    const Direction& d = ax.along_u ? u : v;
    if (d.point_count() != ax.points() || d.periodic != ax.periodic())
      throw InputError(cat(ax.name(), " knots describe ", d.point_count(), " ",
                           d.periodic ? "periodic" : "open", " points, the mesh grid has ",
                           ax.points(), " ", ax.periodic() ? "periodic" : "open"));
  }
  if (!weights.empty() && Index(weights.size()) != g.nu * g.nv)
    throw InputError(cat(weights.size(), " weights for a grid of ", g.nu * g.nv, " points"));
}

}  // namespace

void set_knot_data(Mesh& mesh, const GridTopology& g, const Direction& u, const Direction& v,
                   const std::vector<double>& weights) {
  check_knots_fit(g, u, v, weights);
  remove_knot_data(mesh);
  add_knot_properties(mesh, u.degree, v.degree, !weights.empty());
  fill_knot_properties(mesh, g, u, v, weights);
}

Mesh surface_to_mesh(const Surface& s) {
  validate(s, "surface", false);
  if (s.points.dim > 3)
    throw InputError(cat("a mesh holds 3D points, the surface has ", s.points.dim, " coordinates"));
  // The grid is the surface's own (validate checked its size against the knots).
  GridTopology g;
  Mesh mesh = build_grid_mesh(s.points, s.u.periodic, s.v.periodic, &g, [&](Mesh& m) {
    add_knot_properties(m, s.u.degree, s.v.degree, s.rational());
  });
  fill_knot_properties(mesh, g, s.u, s.v, s.weights);
  return mesh;
}

Surface mesh_to_surface(const Mesh& mesh, const MeshDefaults& defaults) {
  return read_grid_surface(mesh, defaults).surface;
}

namespace {

// One level straight from the mesh's points into the new mesh's: the same steps and checks as
// subdivide() and surface_to_mesh(), without the two grids in between. (One named result, so
// that it is constructed in place: OpenMesh meshes have no move constructor.)
Mesh subdivide_in_place(const Mesh& mesh, const GridSurface& gs, const SubdivideOptions& opt) {
  const Surface& s = gs.surface;
  const ConstGridView in = points_view(mesh, gs.grid);
  // The points were checked as they were read; what subdivide() adds is its policy's check of
  // the multiplicities.
  const bool check_multiplicity = checks_multiplicity(opt.level.multiplicity);
  validate(s.u, "surface (u)", check_multiplicity);
  validate(s.v, "surface (v)", check_multiplicity);
  const LevelOptions lo = later_level_options(opt.level);  // as subdivide(): one ratio
  const TensorLevel t = plan_tensor_level(s.u, s.v, lo);
  const Stencil &su = t.su, &sv = t.sv;
  const Direction &u = t.u.output, &v = t.v.output;
  GridTopology g;
  Mesh out = build_grid_mesh(
      su.output_size, sv.output_size, u.periodic, v.periodic,
      [&](GridView points) { apply_tensor_into(su, sv, in, points); }, &g,
      [&](Mesh& m) { add_knot_properties(m, u.degree, v.degree, false); });
  fill_knot_properties(out, g, u, v, {});  // the stencils' sizes are the plans' point counts
  return out;
}

}  // namespace

Mesh subdivide_mesh(const Mesh& mesh, const SubdivideOptions& opt, const MeshDefaults& defaults) {
  const GridSurface gs = read_grid_surface(mesh, defaults, opt.levels == 1);
  if (!gs.in_place) return surface_to_mesh(subdivide(gs.surface, opt));
  return subdivide_in_place(mesh, gs, opt);
}

std::optional<std::string> knot_comment_json(const Mesh& mesh) {
  if (!has_knot_data(mesh)) return std::nullopt;
  // Knot data only: the points stay in the mesh where they can (checked there, not copied).
  const GridSurface gs = read_grid_surface(mesh, {}, true);
  const GridTopology& g = gs.grid;
  const Surface& s = gs.surface;
  json j;
  j["version"] = 1;
  j["points"] = {g.nu, g.nv};
  j["corner"] = {g.orientation().origin, g.orientation().u_next};
  for (const Direction* d : {&s.u, &s.v}) {
    json dj = direction_header(*d);
    dj["intervals"] = d->intervals;
    j[d == &s.u ? "u" : "v"] = dj;
  }
  if (s.rational()) {
    std::vector<double> by_vertex(mesh.n_vertices());
    for (Index p = 0; p < g.nu * g.nv; ++p)
      by_vertex[std::size_t(g.node(p / g.nv, p % g.nv).idx())] = s.weights[std::size_t(p)];
    j["weights"] = by_vertex;
  }
  return j.dump();
}

void set_knot_data_from_comment(Mesh& mesh, const std::string& text, LinkCheck links) {
  const CommentData c = read_comment(mesh, text, links);
  set_knot_data(mesh, c.grid, c.u, c.v, c.weights);
}

Surface comment_to_surface(const Mesh& mesh, const std::string& text, LinkCheck links) {
  CommentData c = read_comment(mesh, text, links);
  Surface s;
  s.u = std::move(c.u);
  s.v = std::move(c.v);
  s.points = grid_points(mesh, c.grid);
  s.weights = std::move(c.weights);
  validate(s, "mesh", false);
  return s;
}

}  // namespace nurbsub
