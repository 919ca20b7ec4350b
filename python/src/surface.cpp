// nurbsub.Surface over the surface layer's Surface and subdivide; evaluation by the kernel's
// basis functions in each direction (a tensor product of de Boor's).
#include <pybind11/stl.h>

#include <cmath>

#include "common.hpp"
#include "nurbsub/formats/model.hpp"
#include "nurbsub/kernel/evaluate.hpp"
#include "nurbsub/surface/surface.hpp"

namespace nurbsub::python {

namespace {

Surface make_surface(int degree_u, int degree_v, const py::object& points, const py::object& knots_u,
                     const py::object& knots_v, const py::object& intervals_u,
                     const py::object& intervals_v, const py::object& weights, bool periodic_u,
                     bool periodic_v) {
  InArray<double> p = in_float64(points, "points", 3);
  Surface s;
  s.points = Grid(Index(p.shape[0]), Index(p.shape[1]), int(p.shape[2]));
  std::copy(p.data, p.data + p.size(), s.points.coords.begin());
  s.u = make_direction(degree_u, knots_u, intervals_u, periodic_u, s.points.nu, "surface u");
  s.v = make_direction(degree_v, knots_v, intervals_v, periodic_v, s.points.nv, "surface v");
  if (!weights.is_none()) {
    InArray<double> w = in_float64(weights, "weights", 2);
    if (w.shape[0] != p.shape[0] || w.shape[1] != p.shape[1])
      throw py::value_error("weights: expected shape (" + std::to_string(p.shape[0]) + ", " +
                            std::to_string(p.shape[1]) + ") like the points' grid");
    s.weights.assign(w.data, w.data + w.size());
  }
  validate(s, "surface", false);
  return s;
}

// One direction ready for evaluation: open knot data (a periodic one unwrapped to one period
// with its points repeated) and its full knot vector.
struct DirectionEval {
  Direction open;
  std::vector<double> knots;
  std::vector<Index> source;  // open point -> the direction's point (periodic only)
  bool periodic;
  double a, b;

  explicit DirectionEval(const Direction& d) : periodic(d.periodic) {
    std::tie(a, b) = domain(d);
    if (periodic) {
      Unwrapped u = unwrap_periodic(d);
      open = u.knots;
      source = u.source;
    } else {
      open = d;
    }
    knots = open.knots();
  }
  // The first point's index (in the direction's own numbering via point()) and the d + 1
  // basis values at t.
  Index at(double t, double* values, const char* name) const {
    if (!std::isfinite(t) || (!periodic && (t < a || t > b)))
      throw py::value_error(std::string("parameter ") + name + " = " + std::to_string(t) +
                            " is outside the domain [" + std::to_string(a) + ", " + std::to_string(b) + "]");
    if (periodic) {
      const double period = b - a;
      t = a + std::fmod(std::fmod(t - a, period) + period, period);
    }
    return basis(open, knots, t, values);
  }
  Index point(Index open_index) const { return periodic ? source[std::size_t(open_index)] : open_index; }
};

py::object evaluate_surface(const Surface& s, const py::object& u, const py::object& v) {
  py::module_ np = py::module_::import("numpy");
  py::tuple both = np.attr("broadcast_arrays")(np.attr("asarray")(u, py::arg("dtype") = np.attr("float64")),
                                               np.attr("asarray")(v, py::arg("dtype") = np.attr("float64")));
  InArray<double> us = in_float64(both[0], "u", -1), vs = in_float64(both[1], "v", -1);
  const DirectionEval du(s.u), dv(s.v);
  const int dim = s.points.dim;
  std::vector<double> bu(std::size_t(s.u.degree + 1)), bv(std::size_t(s.v.degree + 1));
  std::vector<double> out;
  out.reserve(std::size_t(us.size() * dim));
  std::vector<double> acc(static_cast<std::size_t>(dim));
  for (py::ssize_t k = 0; k < us.size(); ++k) {
    const Index iu = du.at(us.data[k], bu.data(), "u"), iv = dv.at(vs.data[k], bv.data(), "v");
    std::fill(acc.begin(), acc.end(), 0.0);
    double w = 0;
    for (int a = 0; a <= s.u.degree; ++a) {
      const Index i = du.point(iu + a);
      for (int b = 0; b <= s.v.degree; ++b) {
        const Index j = dv.point(iv + b);
        const double wij = s.rational() ? s.weights[std::size_t(i * s.points.nv + j)] : 1.0;
        const double f = bu[std::size_t(a)] * bv[std::size_t(b)] * wij;
        const double* p = s.points.point(i, j);
        for (int c = 0; c < dim; ++c) acc[std::size_t(c)] += f * p[c];
        w += f;
      }
    }
    for (double x : acc) out.push_back(x / w);
  }
  std::vector<py::ssize_t> shape = us.shape;
  shape.push_back(dim);
  return owned_array(std::move(out), shape);
}

}  // namespace

void bind_surface(py::module_& m) {
  py::class_<Surface>(m, "Surface", R"(A tensor-product B-spline or NURBS surface on a grid of control points.

Surface(degree_u, degree_v, points, knots_u=None, knots_v=None, intervals_u=None,
        intervals_v=None, weights=None, periodic_u=False, periodic_v=False)

points: (nu, nv, dim) array; point (i, j) is the i-th along u and the j-th along v.
knots_u / knots_v, intervals_u / intervals_v: each direction's knot data as for Curve (neither:
uniform, clamped if open). weights: (nu, nv) positive weights, or None.
Raises ValueError with the library's message for inconsistent data.)")
      .def(py::init(&make_surface), py::arg("degree_u"), py::arg("degree_v"), py::arg("points"),
           py::arg("knots_u") = py::none(), py::arg("knots_v") = py::none(),
           py::arg("intervals_u") = py::none(), py::arg("intervals_v") = py::none(),
           py::arg("weights") = py::none(), py::arg("periodic_u") = false, py::arg("periodic_v") = false)
      .def_property_readonly("degree_u", [](const Surface& s) { return s.u.degree; }, "Degree along u.")
      .def_property_readonly("degree_v", [](const Surface& s) { return s.v.degree; }, "Degree along v.")
      .def_property_readonly("periodic_u", [](const Surface& s) { return s.u.periodic; }, "Closed along u.")
      .def_property_readonly("periodic_v", [](const Surface& s) { return s.v.periodic; }, "Closed along v.")
      .def_property_readonly("dim", [](const Surface& s) { return s.points.dim; },
                             "Coordinates per control point (without the weight).")
      .def_property_readonly("rational", &Surface::rational, "Whether the surface has weights.")
      .def_property_readonly(
          "points",
          [](py::object self) {
            Surface& s = self.cast<Surface&>();
            return view_array(self, s.points.coords.data(),
                              {py::ssize_t(s.points.nu), py::ssize_t(s.points.nv), s.points.dim}, true);
          },
          "The (nu, nv, dim) control points: a writable view of the surface's storage (no copy).")
      .def_property_readonly(
          "weights",
          [](py::object self) -> py::object {
            Surface& s = self.cast<Surface&>();
            if (!s.rational()) return py::none();
            return view_array(self, s.weights.data(), {py::ssize_t(s.points.nu), py::ssize_t(s.points.nv)}, true);
          },
          "The (nu, nv) weights as a writable view of the surface's storage, or None.")
      .def_property_readonly("knots_u", [](const Surface& s) { return knots_array(s.u); },
                             "The full knot vector along u (see Curve.knots).")
      .def_property_readonly("knots_v", [](const Surface& s) { return knots_array(s.v); },
                             "The full knot vector along v (see Curve.knots).")
      .def_property_readonly(
          "intervals_u",
          [](py::object self) {
            Surface& s = self.cast<Surface&>();
            return view_array(self, s.u.intervals.data(), {py::ssize_t(s.u.intervals.size())}, false);
          },
          "The knot intervals along u (read-only view).")
      .def_property_readonly(
          "intervals_v",
          [](py::object self) {
            Surface& s = self.cast<Surface&>();
            return view_array(self, s.v.intervals.data(), {py::ssize_t(s.v.intervals.size())}, false);
          },
          "The knot intervals along v (read-only view).")
      .def_property_readonly("domain_u", [](const Surface& s) { return domain(s.u); }, "The domain along u.")
      .def_property_readonly("domain_v", [](const Surface& s) { return domain(s.v); }, "The domain along v.")
      .def(
          "subdivide",
          [](const Surface& s, int levels, double ratio, const std::string& multiplicity,
             const std::string& variant, int threads, const py::object& max_points) {
            if (levels < 0) throw py::value_error("levels must be 0 or more, got " + std::to_string(levels));
            if (threads < 1) throw py::value_error("threads must be 1 or more");
            check_model_size(s, levels, max_points_value(max_points));
            SubdivideOptions opt;
            opt.levels = levels;
            opt.threads = threads;
            opt.level = level_options(ratio, multiplicity, variant);
            py::gil_scoped_release release;
            return subdivide(s, opt);
          },
          py::arg("levels") = 1, py::arg("ratio") = 0.5, py::arg("multiplicity") = "preserve",
          py::arg("variant") = "three-point", py::arg("threads") = 1, py::kw_only(),
          py::arg("max_points") = py::none(),
          "The surface after `levels` levels of subdivision in both directions (see "
          "Curve.subdivide, also for max_points); `threads` > 1 shares the work, with the same "
          "result bit for bit.")
      .def("evaluate", &evaluate_surface, py::arg("u"), py::arg("v"),
           "Points of the exact surface at parameters (u, v), broadcast together: shape S gives "
           "S + (dim,). Open directions: inside the domain; periodic ones wrap around.")
      .def("__repr__", [](const Surface& s) { return "<nurbsub.Surface " + describe(Model(s)) + ">"; });
}

}  // namespace nurbsub::python
