#include "nurbsub/mesh/knot_properties.hpp"

#include "nurbsub/kernel/numbers.hpp"

#include <OpenMesh/Core/Utils/PropertyManager.hh>
#include <bit>
#include <cstdint>
#include <limits>
#include <sstream>

#include "nurbsub/mesh/sample.hpp"

namespace nurbsub {

namespace {

using VH = Mesh::VertexHandle;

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

// The mesh properties of GridKnotHeader, one direction's and the grid's.
struct DirectionNames {
  const char *degree, *periodic, *origin, *before, *after;
};
constexpr DirectionNames kU{kUDegreeProperty, kUPeriodicProperty, kUOriginProperty,
                            kUBeforeProperty, kUAfterProperty};
constexpr DirectionNames kV{kVDegreeProperty, kVPeriodicProperty, kVOriginProperty,
                            kVBeforeProperty, kVAfterProperty};

// Calls f.operator()<T>(name) for every mesh property of GridKnotHeader, T its type.
template <class F>
void for_each_header_property(F&& f) {
  for (const DirectionNames& d : {kU, kV}) {
    f.template operator()<int>(d.degree);
    f.template operator()<bool>(d.periodic);
    f.template operator()<double>(d.origin);
    f.template operator()<std::vector<double>>(d.before);
    f.template operator()<std::vector<double>>(d.after);
  }
  for (const char* name : {kUPointsProperty, kVPointsProperty, kCorner00Property, kCorner10Property})
    f.template operator()<int>(name);
}

// What messages about the mesh properties of GridKnotHeader call them.
constexpr const char* kHeaderWhere = "knot data (mesh properties)";

// The value of a mesh property of GridKnotHeader, which must exist with type T.
template <class T>
T header_value(const Mesh& mesh, const char* name) {
  OpenMesh::MPropHandleT<T> h;
  if (!mesh.get_property_handle(h, name))
    throw InputError(cat("the mesh has grid knot data (", kUDegreeProperty,
                         ") but no mesh property ", name, " of the type it needs"));
  return mesh.property(h);
}

// Sets a mesh property of GridKnotHeader, made persistent if new.
template <class T>
void set_header_value(Mesh& mesh, const char* name, const T& value) {
  auto p = OpenMesh::getOrMakeProperty<void, T>(mesh, name);
  // (PropertyManager's own set_persistent and operator* do not compile for mesh properties.)
  mesh.mproperty(p.getRawProperty()).set_persistent(true);
  mesh.property(p.getRawProperty()) = value;
}

DirectionHeader read_direction_header(const Mesh& mesh, const DirectionNames& n) {
  DirectionHeader d;
  d.degree = header_value<int>(mesh, n.degree);
  if (d.degree < 1 || d.degree > kMaxDegree)
    throw InputError(cat(kHeaderWhere, ": ", n.degree, " is ", d.degree, ", not a degree in 1..",
                         kMaxDegree));
  d.periodic = header_value<bool>(mesh, n.periodic);
  d.origin = header_value<double>(mesh, n.origin);
  d.before = header_value<std::vector<double>>(mesh, n.before);
  d.after = header_value<std::vector<double>>(mesh, n.after);
  return d;
}

template <class Handle>
bool find_property(const Mesh& mesh, Handle& h, const char* name) {
  return mesh.get_property_handle(h, name);
}

void check_grid_matches(const GridTopology& g, const GridKnotHeader& k) {
  if (g.nu != k.nu || g.nv != k.nv || g.periodic_u != k.u.periodic || g.periodic_v != k.v.periodic)
    throw InputError(cat("the mesh is a ", grid_words(g.nu, g.nv, g.periodic_u, g.periodic_v),
                         " grid but its ", kHeaderWhere, " describe ",
                         grid_words(k.nu, k.nv, k.u.periodic, k.v.periodic)));
}

// The intervals carried by one direction's edges or vertices, each strip checked to be constant.
std::vector<double> strip_intervals(const Mesh& mesh, const Axis& ax, int degree) {
  const Index n = ax.points(), lines = ax.lines();
  if (degree % 2 == 1) {
    OpenMesh::EPropHandleT<double> h;
    if (!find_property(mesh, h, kEdgeIntervalProperty))
      throw InputError(cat("the mesh has knot data (", kUDegreeProperty, ") but no edge property ",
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
    throw InputError(cat("the mesh has knot data (", kUDegreeProperty, ") but no vertex property ",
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

Direction direction_from_mesh(const Mesh& mesh, const Axis& ax, const DirectionHeader& dh) {
  const Index n = ax.points();
  const Layout lay = layout(dh.degree, dh.periodic, n);
  const Index total = dh.periodic ? n : n + dh.degree;
  if (Index(dh.before.size()) != lay.lo || Index(dh.after.size()) != total - lay.hi)
    throw InputError(cat(kHeaderWhere, ": ", ax.name(), " has ", dh.before.size(), " + ",
                         dh.after.size(), " intervals beyond the boundaries, degree ", dh.degree,
                         " ", dh.periodic ? "periodic" : "open", " needs ", lay.lo, " + ",
                         total - lay.hi));
  Direction d;
  d.degree = dh.degree;
  d.periodic = dh.periodic;
  d.origin = dh.origin;
  d.intervals = dh.before;
  for (double h : strip_intervals(mesh, ax, d.degree)) d.intervals.push_back(h);
  d.intervals.insert(d.intervals.end(), dh.after.begin(), dh.after.end());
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

// With `in_place`, points are left in the mesh when its vertices are the grid's nodes in
// order and there are no weights (GridSurface::in_place tells); they are checked there.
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

// The directions of knot data `k` on the mesh's grid `g`.
void read_knots(const Mesh& mesh, const GridTopology& g, const GridKnotHeader& k, Direction& u,
                Direction& v) {
  check_grid_matches(g, k);
  u = direction_from_mesh(mesh, Axis{g, true}, k.u);
  v = direction_from_mesh(mesh, Axis{g, false}, k.v);
}

// The weights by grid node, row-major; empty for a polynomial surface.
std::vector<double> grid_weights(const Mesh& mesh, const GridTopology& g) {
  std::vector<double> weights;
  OpenMesh::VPropHandleT<double> w;
  if (!find_property(mesh, w, kWeightProperty)) return weights;
  weights.resize(std::size_t(g.nu * g.nv));
  for (Index i = 0; i < g.nu; ++i)
    for (Index j = 0; j < g.nv; ++j)
      weights[std::size_t(i * g.nv + j)] = mesh.property(w, g.node(i, j));
  return weights;
}

// `known`, if given, is the mesh's grid (as recover_grid gives it with the stored orientation).
GridSurface read_grid_surface(const Mesh& mesh, const MeshDefaults& defaults,
                              bool in_place = false, const GridTopology* known = nullptr) {
  const std::optional<GridKnotHeader> k = grid_knot_header(mesh);
  GridSurface r;
  r.grid = known ? *known
                 : recover_grid(mesh, k ? std::optional<GridOrientation>(k->corner) : std::nullopt);
  const GridTopology& g = r.grid;
  Surface& s = r.surface;
  if (k) {
    read_knots(mesh, g, *k, s.u, s.v);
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
  s.weights = grid_weights(mesh, g);
  // Multiplicities above the degree are legal output of the `grow` policy; subdivision checks
  // them against its own policy.
  validate(s, "mesh", false);
  return r;
}

}  // namespace

bool has_knot_data(const Mesh& mesh) {
  return OpenMesh::hasProperty<void, int>(mesh, kUDegreeProperty);
}

std::optional<GridKnotHeader> grid_knot_header(const Mesh& mesh) {
  if (!has_knot_data(mesh)) return std::nullopt;
  GridKnotHeader k;
  k.u = read_direction_header(mesh, kU);
  k.v = read_direction_header(mesh, kV);
  k.nu = header_value<int>(mesh, kUPointsProperty);
  k.nv = header_value<int>(mesh, kVPointsProperty);
  if (k.nu < 0 || k.nv < 0)
    throw InputError(cat(kHeaderWhere, ": a negative grid size (", k.nu, " x ", k.nv, ")"));
  k.corner = {header_value<int>(mesh, kCorner00Property), header_value<int>(mesh, kCorner10Property)};
  return k;
}

void set_grid_knot_header(Mesh& mesh, const GridKnotHeader& k) {
  constexpr Index most = std::numeric_limits<int>::max();
  if (k.nu > most || k.nv > most)
    throw InputError(cat("a grid of ", k.nu, " x ", k.nv, " points is larger than a mesh can hold"));
  for (const bool along_u : {true, false}) {
    const DirectionNames& n = along_u ? kU : kV;
    const DirectionHeader& d = along_u ? k.u : k.v;
    set_header_value(mesh, n.degree, d.degree);
    set_header_value(mesh, n.periodic, d.periodic);
    set_header_value(mesh, n.origin, d.origin);
    set_header_value(mesh, n.before, d.before);
    set_header_value(mesh, n.after, d.after);
  }
  set_header_value(mesh, kUPointsProperty, int(k.nu));
  set_header_value(mesh, kVPointsProperty, int(k.nv));
  set_header_value(mesh, kCorner00Property, k.corner.origin);
  set_header_value(mesh, kCorner10Property, k.corner.u_next);
}

std::optional<GridKnots> grid_knots(const Mesh& mesh, const GridTopology* grid) {
  const std::optional<GridKnotHeader> k = grid_knot_header(mesh);
  if (!k) return std::nullopt;
  GridKnots r;
  r.grid = grid ? *grid : recover_grid(mesh, k->corner);
  read_knots(mesh, r.grid, *k, r.u, r.v);
  // The checks of the surface that do not look at points (multiplicities are any policy's).
  validate(r.u, "mesh (u)", false);
  validate(r.v, "mesh (v)", false);
  r.weights = grid_weights(mesh, r.grid);
  return r;
}

Surface grid_surface(const Mesh& mesh, const GridTopology& grid, Direction u, Direction v,
                     std::vector<double> weights) {
  check_knots_fit(grid, u, v, weights);
  Surface s;
  s.u = std::move(u);
  s.v = std::move(v);
  s.points = grid_points(mesh, grid);
  s.weights = std::move(weights);
  validate(s, "mesh", false);
  return s;
}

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
  if (!has_knot_data(mesh)) return std::nullopt;
  return GridOrientation{header_value<int>(mesh, kCorner00Property),
                         header_value<int>(mesh, kCorner10Property)};
}

void remove_knot_data(Mesh& mesh) {
  OpenMesh::EPropHandleT<double> e;
  if (mesh.get_property_handle(e, kEdgeIntervalProperty)) mesh.remove_property(e);
  for (const char* name : {kUIntervalProperty, kVIntervalProperty, kWeightProperty}) {
    OpenMesh::VPropHandleT<double> v;
    if (mesh.get_property_handle(v, name)) mesh.remove_property(v);
  }
  for_each_header_property([&]<class T>(const char* name) {
    OpenMesh::MPropHandleT<T> m;
    if (mesh.get_property_handle(m, name)) mesh.remove_property(m);
  });
}

void make_knot_data_persistent(Mesh& mesh) {
  OpenMesh::EPropHandleT<double> e;
  if (mesh.get_property_handle(e, kEdgeIntervalProperty)) mesh.property(e).set_persistent(true);
  for (const char* name : {kUIntervalProperty, kVIntervalProperty, kWeightProperty}) {
    OpenMesh::VPropHandleT<double> v;
    if (mesh.get_property_handle(v, name)) mesh.property(v).set_persistent(true);
  }
  for_each_header_property([&]<class T>(const char* name) {
    OpenMesh::MPropHandleT<T> m;
    if (mesh.get_property_handle(m, name)) mesh.mproperty(m).set_persistent(true);
  });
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

  GridKnotHeader k;
  k.nu = g.nu;
  k.nv = g.nv;
  k.corner = g.orientation();
  for (const Axis& ax : {Axis{g, true}, Axis{g, false}}) {
    const Direction& d = ax.along_u ? u : v;
    DirectionHeader& dh = ax.along_u ? k.u : k.v;
    const Layout lay = layout(d.degree, d.periodic, ax.points());
    dh.degree = d.degree;
    dh.periodic = d.periodic;
    dh.origin = d.origin;
    dh.before.assign(d.intervals.begin(), d.intervals.begin() + lay.lo);
    dh.after.assign(d.intervals.begin() + lay.hi, d.intervals.end());
  }
  set_grid_knot_header(mesh, k);
}

}  // namespace

void set_knot_data(Mesh& mesh, const GridTopology& g, const Direction& u, const Direction& v,
                   const std::vector<double>& weights) {
  check_knots_fit(g, u, v, weights);
  remove_knot_data(mesh);
  add_knot_properties(mesh, u.degree, v.degree, !weights.empty());
  fill_knot_properties(mesh, g, u, v, weights);
}

namespace {

// surface_to_mesh, and the new mesh's grid into `grid` if given.
Mesh surface_to_grid_mesh(const Surface& s, GridTopology* grid) {
  validate(s, "surface", false);
  if (s.points.dim > 3)
    throw InputError(cat("a mesh holds 3D points, the surface has ", s.points.dim, " coordinates"));
  // The grid is the surface's own (validate checked its size against the knots).
  GridTopology g;
  Mesh mesh = build_grid_mesh(s.points, s.u.periodic, s.v.periodic, &g, [&](Mesh& m) {
    add_knot_properties(m, s.u.degree, s.v.degree, s.rational());
  });
  fill_knot_properties(mesh, g, s.u, s.v, s.weights);
  if (grid) *grid = g;
  return mesh;
}

}  // namespace

Mesh surface_to_mesh(const Surface& s) { return surface_to_grid_mesh(s, nullptr); }

Surface mesh_to_surface(const Mesh& mesh, const MeshDefaults& defaults) {
  return read_grid_surface(mesh, defaults).surface;
}

namespace {

// One level straight from the mesh's points into the new mesh's: the same steps and checks as
// subdivide() and surface_to_mesh(), without the two grids in between. (One named result, so
// that it is constructed in place: OpenMesh meshes have no move constructor.)
Mesh subdivide_in_place(const Mesh& mesh, const GridSurface& gs, const SubdivideOptions& opt,
                        GridTopology* out_grid) {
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
  if (out_grid) *out_grid = g;
  return out;
}

}  // namespace

Mesh subdivide_mesh(const Mesh& mesh, const SubdivideOptions& opt, const MeshDefaults& defaults,
                    const GridTopology* grid, GridTopology* out_grid) {
  const GridSurface gs = read_grid_surface(mesh, defaults, opt.levels == 1, grid);
  if (!gs.in_place) return surface_to_grid_mesh(subdivide(gs.surface, opt), out_grid);
  return subdivide_in_place(mesh, gs, opt, out_grid);
}

}  // namespace nurbsub
