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
        ReadOptions opt;
        opt.degree_u = degree_u.value_or(degree);
        opt.degree_v = degree_v.value_or(degree);
        Document doc;
        {
          py::gil_scoped_release release;
          doc = read_document(path, opt);
        }
        if (is_curve(doc.model)) return py::cast(std::get<Curve>(std::move(doc.model)));
        return py::cast(std::get<Surface>(std::move(doc.model)));
      },
      py::arg("path"), py::arg("degree") = 3, py::kw_only(), py::arg("degree_u") = py::none(),
      py::arg("degree_v") = py::none(),
      R"(Reads a curve or surface file, as the CLI does: .json, .obj (free-form geometry, or a quad
grid mesh), .off, .om, .ply. Meshes are read as Surfaces; those without knot data get uniform
intervals of `degree` (or degree_u / degree_v) with clamped open sides. Returns a Curve or a
Surface. Raises OSError if the file cannot be read, ValueError if it is malformed.)");
  m.def(
      "write",
      [](const py::object& model, const py::object& path_obj, std::optional<bool> freeform,
         const std::vector<Curve>& levels) {
        const std::string path = path_string(path_obj);
        Model mdl;
        if (py::isinstance<Curve>(model))
          mdl = model.cast<Curve>();
        else if (py::isinstance<Surface>(model))
          mdl = model.cast<Surface>();
        else
          throw py::type_error("write: the model must be a nurbsub.Curve or nurbsub.Surface");
        // .obj: free-form geometry for curves (they have no mesh), a polygonal mesh for surfaces
        // unless freeform=True; the same rule as the CLI's --freeform.
        const bool ff = freeform.value_or(is_curve(mdl));
        const Format f = format_for_output(path, ff ? Format::obj_freeform : Format::json, ff);
        py::gil_scoped_release release;
        write_document(path, f, mdl, levels);
      },
      py::arg("model"), py::arg("path"), py::kw_only(), py::arg("freeform") = py::none(),
      py::arg("levels") = std::vector<Curve>{},
      R"(Writes a Curve or Surface, the format chosen by the extension as the CLI chooses it: .json,
.obj, .off, .om, .ply (surfaces as grid meshes with their knot data), .svg (curves: the control
polygons of `levels`, a list of Curves, with the exact curve). freeform: for .obj, True writes
OBJ free-form geometry (the default for curves), False a polygonal mesh (the default for
surfaces). Written atomically: a temporary file renamed into place.)");
}

}  // namespace nurbsub::python
