#pragma once
// Shared by the bindings: knot data from Python arguments, options by name, the module's
// functions that each file registers.
#include <pybind11/pybind11.h>

#include <memory>
#include <optional>
#include <string>

#include "arrays.hpp"
#include "nurbsub/formats/documents.hpp"
#include "nurbsub/kernel/curve.hpp"
#include "nurbsub/quad/ev_rule.hpp"

namespace nurbsub::python {

// One direction's knot data from the constructor's arguments: `knots` (the full vector of an
// open direction), or `intervals` (open: the full vector's intervals; periodic: one per
// point), or neither (uniform intervals of 1, clamped ends when open), for `points` points.
// `points` < 0: unknown (then knots or intervals are required). Throws ValueError.
Direction make_direction(int degree, const py::object& knots, const py::object& intervals,
                         bool periodic, Index points, const std::string& what);

// The full knot vector of an open direction; for a periodic one the knots of one period,
// 0 and the running sums of the intervals (n + 1 values, the domain's convention).
py::object knots_array(const Direction& dir);

// Level options from the keyword arguments shared by Curve.subdivide, Surface.subdivide,
// level_matrix and subdivide_mesh.
LevelOptions level_options(double ratio, const std::string& multiplicity, const std::string& variant);

// The resource limit: the keyword argument max_points (None: the CLI's default, what fits in
// the available memory; else a positive number of control points), and its name in messages.
inline constexpr const char* kMaxPointsName = "the max_points argument";
std::optional<double> max_points_value(const py::object& max_points);
// The pipeline's resource check (check_resources) of `levels` levels of a curve or surface,
// before any allocation: MemoryError naming the estimate.
void check_model_size(const Curve& c, int levels, const std::optional<double>& max_points);
void check_model_size(const Surface& s, int levels, const std::optional<double>& max_points);

// Meshes as arrays (mesh.cpp). A mesh from (n, 3) points and a face list (an (m, k) integer
// array or a sequence of index sequences), checked by mesh_from_polygons, the JSON mesh
// reader's builder (ValueError naming the face, edge or vertex), before any other OpenMesh call.
MeshPtr mesh_from_arrays(const py::object& points, const py::object& faces);
// Interval rows (i, j, h) onto the mesh's edges: the strip through edge (i, j) gets h, other
// strips 1 (None: nothing set).
void set_interval_rows(Mesh& mesh, const py::object& intervals);
// The faces as an (M, k) int64 array when all have k corners, else a list of index arrays.
py::object face_arrays(const Mesh& mesh);
// One row (i, j, h) per strip: its edge of lowest index and the strip's interval.
py::object strip_rows(const Mesh& mesh);
// The keywords creases=[(i, j, s), ...], corners=[(v, s), ...] and crease_method= as the
// mesh's sharp features (ValueError / TypeError naming the row; nothing written when all are
// None).
void set_sharp_keywords(Mesh& mesh, const py::object& creases, const py::object& corners,
                        const py::object& crease_method);
// The extraordinary-vertex rule by name (None: null, the degree's default); TypeError for
// anything but None or a str, ValueError for an unknown name.
std::shared_ptr<const EvRule> ev_rule_arg(const py::object& ev_rule);

void bind_curve(py::module_& m);
void bind_surface(py::module_& m);
void bind_mesh(py::module_& m);
void bind_documents(py::module_& m);
void bind_mesh_files(py::module_& m);

}  // namespace nurbsub::python
