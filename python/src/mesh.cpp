// nurbsub.subdivide_mesh: a quad mesh given as arrays, knot intervals per strip of edges, over
// the mesh layer's grid path (recover_grid, set_knot_data, subdivide_mesh). Grid meshes only
// until the quad layer (issue 11) lands; then this file calls it for any quad mesh and takes
// `ev_rule`.
#include <pybind11/stl.h>

#include <map>
#include <memory>

#include "common.hpp"
#include "nurbsub/kernel/errors.hpp"
#include "nurbsub/mesh/grid_mesh.hpp"
#include "nurbsub/mesh/knot_properties.hpp"
#include "nurbsub/mesh/mesh_build.hpp"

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

std::unique_ptr<Mesh> build_mesh(const InArray<double>& pts, const InArray<std::int64_t>& faces) {
  auto mesh = std::make_unique<Mesh>();
  const Index nv = Index(pts.shape[0]);
  for (Index k = 0; k < nv; ++k) mesh->add_vertex(Mesh::Point(pts.data[3 * k], pts.data[3 * k + 1], pts.data[3 * k + 2]));
  QuietOpenMeshErrors quiet;  // our message names the face
  std::vector<Mesh::VertexHandle> corners(4);
  for (py::ssize_t f = 0; f < faces.shape[0]; ++f) {
    for (int c = 0; c < 4; ++c) {
      const std::int64_t v = faces.data[4 * f + c];
      if (v < 0 || v >= nv)
        throw InputError("face " + std::to_string(f) + ": vertex index " + std::to_string(v) +
                         " is out of range (" + std::to_string(nv) + " points)");
      corners[std::size_t(c)] = Mesh::VertexHandle(int(v));
    }
    if (!mesh->add_face(corners).is_valid())
      throw InputError("face " + std::to_string(f) +
                       ": cannot be added (a repeated vertex, a non-manifold edge or an orientation "
                       "that disagrees with its neighbours)");
  }
  return mesh;
}

py::tuple subdivide_mesh_py(const py::object& points, const py::object& faces, const py::object& intervals,
                            int degree, int levels, const py::object& ev_rule, double ratio,
                            const std::string& multiplicity) {
  if (!ev_rule.is_none())
    throw py::value_error("ev_rule: extraordinary-vertex rules need the quad-mesh layer (issue 11), "
                          "which is not built yet; grid meshes take no rule (ev_rule=None)");
  if (levels < 0) throw py::value_error("levels must be 0 or more, got " + std::to_string(levels));
  if (degree < 1 || degree > kMaxDegree)
    throw py::value_error("degree " + std::to_string(degree) + " is outside 1.." + std::to_string(kMaxDegree));
  InArray<double> pts = in_float64(points, "points", 2);
  if (pts.shape[1] != 3) throw py::value_error("points: expected shape (n, 3)");
  InArray<std::int64_t> fs = in_int64(faces, "faces", 2);
  if (fs.shape[1] != 4) throw py::value_error("faces: expected shape (m, 4): quads, four vertex indices each");

  std::unique_ptr<Mesh> mesh = build_mesh(pts, fs);
  const GridTopology grid = recover_grid(*mesh, std::nullopt, LinkCheck::trusted);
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
    const NodeIndex at(grid, mesh->n_vertices());
    std::map<std::pair<int, Index>, double> set;  // (direction, strip) -> interval
    for (py::ssize_t r = 0; r < (rows.size() > 0 ? rows.shape[0] : 0); ++r) {
      const double fi = rows.data[3 * r], fj = rows.data[3 * r + 1], h = rows.data[3 * r + 2];
      const std::string row = "intervals row " + std::to_string(r);
      if (fi != std::floor(fi) || fj != std::floor(fj) || fi < 0 || fj < 0 ||
          fi >= double(mesh->n_vertices()) || fj >= double(mesh->n_vertices()))
        throw py::value_error(row + ": i and j must be vertex indices");
      auto [pi, pj] = at.of[std::size_t(fi)];
      auto [qi, qj] = at.of[std::size_t(fj)];
      Index a = -1;
      int dir = -1;
      if (pj == qj && (a = step(pi, qi, grid.nu, grid.periodic_u)) >= 0) dir = 0;
      else if (pi == qi && (a = step(pj, qj, grid.nv, grid.periodic_v)) >= 0) dir = 1;
      if (dir < 0)
        throw py::value_error(row + ": vertices " + std::to_string(std::int64_t(fi)) + " and " +
                              std::to_string(std::int64_t(fj)) + " share no edge");
      auto [it, fresh] = set.emplace(std::make_pair(dir, a), h);
      if (!fresh && !(it->second == h))
        throw py::value_error(row + ": the strip through edge (" + std::to_string(std::int64_t(fi)) + ", " +
                              std::to_string(std::int64_t(fj)) + ") already has interval " +
                              std::to_string(it->second));
      Direction& d = dir == 0 ? u : v;
      d.intervals[std::size_t(strip_interval(d, a))] = h;
    }
  }
  validate(u, "intervals along u");
  validate(v, "intervals along v");
  set_knot_data(*mesh, grid, u, v, {});

  SubdivideOptions opt;
  opt.levels = levels;
  opt.level = level_options(ratio, multiplicity, "three-point");
  MeshDefaults defaults;
  defaults.degree_u = defaults.degree_v = degree;
  std::shared_ptr<Mesh> out;
  {
    py::gil_scoped_release release;
    out = std::make_shared<Mesh>(subdivide_mesh(*mesh, opt, defaults));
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
        py::arg("multiplicity") = "preserve",
        R"(Subdivides a quad mesh given as arrays; returns (points, faces, intervals).

points: (n, 3) vertex positions; faces: (m, 4) vertex indices of each quad, consistently
oriented. The mesh must be one structured grid for now (a rectangle, a tube or a torus; any quad
mesh once the quad layer lands). intervals: rows (i, j, h), each giving the strip of parallel
edges through the edge between vertices i and j the knot interval h (odd degrees; strips not
named: uniform, 1, with clamped open sides). ev_rule: must be None until extraordinary
vertices are supported.

Returns the new points ((N, 3), a read-only view of the new mesh's own storage), faces ((M, 4),
int64) and intervals (one row (i, j, h) per strip, odd degrees; empty for even degrees).)");
}

}  // namespace nurbsub::python
