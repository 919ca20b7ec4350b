// nurbsub.Curve and nurbsub.level_matrix, over the kernel's Curve, subdivide, evaluate and
// combined_matrix.
#include <pybind11/stl.h>

#include <cmath>
#include <numeric>

#include "common.hpp"
#include "nurbsub/formats/model.hpp"
#include "nurbsub/kernel/evaluate.hpp"
#include "nurbsub/kernel/level.hpp"
#include "nurbsub/resources/resources.hpp"

namespace nurbsub::python {

Direction make_direction(int degree, const py::object& knots, const py::object& intervals,
                         bool periodic, Index points, const std::string& what) {
  if (degree < 1 || degree > kMaxDegree)
    throw py::value_error(what + ": degree " + std::to_string(degree) + " is outside 1.." +
                          std::to_string(kMaxDegree));
  if (!knots.is_none() && !intervals.is_none())
    throw py::value_error(what + ": give knots or intervals, not both");
  if (periodic) {
    if (!knots.is_none())
      throw py::value_error(what + ": a periodic direction is given by its intervals (one per "
                            "point), not by knots");
    if (!intervals.is_none())
      return Direction::periodic_from_intervals(degree, to_vector(intervals, what + " intervals"));
  } else {
    if (!knots.is_none()) {
      std::vector<double> k = to_vector(knots, what + " knots");
      return Direction::open_from_knots(degree, k);
    }
    if (!intervals.is_none()) {
      Direction d;
      d.degree = degree;
      d.periodic = false;
      d.intervals = to_vector(intervals, what + " intervals");
      return d;
    }
  }
  if (points < 0) throw py::value_error(what + ": knots or intervals are required");
  return Direction::uniform(degree, points, periodic, true);
}

py::object knots_array(const Direction& dir) {
  std::vector<double> k;
  if (dir.periodic) {
    k.push_back(0.0);
    double sum = 0;
    for (double h : dir.intervals) k.push_back(sum += h);
  } else {
    k = dir.knots();
  }
  const py::ssize_t n = py::ssize_t(k.size());
  return owned_array(std::move(k), {n});
}

LevelOptions level_options(double ratio, const std::string& multiplicity, const std::string& variant) {
  LevelOptions o;
  if (!(ratio > 0 && ratio < 1))
    throw py::value_error("the ratio must be a number inside (0, 1), got " + std::to_string(ratio));
  o.ratio = ratio;
  o.multiplicity = multiplicity_from_string(multiplicity);
  o.variant = variant_from_string(variant);
  return o;
}

std::optional<double> max_points_value(const py::object& max_points) {
  if (max_points.is_none()) return std::nullopt;
  if (!py::isinstance<py::int_>(max_points) && !py::isinstance<py::float_>(max_points))
    throw py::type_error("max_points: expected None or a number of control points, got " +
                         std::string(py::str(py::type::of(max_points).attr("__name__"))));
  const double n = max_points.cast<double>();
  if (!(n > 0) || !std::isfinite(n))
    throw py::value_error("max_points: expected a positive number of control points, got " +
                          std::string(py::repr(max_points)));
  return n;
}

// The estimate reads a model's sizes and knots only: the document gets them without a copy of the
// points (which would be an allocation as large as the input).
void check_model_size(const Curve& c, int levels, const std::optional<double>& max_points) {
  Curve sizes;
  sizes.knots = c.knots;
  sizes.points.count = c.points.count;
  sizes.points.dim = c.points.dim;
  check_resources(Document{Format::json, std::move(sizes), "curve"}, levels, max_points, {},
                  std::nullopt, kMaxPointsName);
}

void check_model_size(const Surface& s, int levels, const std::optional<double>& max_points) {
  Surface sizes;
  sizes.u = s.u;
  sizes.v = s.v;
  sizes.points.nu = s.points.nu;
  sizes.points.nv = s.points.nv;
  sizes.points.dim = s.points.dim;
  check_resources(Document{Format::json, std::move(sizes), "surface"}, levels, max_points, {},
                  std::nullopt, kMaxPointsName);
}

namespace {

Curve make_curve(int degree, const py::object& points, const py::object& knots,
                 const py::object& intervals, const py::object& weights, bool periodic) {
  InArray<double> p = in_float64(points, "points", 2);
  Curve c;
  c.points = PointArray(Index(p.shape[0]), int(p.shape[1]));
  std::copy(p.data, p.data + p.size(), c.points.coords.begin());
  c.knots = make_direction(degree, knots, intervals, periodic, c.points.count, "curve");
  if (!weights.is_none()) c.weights = to_vector(weights, "weights");
  // Multiplicities above the degree are accepted here (the `grow` policy makes them);
  // subdivide checks them for the policy it runs.
  validate(c, "curve", false);
  return c;
}

std::vector<py::ssize_t> with_dim(std::vector<py::ssize_t> shape, int dim) {
  shape.push_back(dim);
  return shape;
}

}  // namespace

void bind_curve(py::module_& m) {
  py::class_<Curve>(m, "Curve", R"(A B-spline or NURBS curve: control points with knot data.

Curve(degree, points, knots=None, intervals=None, weights=None, periodic=False)

points: (n, dim) array of control points (float64; converted if needed).
knots: open curves: the full knot vector, n + degree + 1 non-decreasing values.
intervals: open curves: the full vector's knot intervals (n + degree values); periodic curves:
    one interval per control point (odd degree: interval i belongs to the edge from point i to
    point i + 1; even degree: to point i).
Neither: uniform intervals of 1, clamped ends for an open curve.
weights: n positive weights (a rational curve), or None.
Raises ValueError with the library's message for inconsistent data.)")
      .def(py::init(&make_curve), py::arg("degree"), py::arg("points"), py::arg("knots") = py::none(),
           py::arg("intervals") = py::none(), py::arg("weights") = py::none(),
           py::arg("periodic") = false)
      .def_property_readonly("degree", [](const Curve& c) { return c.knots.degree; }, "The degree.")
      .def_property_readonly("periodic", [](const Curve& c) { return c.knots.periodic; },
                             "Whether the curve is closed (periodic).")
      .def_property_readonly("dim", [](const Curve& c) { return c.points.dim; },
                             "Coordinates per control point (without the weight).")
      .def_property_readonly("rational", &Curve::rational, "Whether the curve has weights.")
      .def_property_readonly(
          "points",
          [](py::object self) {
            Curve& c = self.cast<Curve&>();
            return view_array(self, c.points.coords.data(), {py::ssize_t(c.points.count), c.points.dim}, true);
          },
          "The (n, dim) control points: a writable view of the curve's own storage (no copy).")
      .def_property_readonly(
          "weights",
          [](py::object self) -> py::object {
            Curve& c = self.cast<Curve&>();
            if (!c.rational()) return py::none();
            return view_array(self, c.weights.data(), {py::ssize_t(c.weights.size())}, true);
          },
          "The n weights as a writable view of the curve's storage, or None (polynomial).")
      .def_property_readonly(
          "intervals",
          [](py::object self) {
            Curve& c = self.cast<Curve&>();
            return view_array(self, c.knots.intervals.data(), {py::ssize_t(c.knots.intervals.size())}, false);
          },
          "The knot intervals (read-only view): open, the full vector's n + degree intervals; "
          "periodic, one per point.")
      .def_property_readonly("knots", [](const Curve& c) { return knots_array(c.knots); },
                             "The full knot vector (open: n + degree + 1 knots, computed from the "
                             "intervals by compensated summation); periodic: 0 and the running "
                             "sums of the intervals, one period.")
      .def_property_readonly("domain", [](const Curve& c) { return domain(c.knots); },
                             "The parameter domain (start, end): [t_d, t_n] open, one period periodic.")
      .def(
          "subdivide",
          [](const Curve& c, int levels, double ratio, const std::string& multiplicity,
             const std::string& variant, const py::object& max_points) {
            if (levels < 0) throw py::value_error("levels must be 0 or more, got " + std::to_string(levels));
            check_model_size(c, levels, max_points_value(max_points));
            SubdivideOptions opt;
            opt.levels = levels;
            opt.level = level_options(ratio, multiplicity, variant);
            py::gil_scoped_release release;
            return subdivide(c, opt);
          },
          py::arg("levels") = 1, py::arg("ratio") = 0.5, py::arg("multiplicity") = "preserve",
          py::arg("variant") = "three-point", py::kw_only(), py::arg("max_points") = py::none(),
          R"(The curve after `levels` levels of refine-and-smooth subdivision (a new Curve).

Each level inserts a knot into every interval at `ratio` (in (0, 1)) of its length, so the new
control polygon describes the same curve. multiplicity: "preserve" (zero-length intervals get no
knot), "grow" (the paper's plain algorithm) or "filter". variant: "three-point", "two-point",
"in-place" or "two-stage" (the same result, different stage structures). max_points: the
limit on the result's control points, as the CLI's --max-points (None: what fits in the memory
available); a job above it raises MemoryError naming the estimate, before any work.)")
      .def(
          "evaluate",
          [](const Curve& c, const py::object& params) {
            InArray<double> t = in_float64(params, "params", -1);
            auto [a, b] = domain(c.knots);
            std::vector<double> out;
            out.reserve(std::size_t(t.size() * c.points.dim));
            for (py::ssize_t i = 0; i < t.size(); ++i) {
              const double ti = t.data[i];
              if (!std::isfinite(ti) || (!c.knots.periodic && (ti < a || ti > b)))
                throw py::value_error("parameter " + std::to_string(ti) + " is outside the domain [" +
                                      std::to_string(a) + ", " + std::to_string(b) + "]");
              auto p = evaluate(c, ti);
              out.insert(out.end(), p.begin(), p.end());
            }
            return owned_array(std::move(out), with_dim(t.shape, c.points.dim));
          },
          py::arg("params"),
          "Points of the exact curve at the parameters (de Boor): a scalar gives (dim,), an array "
          "of shape S gives S + (dim,). Open curves: parameters inside `domain`; periodic ones "
          "wrap around.")
      .def("__repr__", [](const Curve& c) { return "<nurbsub.Curve " + describe(Model(c)) + ">"; });

  m.def(
      "level_matrix",
      [](int degree, const py::object& knots, double ratio, const std::string& multiplicity,
         const py::object& intervals, bool periodic) {
        Direction dir = make_direction(degree, knots, intervals, periodic, -1, "knots");
        LevelOptions opt = level_options(ratio, multiplicity, "three-point");
        validate(dir, "knots", opt.multiplicity != Multiplicity::grow);
        auto mat = combined_matrix(plan_level(dir, opt));
        mat.makeCompressed();
        const py::ssize_t rows = mat.rows(), cols = mat.cols(), nnz = mat.nonZeros();
        std::vector<double> data(mat.valuePtr(), mat.valuePtr() + nnz);
        std::vector<std::int64_t> indices(mat.innerIndexPtr(), mat.innerIndexPtr() + nnz);
        std::vector<std::int64_t> indptr(mat.outerIndexPtr(), mat.outerIndexPtr() + rows + 1);
        py::object sparse = py::module_::import("scipy.sparse");
        return sparse.attr("csr_matrix")(
            py::make_tuple(owned_array(std::move(data), {nnz}), owned_array(std::move(indices), {nnz}),
                           owned_array(std::move(indptr), {rows + 1})),
            py::arg("shape") = py::make_tuple(rows, cols));
      },
      py::arg("degree"), py::arg("knots") = py::none(), py::arg("ratio") = 0.5,
      py::arg("multiplicity") = "preserve", py::kw_only(), py::arg("intervals") = py::none(),
      py::arg("periodic") = false,
      R"(One level of subdivision as a sparse matrix M (scipy.sparse.csr_matrix): the new control
points are M @ P for the n control points P on these knots. Rows: the new points; columns: the
old ones. Given by the full knot vector `knots` of an open direction, or by `intervals` (open:
the full vector's; periodic=True: one per point). Needs scipy.)");
}

}  // namespace nurbsub::python
