#pragma once
// Shared by the bindings: knot data from Python arguments, options by name, the module's
// functions that each file registers.
#include <pybind11/pybind11.h>

#include <string>

#include "arrays.hpp"
#include "nurbsub/kernel/curve.hpp"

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

void bind_curve(py::module_& m);
void bind_surface(py::module_& m);
void bind_mesh(py::module_& m);
void bind_documents(py::module_& m);

}  // namespace nurbsub::python
