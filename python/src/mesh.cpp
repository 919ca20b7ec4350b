// nurbsub.subdivide_mesh: a mesh given as arrays, knot intervals per strip of edges. The arrays
// are checked by the mesh builder the JSON mesh reader uses (mesh_from_polygons) before any other
// OpenMesh call, the job by the pipeline's resource check (check_resources), and the path chosen
// as the CLI chooses it (mesh_path): a structured grid (a rectangle, a tube, a torus) takes the
// mesh layer's grid path (set_knot_data, subdivide_mesh); any other polygon mesh the quad layer's
// path (subdivide_quad_mesh) with its extraordinary-vertex rule.
#include <pybind11/stl.h>

#include <cmath>
#include <limits>
#include <map>
#include <memory>

#include "common.hpp"
#include "nurbsub/kernel/errors.hpp"
#include "nurbsub/mesh/grid_mesh.hpp"
#include "nurbsub/mesh/knot_properties.hpp"
#include "nurbsub/mesh/mesh_build.hpp"
#include "nurbsub/mesh/sharp_features.hpp"
#include "nurbsub/quad/quad_level.hpp"
#include "nurbsub/quad/quad_mesh.hpp"
#include "nurbsub/resources/resources.hpp"

namespace nurbsub::python {

namespace {

static_assert(sizeof(Mesh::Point) == 3 * sizeof(double), "OpenMesh points are 3 packed doubles");

// Grid position of every vertex.
struct NodeIndex {
  std::vector<std::pair<Index, Index>> of;  // by vertex index
  explicit NodeIndex(const GridTopology& g, std::size_t vertices) : of(vertices, {-1, -1}) {
    for (Index i = 0; i < g.nu; ++i)
      for (Index j = 0; j < g.nv; ++j) of[std::size_t(g.node(i, j).idx())] = {i, j};
  }
};

// Which full-vector interval an edge's strip carries: the edge from node a to a + 1 of an
// odd-degree direction (d = 2m + 1) carries interval a + m + 1 (open) or a (periodic).
Index strip_interval(const Direction& d, Index a) { return d.periodic ? a : a + (d.degree - 1) / 2 + 1; }

// The edge (node a -> a + 1 along one direction) between two nodes p and q, if they are
// neighbours along it: returns a, or -1.
Index step(Index p, Index q, Index n, bool periodic) {
  if (q == p + 1) return p;
  if (p == q + 1) return q;
  if (periodic && n > 2 && ((p == n - 1 && q == 0) || (q == n - 1 && p == 0))) return n - 1;
  return -1;
}

// Row r (i, j, h) of an `intervals` array (rows of 3 checked by the caller), i and j checked to
// be vertex indices; `where` names the row for messages.
struct IntervalRow {
  int i, j;
  double h;
  std::string where;
};
IntervalRow interval_row(const InArray<double>& rows, py::ssize_t r, std::size_t n_vertices) {
  const double fi = rows.data[3 * r], fj = rows.data[3 * r + 1], h = rows.data[3 * r + 2];
  std::string row = "intervals row " + std::to_string(r);
  if (fi != std::floor(fi) || fj != std::floor(fj) || fi < 0 || fj < 0 ||
      fi >= double(n_vertices) || fj >= double(n_vertices))
    throw py::value_error(row + ": i and j must be vertex indices");
  return {int(fi), int(fj), h, std::move(row)};
}

// Faces as given: an (m, k) integer array, or a sequence of index sequences of any lengths
// (which numpy cannot make one rectangular array of). Only converted here: mesh_from_polygons
// checks them.
std::vector<std::vector<int>> face_lists(const py::object& faces) {
  std::vector<std::vector<int>> out;
  auto add = [&](const std::int64_t* c, py::ssize_t k) {
    std::vector<int> f;
    for (py::ssize_t j = 0; j < k; ++j) {
      if (c[j] < std::numeric_limits<int>::min() || c[j] > std::numeric_limits<int>::max())
        throw InputError("face " + std::to_string(out.size()) + ": vertex index " +
                         std::to_string(c[j]) + " is out of range");
      f.push_back(int(c[j]));
    }
    out.push_back(std::move(f));
  };
  std::optional<InArray<std::int64_t>> rect;
  try {
    rect = in_int64(faces, "faces", 2);
  } catch (const py::error_already_set&) {
    rect.reset();  // ragged: face by face below
  }
  if (rect) {
    const py::ssize_t k = rect->shape[1];
    for (py::ssize_t f = 0; f < rect->shape[0]; ++f) add(rect->data + k * f, k);
    return out;
  }
  if (!py::isinstance<py::sequence>(faces) || py::isinstance<py::str>(faces))
    throw py::type_error("faces: expected an (m, k) integer array or a sequence of index sequences");
  for (py::handle f : faces) {
    const InArray<std::int64_t> c = in_int64(f, "faces[" + std::to_string(out.size()) + "]", 1);
    add(c.data, c.shape[0]);
  }
  return out;
}

}  // namespace

MeshPtr mesh_from_arrays(const py::object& points, const py::object& faces) {
  const InArray<double> pts = in_float64(points, "points", 2);
  if (pts.shape[1] != 3)
    throw py::value_error("points: expected shape (n, 3), got (" + std::to_string(pts.shape[0]) +
                          ", " + std::to_string(pts.shape[1]) + ")");
  std::vector<std::array<double, 3>> p(std::size_t(pts.shape[0]));
  for (std::size_t k = 0; k < p.size(); ++k) p[k] = {pts.data[3 * k], pts.data[3 * k + 1], pts.data[3 * k + 2]};
  const std::vector<std::vector<int>> polygons = face_lists(faces);
  return MeshPtr(new Mesh(mesh_from_polygons(p, polygons)));  // in place: OpenMesh meshes do not move
}

void set_interval_rows(Mesh& mesh, const py::object& intervals) {
  if (intervals.is_none()) return;
  const InArray<double> rows = in_float64(intervals, "intervals", 2);
  if (rows.shape[1] != 3 && rows.shape[0] > 0) throw py::value_error("intervals: expected rows (i, j, h)");
  const PolyTopology t = topology_from_mesh(mesh);
  const Strips strips = find_strips(t);
  std::vector<double> per_strip(std::size_t(strips.count), 1.0);
  std::vector<py::ssize_t> set_by(std::size_t(strips.count), -1);
  for (py::ssize_t r = 0; r < rows.shape[0]; ++r) {
    const auto [i, j, h, row] = interval_row(rows, r, mesh.n_vertices());
    const auto he = mesh.find_halfedge(Mesh::VertexHandle(i), Mesh::VertexHandle(j));
    if (!he.is_valid())
      throw py::value_error(row + ": vertices " + std::to_string(i) + " and " + std::to_string(j) +
                            " share no edge");
    const Index st = strips.of_edge[std::size_t(mesh.edge_handle(he).idx())];
    if (set_by[std::size_t(st)] >= 0 && !(per_strip[std::size_t(st)] == h))
      throw py::value_error(row + ": the strip through edge (" + std::to_string(i) + ", " +
                            std::to_string(j) + ") already has interval " +
                            std::to_string(per_strip[std::size_t(st)]) + " (row " +
                            std::to_string(set_by[std::size_t(st)]) + ")");
    per_strip[std::size_t(st)] = h;
    set_by[std::size_t(st)] = r;
  }
  std::vector<double> per_edge(mesh.n_edges());
  for (std::size_t e = 0; e < per_edge.size(); ++e) per_edge[e] = per_strip[std::size_t(strips.of_edge[e])];
  set_edge_intervals(mesh, per_edge);
}

py::object face_arrays(const Mesh& mesh) {
  bool same = mesh.n_faces() > 0;
  const std::size_t k = same ? mesh.valence(Mesh::FaceHandle(0)) : 0;
  for (auto fh : mesh.faces()) same = same && mesh.valence(fh) == k;
  if (same) {
    std::vector<std::int64_t> f;
    f.reserve(mesh.n_faces() * k);
    for (auto fh : mesh.faces())
      for (auto vh : mesh.fv_range(fh)) f.push_back(vh.idx());
    return owned_array(std::move(f), {py::ssize_t(mesh.n_faces()), py::ssize_t(k)});
  }
  py::list l;
  for (auto fh : mesh.faces()) {
    std::vector<std::int64_t> f;
    for (auto vh : mesh.fv_range(fh)) f.push_back(vh.idx());
    const py::ssize_t n = py::ssize_t(f.size());
    l.append(owned_array(std::move(f), {n}));
  }
  return l;
}

py::object strip_rows(const Mesh& mesh) {
  const PolyTopology t = topology_from_mesh(mesh);
  const Strips strips = find_strips(t);
  const std::vector<double> iv = edge_intervals(mesh);
  std::vector<double> rows;
  for (Index st = 0; st < strips.count; ++st) {
    const Index e = strips.first_edge[std::size_t(st)], h = t.edge_halfedge[std::size_t(e)];
    rows.insert(rows.end(), {double(t.from[std::size_t(h)]), double(t.to(h)), iv[std::size_t(e)]});
  }
  const py::ssize_t nrows = py::ssize_t(rows.size() / 3);
  return owned_array(std::move(rows), {nrows, 3});
}

std::shared_ptr<const EvRule> ev_rule_arg(const py::object& ev_rule) {
  if (ev_rule.is_none()) return nullptr;
  if (!py::isinstance<py::str>(ev_rule))
    throw py::type_error("ev_rule: expected None or one of 'unmodified', 'catmull-clark', "
                         "'bounded-curvature', got " +
                         std::string(py::str(py::type::of(ev_rule).attr("__name__"))) + " " +
                         std::string(py::repr(ev_rule)));
  return ev_rule_from_string(ev_rule.cast<std::string>());
}

namespace {

// The type name and repr of an argument, for messages.
std::string got(const py::handle& x) {
  return std::string(py::str(py::type::of(x).attr("__name__"))) + " " + std::string(py::repr(x));
}

// A rule by name: None gives nullopt; TypeError for anything but None or a str, ValueError for
// an unknown name (`names`: the known ones, for the message).
template <class Rule>
std::optional<Rule> rule_arg(const py::object& x, const char* what, const char* names,
                             std::optional<Rule> (*from_string)(const std::string&)) {
  if (x.is_none()) return std::nullopt;
  if (!py::isinstance<py::str>(x))
    throw py::type_error(std::string(what) + ": expected None or one of " + names + ", got " + got(x));
  const std::optional<Rule> r = from_string(x.cast<std::string>());
  if (!r) throw py::value_error(std::string(what) + ": expected one of " + names + ", got " + std::string(py::repr(x)));
  return r;
}

// A sharpness value of row `row`: a number, 0 or more (kInfiniteSharpness or more: infinitely
// sharp), stored as the single-precision float OpenSubdiv uses.
float sharpness_value(const py::handle& x, const std::string& row) {
  if (!py::isinstance<py::float_>(x) && !py::isinstance<py::int_>(x) && !py::hasattr(x, "__float__"))
    throw py::type_error(row + ": the sharpness must be a number, got " + got(x));
  const double s = x.cast<double>();
  if (!(s >= 0) || std::isinf(s))
    throw py::value_error(row + ": the sharpness must be a finite number 0 or more (" +
                          std::to_string(int(kInfiniteSharpness)) + " or more: infinitely sharp), got " +
                          std::string(py::repr(x)));
  return float(s);
}

// A row of `creases` or `corners`: a sequence of `n` items.
py::sequence row_of(const py::handle& x, const std::string& row, std::size_t n, const char* shape) {
  if (!py::isinstance<py::sequence>(x) || py::isinstance<py::str>(x) || py::len(x) != n)
    throw py::value_error(row + ": expected " + shape + ", got " + std::string(py::repr(x)));
  return py::reinterpret_borrow<py::sequence>(x);
}

// A vertex index of row `row`.
int vertex_value(const py::handle& x, const std::string& row, std::size_t n_vertices) {
  if (!py::isinstance<py::int_>(x) && !py::hasattr(x, "__index__"))
    throw py::type_error(row + ": a vertex index must be an int, got " + got(x));
  const long long v = x.cast<long long>();
  if (v < 0 || v >= (long long)n_vertices)
    throw py::value_error(row + ": vertex " + std::to_string(v) + " is not a vertex of the mesh (0 to " +
                          std::to_string((long long)n_vertices - 1) + ")");
  return int(v);
}

}  // namespace

// The keywords creases=[(i, j, s), ...], corners=[(v, s), ...] and crease_method= as the
// mesh's sharp features (sharp_features.hpp; nothing written when all are None).
void set_sharp_keywords(Mesh& mesh, const py::object& creases, const py::object& corners,
                        const py::object& crease_method) {
  const std::optional<CreaseMethod> method =
      rule_arg<CreaseMethod>(crease_method, "crease_method", "'uniform', 'chaikin'", &crease_method_from_string);
  if (creases.is_none() && corners.is_none() && !method) return;
  SharpFeatures f = read_sharp_features(mesh);
  if (method) f.crease_method = *method;
  auto rows = [](const py::object& x, const char* what) {
    if (!py::isinstance<py::sequence>(x) || py::isinstance<py::str>(x))
      throw py::type_error(std::string(what) + ": expected None or a sequence of rows, got " + got(x));
    return py::reinterpret_borrow<py::sequence>(x);
  };
  if (!creases.is_none()) {
    f.edge.assign(mesh.n_edges(), 0.0f);
    std::size_t k = 0;
    for (py::handle r : rows(creases, "creases")) {
      const std::string row = "creases[" + std::to_string(k++) + "]";
      const py::sequence c = row_of(r, row, 3, "(i, j, sharpness)");
      const int i = vertex_value(c[0], row, mesh.n_vertices()), j = vertex_value(c[1], row, mesh.n_vertices());
      const auto he = mesh.find_halfedge(Mesh::VertexHandle(i), Mesh::VertexHandle(j));
      if (!he.is_valid())
        throw py::value_error(row + ": vertices " + std::to_string(i) + " and " + std::to_string(j) +
                              " share no edge");
      f.edge[std::size_t(mesh.edge_handle(he).idx())] = sharpness_value(c[2], row);
    }
  }
  if (!corners.is_none()) {
    f.vertex.assign(mesh.n_vertices(), 0.0f);
    std::size_t k = 0;
    for (py::handle r : rows(corners, "corners")) {
      const std::string row = "corners[" + std::to_string(k++) + "]";
      const py::sequence c = row_of(r, row, 2, "(vertex, sharpness)");
      const int v = vertex_value(c[0], row, mesh.n_vertices());
      f.vertex[std::size_t(v)] = sharpness_value(c[1], row);
    }
  }
  write_sharp_features(mesh, f);
}

namespace {

// The quad-mesh path: any polygon mesh, strip intervals by edge, the EV rule by name.
py::tuple subdivide_quad_py(Document& doc, const py::object& intervals, const MeshDefaults& defaults,
                            int levels, const py::object& ev_rule, double ratio, const std::string& multiplicity,
                            const std::optional<double>& max_points) {
  const int degree = defaults.degree_u;
  if (multiplicity != "preserve")
    throw py::value_error("multiplicity: the quad-mesh path (meshes that are not structured grids) "
                          "has no zero intervals, so only 'preserve' applies");
  Mesh& mesh = *std::get<MeshPtr>(doc.content);
  set_interval_rows(mesh, intervals);
  QuadOptions opt;
  opt.levels = levels;
  opt.degree = degree;
  opt.ratio = ratio;
  opt.ev_rule = ev_rule_arg(ev_rule);
  opt.boundary = defaults.boundary;
  check_quad_input(doc, defaults);
  check_resources(doc, levels, max_points, defaults, MeshPath::quad, kMaxPointsName);
  std::shared_ptr<Mesh> out;
  {
    py::gil_scoped_release release;
    out = std::make_shared<Mesh>(subdivide_quad_mesh(mesh, opt));
  }
  // Faces: an (M, 4) array when every face is a quad (odd degree), else a list of arrays (the
  // even-degree dual scheme has an n-gon around each extraordinary vertex of valence n).
  // Intervals: one row per strip, its edge of lowest index and the strip's interval.
  py::object faces = face_arrays(*out), rows = strip_rows(*out);
  const py::ssize_t np_ = py::ssize_t(out->n_vertices());
  const double* data = out->points()[0].data();
  return py::make_tuple(shared_array(out, data, {np_, 3}, false), faces, rows);
}

// The grid path: the rows' intervals on the grid's full vectors.
void set_grid_intervals(Mesh& mesh, const GridTopology& grid, const py::object& intervals, int degree) {
  // The defaults of a mesh without knot data: uniform, clamped open sides.
  Direction u = Direction::uniform(degree, grid.nu, grid.periodic_u, true);
  Direction v = Direction::uniform(degree, grid.nv, grid.periodic_v, true);
  if (!intervals.is_none()) {
    InArray<double> rows = in_float64(intervals, "intervals", 2);
    if (rows.size() > 0 && rows.shape[1] != 3)
      throw py::value_error("intervals: expected rows (i, j, h)");
    if (rows.size() > 0 && degree % 2 == 0)
      throw py::value_error("intervals: edge intervals are for odd degrees; an even-degree grid keeps "
                            "its intervals on vertex rows, which this function does not take yet");
    const NodeIndex at(grid, mesh.n_vertices());
    std::map<std::pair<int, Index>, double> set;  // (direction, strip) -> interval
    for (py::ssize_t r = 0; r < (rows.size() > 0 ? rows.shape[0] : 0); ++r) {
      const auto [fi, fj, h, row] = interval_row(rows, r, mesh.n_vertices());
      auto [pi, pj] = at.of[std::size_t(fi)];
      auto [qi, qj] = at.of[std::size_t(fj)];
      Index a = -1;
      int dir = -1;
      if (pj == qj && (a = step(pi, qi, grid.nu, grid.periodic_u)) >= 0) dir = 0;
      else if (pi == qi && (a = step(pj, qj, grid.nv, grid.periodic_v)) >= 0) dir = 1;
      if (dir < 0)
        throw py::value_error(row + ": vertices " + std::to_string(fi) + " and " +
                              std::to_string(fj) + " share no edge");
      auto [it, fresh] = set.emplace(std::make_pair(dir, a), h);
      if (!fresh && !(it->second == h))
        throw py::value_error(row + ": the strip through edge (" + std::to_string(fi) + ", " +
                              std::to_string(fj) + ") already has interval " +
                              std::to_string(it->second));
      Direction& d = dir == 0 ? u : v;
      d.intervals[std::size_t(strip_interval(d, a))] = h;
    }
  }
  validate(u, "intervals along u");
  validate(v, "intervals along v");
  set_knot_data(mesh, grid, u, v, {});
}

py::tuple subdivide_mesh_py(const py::object& points, const py::object& faces, const py::object& intervals,
                            int degree, int levels, const py::object& ev_rule, double ratio,
                            const std::string& multiplicity, const py::object& max_points_arg,
                            const py::object& boundary, const py::object& creases, const py::object& corners,
                            const py::object& crease_method) {
  if (levels < 0) throw py::value_error("levels must be 0 or more, got " + std::to_string(levels));
  if (degree < 1 || degree > kMaxDegree)
    throw py::value_error("degree " + std::to_string(degree) + " is outside 1.." + std::to_string(kMaxDegree));
  (void)ev_rule_arg(ev_rule);  // a known name, before any work
  MeshDefaults defaults;
  defaults.degree_u = defaults.degree_v = degree;
  defaults.boundary = rule_arg<BoundaryRule>(boundary, "boundary", "'clamped', 'edge-only', 'edge-and-corner'",
                                             &boundary_rule_from_string);
  const std::optional<double> max_points = max_points_value(max_points_arg);
  const LevelOptions level = level_options(ratio, multiplicity, "three-point");
  // The CLI's checks of a face list (the JSON mesh reader's), before any other OpenMesh call.
  Document doc{Format::om, mesh_from_arrays(points, faces), "subdivide_mesh"};
  Mesh& mesh = *std::get<MeshPtr>(doc.content);
  set_sharp_keywords(mesh, creases, corners, crease_method);
  if (!intervals.is_none() && !defaults.boundary) {
    // Intervals are knot data: the rule is the one boundary_rule_of gives the mesh with them (as
    // the CLI takes a file that carries knot data), asked for explicitly from here on so that
    // the path and the level agree.
    set_interval_rows(mesh, intervals);
    defaults.boundary = boundary_rule_of(mesh, std::nullopt, degree);
    OpenMesh::EPropHandleT<double> h;
    if (mesh.get_property_handle(h, kQuadIntervalProperty)) mesh.remove_property(h);
  }
  // A structured grid of quads whose boundary is clamped (or that is closed), without sharp
  // features, takes the grid path; anything else the quad-mesh path.
  if (mesh_path(doc, defaults) == MeshPath::quad)
    return subdivide_quad_py(doc, intervals, defaults, levels, ev_rule, ratio, multiplicity, max_points);
  const GridTopology grid = *doc.grid;
  set_grid_intervals(mesh, grid, intervals, degree);
  doc.grid.reset();  // as the knot data stores it
  SubdivideOptions opt;
  opt.levels = levels;
  opt.level = level;
  check_resources(doc, levels, max_points, defaults, MeshPath::grid, kMaxPointsName);
  std::shared_ptr<Mesh> out;
  {
    py::gil_scoped_release release;
    out = std::make_shared<Mesh>(subdivide_mesh(mesh, opt, defaults));
  }

  // Faces, corners in the mesh's order.
  std::vector<std::int64_t> f;
  f.reserve(out->n_faces() * 4);
  for (auto fh : out->faces())
    for (auto vh : out->fv_range(fh)) f.push_back(vh.idx());
  // One row per strip of an odd-degree direction: a representative edge and its interval.
  const GridTopology g = recover_grid(*out, stored_orientation(*out), LinkCheck::trusted);
  const Surface s = mesh_to_surface(*out, defaults);
  std::vector<double> iv;
  if (degree % 2 == 1) {
    for (Index a = 0; a < g.cells_u(); ++a)
      iv.insert(iv.end(), {double(g.node(a, 0).idx()), double(g.node((a + 1) % g.nu, 0).idx()),
                           s.u.intervals[std::size_t(strip_interval(s.u, a))]});
    for (Index b = 0; b < g.cells_v(); ++b)
      iv.insert(iv.end(), {double(g.node(0, b).idx()), double(g.node(0, (b + 1) % g.nv).idx()),
                           s.v.intervals[std::size_t(strip_interval(s.v, b))]});
  }
  const py::ssize_t nf = py::ssize_t(out->n_faces()), nrows = py::ssize_t(iv.size() / 3);
  const py::ssize_t np_ = py::ssize_t(out->n_vertices());
  const double* data = out->points()[0].data();
  return py::make_tuple(shared_array(out, data, {np_, 3}, false),
                        owned_array(std::move(f), {nf, 4}), owned_array(std::move(iv), {nrows, 3}));
}

}  // namespace

void bind_mesh(py::module_& m) {
  m.def("subdivide_mesh", &subdivide_mesh_py, py::arg("points"), py::arg("faces"),
        py::arg("intervals") = py::none(), py::arg("degree") = 3, py::arg("levels") = 1,
        py::arg("ev_rule") = py::none(), py::kw_only(), py::arg("ratio") = 0.5,
        py::arg("multiplicity") = "preserve", py::arg("max_points") = py::none(),
        py::arg("boundary") = py::none(), py::arg("creases") = py::none(), py::arg("corners") = py::none(),
        py::arg("crease_method") = py::none(),
        R"(Subdivides a mesh given as arrays; returns (points, faces, intervals).

points: (n, 3) vertex positions; faces: (m, k) vertex indices of each face, or a list of index
lists of any lengths, consistently oriented; both checked as the CLI checks a file's face list
(ValueError naming the face, edge or vertex). A structured quad grid (a rectangle, a tube or a
torus) takes the grid path; any other polygon mesh (extraordinary vertices, faces that are not
quads, closed or with a boundary) the quad-mesh path, whose first level makes every face a quad.
intervals: rows (i, j, h), each giving the strip of edges through the edge between vertices i
and j the knot interval h (odd degrees on grids; strips not named: 1; none given: uniform, grids
with clamped open sides). ev_rule: the rule at extraordinary vertices ("unmodified",
"catmull-clark", "bounded-curvature"; default catmull-clark at degree 3, unmodified otherwise).
ratio and multiplicity as for Curve.subdivide (the quad-mesh path takes "preserve" only).
max_points: the limit on the result's control points, as the CLI's --max-points (None: what
fits in the memory available); a job above it raises MemoryError before any work.
boundary: how an open boundary is subdivided, as the CLI's --boundary: "clamped" (B-spline
ends), "edge-only" (boundary edges infinitely sharp, as OpenSubdiv, Blender and MeshLab) or
"edge-and-corner" (and every boundary vertex of two edges a corner); None: edge-only for a mesh
without intervals at an odd degree, else clamped (given intervals are knot data). Only a clamped
(or closed) structured grid takes the grid path; edge-only and edge-and-corner are for odd degrees.
creases: rows (i, j, s), the edge between vertices i and j gets sharpness s (0 smooth, s > 0
sharp for s levels, 10 or more infinitely sharp); corners: rows (v, s), vertex v gets sharpness
s; crease_method: "uniform" (default: s - 1 per level) or "chaikin", as OpenSubdiv's. A mesh
with sharp features takes the quad-mesh path (odd degrees). An unknown name, a vertex out of
range, two vertices that share no edge or a negative sharpness raise ValueError naming the row.

Returns the new points ((N, 3), a read-only view of the new mesh's own storage), faces ((M, 4)
int64, or a list of index arrays when not every face is a quad) and intervals (one row
(i, j, h) per strip, odd degrees; empty for even-degree grids; uniform knots on the quad path
are stored as none and come back as 1).)");
}

}  // namespace nurbsub::python
