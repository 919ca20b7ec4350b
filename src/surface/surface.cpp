#include "nurbsub/surface/surface.hpp"

#include <algorithm>
#include <cmath>
#include <future>
#include <sstream>

#include "nurbsub/kernel/errors.hpp"

namespace nurbsub {

namespace {

// `stored`: how many coordinates the points' storage holds.
void validate_surface(const Direction& u, const Direction& v, ConstGridView points,
                      std::size_t stored, const std::vector<double>& weights,
                      const std::string& what, bool check_multiplicity) {
  validate(u, what + " (u)", check_multiplicity);
  validate(v, what + " (v)", check_multiplicity);
  const Index nu = u.point_count(), nv = v.point_count();
  if (points.nu != nu || points.nv != nv) {
    std::ostringstream m;
    m << what << ": grid of " << points.nu << " x " << points.nv
      << " points, but the knots describe " << nu << " x " << nv;
    throw InputError(m.str());
  }
  if (points.dim < 1) throw InputError(what + ": points have no coordinates");
  if (stored != std::size_t(nu * nv * points.dim))
    throw InputError(what + ": the grid holds " + std::to_string(stored) +
                     " coordinates, not nu * nv * dim");
  // One flat pass (it vectorizes); the point at fault is located only when there is one.
  const std::size_t count = std::size_t(nu * nv * points.dim);
  bool finite = true;
  for (std::size_t k = 0; k < count; ++k) finite &= std::isfinite(points.data[k]);
  if (!finite)
    for (std::size_t k = 0; k < count; ++k)
      if (!std::isfinite(points.data[k])) {
        const Index p = Index(k) / points.dim;
        std::ostringstream m;
        m << what << ": point [" << p / nv << "][" << p % nv << "] has a non-finite coordinate";
        throw InputError(m.str());
      }
  if (!weights.empty()) {
    if (Index(weights.size()) != nu * nv) {
      std::ostringstream m;
      m << what << ": " << weights.size() << " weights for " << nu * nv << " points";
      throw InputError(m.str());
    }
    for (std::size_t i = 0; i < weights.size(); ++i)
      if (!(weights[i] > 0) || !std::isfinite(weights[i])) {
        std::ostringstream m;
        m << what << ": weight [" << Index(i) / nv << "][" << Index(i) % nv << "] ("
          << weights[i] << ") is not a positive number";
        throw InputError(m.str());
      }
  }
}

}  // namespace

void validate(const Surface& s, const std::string& what, bool check_multiplicity) {
  validate_surface(s.u, s.v, view(s.points), s.points.coords.size(), s.weights, what,
                   check_multiplicity);
}

void validate(const Direction& u, const Direction& v, ConstGridView points,
              const std::vector<double>& weights, const std::string& what,
              bool check_multiplicity) {
  validate_surface(u, v, points, std::size_t(points.nu * points.nv * std::max(points.dim, 0)),
                   weights, what, check_multiplicity);
}

Grid to_homogeneous(const Grid& g, const std::vector<double>& w) {
  Grid h(g.nu, g.nv, g.dim + 1);
  to_homogeneous(g.coords.data(), g.nu * g.nv, g.dim, w.data(), h.coords.data());
  return h;
}

Grid from_homogeneous(const Grid& h, std::vector<double>& w_out) {
  Grid g(h.nu, h.nv, h.dim - 1);
  w_out.resize(std::size_t(h.nu * h.nv));
  from_homogeneous(h.coords.data(), h.nu * h.nv, g.dim, g.coords.data(), w_out.data());
  return g;
}

TensorLevel plan_tensor_level(const Direction& u, const Direction& v, const LevelOptions& opt,
                              int threads) {
  auto plan = [&opt](const Direction& d, LevelPlan& p, Stencil& st) {
    p = plan_level(d, opt);
    st = compile_stencil(p);
  };
  TensorLevel t;
  if (threads <= 1) {
    plan(u, t.u, t.su);
    plan(v, t.v, t.sv);
    return t;
  }
  // The future rethrows what the second thread threw; it is waited for before any exception
  // of this thread leaves (its destructor joins).
  auto second = std::async(std::launch::async, [&] { plan(v, t.v, t.sv); });
  plan(u, t.u, t.su);
  second.get();
  return t;
}

Surface subdivide(const Surface& s, const SubdivideOptions& opt) {
  validate(s, "surface", checks_multiplicity(opt.level.multiplicity));
  if (opt.levels < 0) throw InputError("the number of levels is negative");
  if (opt.levels == 0) return s;
  Surface cur;
  cur.u = s.u;
  cur.v = s.v;
  // The first level reads the caller's grid in place (or its homogeneous form): no copy of the
  // input, which would cost as much as the level itself.
  Grid g = s.rational() ? to_homogeneous(s.points, s.weights) : Grid();
  const Grid* in = s.rational() ? &g : &s.points;
  // Per-interval ratios are a curve option: a surface uses the single ratio at every level.
  const LevelOptions lo = later_level_options(opt.level);
  for (int l = 0; l < opt.levels; ++l) {
    TensorLevel t = plan_tensor_level(cur.u, cur.v, lo, opt.threads);
    g = apply_tensor(t.su, t.sv, *in, opt.threads);
    in = &g;
    cur.u = std::move(t.u.output);
    cur.v = std::move(t.v.output);
  }
  if (s.rational())
    cur.points = from_homogeneous(g, cur.weights);
  else
    cur.points = std::move(g);
  return cur;
}

}  // namespace nurbsub
