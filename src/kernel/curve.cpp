#include "nurbsub/kernel/curve.hpp"

#include <Eigen/Core>
#include <cmath>
#include <sstream>

#include "nurbsub/kernel/errors.hpp"

namespace nurbsub {

void validate(const Curve& c, const std::string& what, bool check_multiplicity) {
  const int d = c.knots.degree;
  if (!c.knots.periodic && d >= 1 && c.points.count >= d + 1 &&
      c.knots.point_count() != c.points.count) {
    // Named by the points given: the knots' own count of points may be none at all.
    std::ostringstream m;
    m << what << ": " << c.points.count << " control points of degree " << d << " need "
      << c.points.count + d + 1 << " knots, got " << c.knots.intervals.size() + 1;
    throw InputError(m.str());
  }
  validate(c.knots, what, check_multiplicity);
  const Index n = c.knots.point_count();
  if (c.points.count != n) {
    std::ostringstream m;
    m << what << ": " << c.points.count << " control points, but the knots describe " << n;
    throw InputError(m.str());
  }
  if (c.points.dim < 1) throw InputError(what + ": points have no coordinates");
  if (c.points.coords.size() != std::size_t(c.points.count * c.points.dim))
    throw InputError(what + ": the point array holds " + std::to_string(c.points.coords.size()) +
                     " coordinates, not count * dim");
  for (Index i = 0; i < c.points.count; ++i)
    for (int k = 0; k < c.points.dim; ++k)
      if (!std::isfinite(c.points.point(i)[k])) {
        std::ostringstream m;
        m << what << ": point " << i << " has a non-finite coordinate (coordinate " << k << ": "
          << c.points.point(i)[k] << ")";
        throw InputError(m.str());
      }
  if (!c.weights.empty()) {
    if (Index(c.weights.size()) != n) {
      std::ostringstream m;
      m << what << ": " << c.weights.size() << " weights for " << n << " points";
      throw InputError(m.str());
    }
    for (std::size_t i = 0; i < c.weights.size(); ++i)
      if (!(c.weights[i] > 0) || !std::isfinite(c.weights[i])) {
        std::ostringstream m;
        m << what << ": weight " << i << " (" << c.weights[i] << ") is not a positive number";
        throw InputError(m.str());
      }
  }
}

void to_homogeneous(const double* in, Index count, int dim, const double* w, double* out) {
  for (Index i = 0; i < count; ++i, in += dim, out += dim + 1) {
    for (int k = 0; k < dim; ++k) out[k] = w[i] * in[k];
    out[dim] = w[i];
  }
}

void from_homogeneous(const double* in, Index count, int dim, double* out, double* w_out) {
  for (Index i = 0; i < count; ++i, in += dim + 1, out += dim) {
    const double w = in[dim];
    w_out[i] = w;
    for (int k = 0; k < dim; ++k) out[k] = in[k] / w;
  }
}

PointArray to_homogeneous(const PointArray& p, const std::vector<double>& w) {
  PointArray h(p.count, p.dim + 1);
  to_homogeneous(p.coords.data(), p.count, p.dim, w.data(), h.coords.data());
  return h;
}

PointArray from_homogeneous(const PointArray& h, std::vector<double>& w_out) {
  PointArray p(h.count, h.dim - 1);
  w_out.resize(std::size_t(h.count));
  from_homogeneous(h.coords.data(), h.count, p.dim, p.coords.data(), w_out.data());
  return p;
}

PointArray apply_plan(const LevelPlan& plan, const PointArray& in) {
  std::vector<Eigen::VectorXd> pts(std::size_t(in.count));
  for (Index i = 0; i < in.count; ++i)
    pts[std::size_t(i)] = Eigen::Map<const Eigen::VectorXd>(in.point(i), in.dim);
  auto out = apply_stages<Eigen::VectorXd>(plan.stages, pts);
  PointArray r(Index(out.size()), in.dim);
  for (std::size_t i = 0; i < out.size(); ++i)
    Eigen::Map<Eigen::VectorXd>(r.point(Index(i)), in.dim) = out[i];
  return r;
}

Curve subdivide(const Curve& c, const SubdivideOptions& opt) {
  validate(c, "curve", checks_multiplicity(opt.level.multiplicity));
  if (opt.levels < 0) throw InputError("the number of levels is negative");
  Curve cur = c;
  PointArray pts = c.rational() ? to_homogeneous(c.points, c.weights) : c.points;
  for (int l = 0; l < opt.levels; ++l) {
    const LevelOptions lo = l == 0 ? opt.level : later_level_options(opt.level);
    LevelPlan plan = plan_level(cur.knots, lo);
    pts = apply_plan(plan, pts);
    cur.knots = plan.output;
  }
  if (c.rational())
    cur.points = from_homogeneous(pts, cur.weights);
  else
    cur.points = std::move(pts);
  return cur;
}

}  // namespace nurbsub
