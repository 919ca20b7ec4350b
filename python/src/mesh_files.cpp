// nurbsub.read_mesh and nurbsub.write_mesh: polygon meshes with their quad-mesh knot data (one
// interval per strip of edges, the degree) through the formats layer's document API, as the CLI
// reads and writes them: .obj (with its knot comment), .off, .ply, .om and the JSON mesh model.
#include <pybind11/stl.h>

#include <cmath>
#include <cstring>

#include <OpenMesh/Core/Utils/PropertyManager.hh>

#include "common.hpp"
#include "nurbsub/formats/knot_codec.hpp"
#include "nurbsub/mesh/sharp_features.hpp"
#include "nurbsub/quad/quad_mesh.hpp"

namespace nurbsub::python {

namespace {

std::string path_string(const py::object& path) {
  return py::str(py::module_::import("os").attr("fspath")(path));
}

// The knot data read_mesh cannot hand back: refused rather than dropped.
void check_carried(const Document& doc) {
  const Mesh& m = doc.mesh();
  if (knot_kind(m) == KnotKind::grid)
    throw py::value_error(doc.source + ": the mesh carries a grid surface's knot data; read it with "
                          "nurbsub.read, which gives the Surface");
  if (read_sharp_features(m).triangles != TriangleRule::catmark)
    throw py::value_error(doc.source + ": the mesh asks for the smooth triangle rule, which read_mesh "
                          "does not carry");
  if (!vertex_weights(m).empty())
    throw py::value_error(doc.source + ": the mesh has rational weights, which read_mesh does not "
                          "carry");
  for (double r : halfedge_ratios(m))
    if (!std::isnan(r))
      throw py::value_error(doc.source + ": the mesh has stored knot ratios, which read_mesh does "
                            "not carry");
}

py::dict read_mesh_py(const py::object& path_obj) {
  const std::string path = path_string(path_obj);
  Document doc;
  {
    py::gil_scoped_release release;
    doc = read_document(path);
  }
  if (!doc.is_mesh())
    throw py::value_error(path + ": holds a " + std::string(content_name(doc)) +
                          ", not a polygon mesh (nurbsub.read reads it)");
  check_carried(doc);
  const Mesh& m = doc.mesh();
  std::vector<double> p(3 * m.n_vertices());
  if (!p.empty()) std::memcpy(p.data(), m.points()[0].data(), p.size() * sizeof(double));
  py::dict out;
  out["points"] = owned_array(std::move(p), {py::ssize_t(m.n_vertices()), 3});
  out["faces"] = face_arrays(m);
  const bool stored = OpenMesh::hasProperty<Mesh::EdgeHandle, double>(const_cast<Mesh&>(m),
                                                                      kQuadIntervalProperty);
  out["intervals"] = stored ? strip_rows(m) : py::none();
  const std::optional<int> d = stored_degree(m);
  out["degree"] = d ? py::object(py::int_(*d)) : py::none();
  // Sharp features as subdivide_mesh's keywords take them (None where the file has none).
  const SharpFeatures f = read_sharp_features(m);
  out["boundary"] = f.boundary ? py::object(py::str(to_string(*f.boundary))) : py::none();
  py::list creases, corners;
  for (auto e : m.edges())
    if (!f.edge.empty() && f.edge[std::size_t(e.idx())] > 0) {
      const auto h = m.halfedge_handle(e, 0);
      creases.append(py::make_tuple(m.from_vertex_handle(h).idx(), m.to_vertex_handle(h).idx(),
                                    double(f.edge[std::size_t(e.idx())])));
    }
  for (auto v : m.vertices())
    if (!f.vertex.empty() && f.vertex[std::size_t(v.idx())] > 0)
      corners.append(py::make_tuple(v.idx(), double(f.vertex[std::size_t(v.idx())])));
  out["creases"] = creases.empty() ? py::object(py::none()) : py::object(creases);
  out["corners"] = corners.empty() ? py::object(py::none()) : py::object(corners);
  out["crease_method"] = f.crease_method == CreaseMethod::uniform ? py::object(py::none())
                                                                   : py::object(py::str(to_string(f.crease_method)));
  return out;
}

// A member of the mesh mapping: required ones must be there; unknown keys are refused.
py::object member(const py::object& mesh, const char* key, bool required) {
  if (!py::isinstance<py::dict>(mesh))
    throw py::type_error("write_mesh: the mesh must be a dict with 'points', 'faces' and optionally "
                         "'intervals' and 'degree' (as read_mesh returns)");
  const py::dict d = mesh.cast<py::dict>();
  if (d.contains(key)) return d[key];
  if (required) throw py::value_error(std::string("write_mesh: the mesh has no '") + key + "'");
  return py::none();
}

void write_mesh_py(const py::object& path_obj, const py::object& mesh) {
  const std::string path = path_string(path_obj);
  (void)member(mesh, "points", true);
  for (auto item : mesh.cast<py::dict>()) {
    const std::string k = py::str(item.first);
    if (k != "points" && k != "faces" && k != "intervals" && k != "degree" && k != "boundary" &&
        k != "creases" && k != "corners" && k != "crease_method")
      throw py::value_error("write_mesh: unknown key '" + k +
                            "' (known: 'points', 'faces', 'intervals', 'degree', 'boundary', "
                            "'creases', 'corners', 'crease_method')");
  }
  MeshPtr m = mesh_from_arrays(member(mesh, "points", true), member(mesh, "faces", true));
  set_interval_rows(*m, member(mesh, "intervals", false));
  set_sharp_keywords(*m, member(mesh, "creases", false), member(mesh, "corners", false),
                     member(mesh, "crease_method", false));
  const py::object boundary = member(mesh, "boundary", false);
  if (!boundary.is_none()) {
    const std::optional<BoundaryRule> rule =
        py::isinstance<py::str>(boundary) ? boundary_rule_from_string(boundary.cast<std::string>()) : std::nullopt;
    if (!rule)
      throw py::value_error("write_mesh: 'boundary' must be None or one of 'clamped', 'edge-only', "
                            "'edge-and-corner', got " + std::string(py::repr(boundary)));
    SharpFeatures f = read_sharp_features(*m);
    f.boundary = rule;
    write_sharp_features(*m, std::move(f));
  }
  const py::object degree = member(mesh, "degree", false);
  if (!degree.is_none()) {
    if (!py::isinstance<py::int_>(degree))
      throw py::type_error("write_mesh: 'degree' must be None or an int");
    const int d = degree.cast<int>();
    if (d < 1 || d > kMaxDegree)
      throw py::value_error("write_mesh: degree " + std::to_string(d) + " is outside 1.." +
                            std::to_string(kMaxDegree));
    set_degree(*m, d);
  }
  // The quad path's checks of the knot data (finite, non-negative, constant along each strip).
  (void)read_edge_knots(*m, topology_from_mesh(*m));
  const Document doc{Format::om, m, path};
  py::gil_scoped_release release;
  write_document(path, doc);
}

}  // namespace

void bind_mesh_files(py::module_& m) {
  m.def("read_mesh", &read_mesh_py, py::arg("path"),
        R"(Reads a polygon mesh with its knot data, as the CLI does: .obj (polygons, with the knot
comment), .off, .ply, .om or a JSON mesh model. Returns a dict: "points" ((n, 3) float64),
"faces" ((m, k) int64 when every face has k corners, else a list of index arrays), "intervals"
(one row (i, j, h) per strip of edges: its edge of lowest index and the strip's interval, as
subdivide_mesh takes and returns them; None when the file stores none), "degree" (an int, or
None when the file stores none), and the sharp features as subdivide_mesh's keywords take them:
"boundary" (its rule, or None), "creases" (rows (i, j, sharpness), or None), "corners" (rows
(vertex, sharpness), or None), "crease_method" ("chaikin", or None for uniform). Raises OSError if the file cannot be read, ValueError if it is
malformed, holds a curve or surface model, or carries data the dict cannot hold (a grid
surface's knot data: use nurbsub.read; rational weights; stored knot ratios; the smooth triangle
rule).)");
  m.def("write_mesh", &write_mesh_py, py::arg("path"), py::arg("mesh"),
        R"(Writes a polygon mesh with its knot data, the format chosen by the extension as the CLI
chooses it: .obj, .off, .ply, .om or .json (the JSON mesh model). `mesh` is a dict as read_mesh
returns: "points" and "faces" (required; checked as the CLI checks a face list), "intervals"
(rows (i, j, h): the strip through edge (i, j) gets h, other strips 1; None or absent: no
intervals stored), "degree" (None or absent: none stored) and "boundary", "creases", "corners",
"crease_method" (as read_mesh gives them; None or absent: none), written as quad-mesh knot data:
the CLI subdivides the file as subdivide_mesh subdivides the same arrays, except for a structured
grid written with intervals or a degree, which the CLI then takes through the quad-mesh path
(write a grid's knots as a Surface with write()). Written atomically: a temporary file renamed
into place.)");
}

}  // namespace nurbsub::python
