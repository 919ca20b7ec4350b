// nurbsub.read and nurbsub.write over the formats layer's document API (documents.hpp): every
// format the CLI reads and writes, chosen by extension as the CLI chooses it. This is the one
// file that knows that API, so that it is easy to follow when the API changes.
#include <pybind11/stl.h>

#include "common.hpp"
#include "nurbsub/formats/documents.hpp"

namespace nurbsub::python {

namespace {
// A path given as str or os.PathLike (pathlib.Path), as a string.
std::string path_string(const py::object& path) {
  return py::str(py::module_::import("os").attr("fspath")(path));
}
}  // namespace

void bind_documents(py::module_& m) {
  m.def(
      "read",
      [](const py::object& path_obj, int degree, std::optional<int> degree_u, std::optional<int> degree_v) {
        const std::string path = path_string(path_obj);
        MeshDefaults defaults;
        defaults.degree_u = degree_u.value_or(degree);
        defaults.degree_v = degree_v.value_or(degree);
        Surface surface;
        {
          py::gil_scoped_release release;
          Document doc = read_document(path);
          if (doc.is_curve()) {
            py::gil_scoped_acquire hold;
            return py::cast(std::get<Curve>(std::move(doc.content)));
          }
          surface = document_surface(doc, defaults);
        }
        return py::cast(std::move(surface));
      },
      py::arg("path"), py::arg("degree") = 3, py::kw_only(), py::arg("degree_u") = py::none(),
      py::arg("degree_v") = py::none(),
      R"(Reads a curve or surface file, as the CLI does: .json, .obj (free-form geometry, or a quad
grid mesh), .off, .om, .ply, .step/.stp, .iges/.igs (the file's only B-spline surface, else its
only B-spline curve). Meshes are read as Surfaces; those without knot data get uniform
intervals of `degree` (or degree_u / degree_v) with clamped open sides. Returns a Curve or a
Surface. Raises OSError if the file cannot be read, ValueError if it is malformed.)");
  m.def(
      "write",
      [](const py::object& model, const py::object& path_obj, std::optional<bool> freeform,
         const std::vector<Curve>& levels) {
        const std::string path = path_string(path_obj);
        Document doc;
        doc.source = path;
        if (py::isinstance<Curve>(model))
          doc.content = model.cast<Curve>();
        else if (py::isinstance<Surface>(model))
          doc.content = model.cast<Surface>();
        else
          throw py::type_error("write: the model must be a nurbsub.Curve or nurbsub.Surface");
        // .obj: OBJ free-form geometry, as the CLI writes models; freeform=False writes a
        // surface's control net as a polygon mesh (the CLI's --polygon-mesh).
        WriteOptions opt;
        opt.polygon_mesh = freeform.has_value() && !*freeform;
        opt.levels = levels;
        py::gil_scoped_release release;
        write_document(path, doc, opt);
      },
      py::arg("model"), py::arg("path"), py::kw_only(), py::arg("freeform") = py::none(),
      py::arg("levels") = std::vector<Curve>{},
      R"(Writes a Curve or Surface, the format chosen by the extension as the CLI chooses it: .json,
.obj, .off, .om, .ply (surfaces as grid meshes with their knot data), .step/.stp, .iges/.igs
(exact B-spline geometry), .svg (curves: the control polygons of `levels`, a list of Curves, with
the exact curve; surfaces: the control net), .png (the same pictures, in builds with cairo). freeform: for .obj, free-form
geometry is the default (as in the CLI); False writes a surface's control net as a polygon mesh
(the CLI's --polygon-mesh). Written atomically: a temporary file renamed into place.)");
}

}  // namespace nurbsub::python
