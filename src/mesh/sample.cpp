#include "nurbsub/mesh/sample.hpp"

#include "nurbsub/mesh/grid_mesh.hpp"

#include <sstream>

#include "nurbsub/kernel/errors.hpp"
#include "nurbsub/kernel/evaluate.hpp"

namespace nurbsub {

namespace {

// The nonzero basis functions of one direction at each sample: `width` values per sample and
// the control point each one weights.
struct Samples {
  Index count = 0, width = 0;
  std::vector<Index> points;
  std::vector<double> values;
};

Samples sample_direction(const Direction& dir, Index count, const char* name) {
  if (count < (dir.periodic ? 1 : 2)) {
    std::ostringstream m;
    m << "sampling needs at least " << (dir.periodic ? 1 : 2) << " samples along " << name
      << " (" << (dir.periodic ? "periodic" : "open") << "), got " << count;
    throw InputError(m.str());
  }
  Direction open = dir;
  std::vector<Index> source;
  if (dir.periodic) {
    Unwrapped u = unwrap_periodic(dir);
    open = std::move(u.knots);
    source = std::move(u.source);
  }
  const auto [a, b] = domain(dir);
  const std::vector<double> knots = open.knots();
  Samples s;
  s.count = count;
  s.width = dir.degree + 1;
  s.points.resize(std::size_t(count * s.width));
  s.values.resize(std::size_t(count * s.width));
  for (Index k = 0; k < count; ++k) {
    // Open: both ends exactly; periodic: one period, its end being its start again.
    const double t = dir.periodic       ? a + (b - a) * double(k) / double(count)
                     : k == count - 1 ? b
                                      : a + (b - a) * double(k) / double(count - 1);
    const Index first = basis(open, knots, t, s.values.data() + k * s.width);
    for (Index r = 0; r < s.width; ++r) {
      const Index p = first + r;
      s.points[std::size_t(k * s.width + r)] = source.empty() ? p : source[std::size_t(p)];
    }
  }
  return s;
}

}  // namespace

Grid sample_surface(const Surface& s, Index su, Index sv) {
  validate(s, "surface", false);
  const Samples bu = sample_direction(s.u, su, "u"), bv = sample_direction(s.v, sv, "v");
  const Grid h = s.rational() ? to_homogeneous(s.points, s.weights) : s.points;
  const int hd = h.dim;
  // Along v within each control row, then along u across rows.
  Grid mid(h.nu, sv, hd);
  for (Index i = 0; i < h.nu; ++i)
    for (Index l = 0; l < sv; ++l) {
      double* out = mid.point(i, l);
      for (Index r = 0; r < bv.width; ++r) {
        const double w = bv.values[std::size_t(l * bv.width + r)];
        const double* in = h.point(i, bv.points[std::size_t(l * bv.width + r)]);
        for (int c = 0; c < hd; ++c) out[c] += w * in[c];
      }
    }
  Grid full(su, sv, hd);
  for (Index k = 0; k < su; ++k)
    for (Index r = 0; r < bu.width; ++r) {
      const double w = bu.values[std::size_t(k * bu.width + r)];
      const Index row = bu.points[std::size_t(k * bu.width + r)];
      for (Index l = 0; l < sv; ++l) {
        double* out = full.point(k, l);
        const double* in = mid.point(row, l);
        for (int c = 0; c < hd; ++c) out[c] += w * in[c];
      }
    }
  if (!s.rational()) return full;
  Grid g(su, sv, s.points.dim);
  for (Index k = 0; k < su; ++k)
    for (Index l = 0; l < sv; ++l) {
      const double* in = full.point(k, l);
      double* out = g.point(k, l);
      for (int c = 0; c < g.dim; ++c) out[c] = in[c] / in[g.dim];
    }
  return g;
}

Mesh grid_to_plain_mesh(const Grid& g, bool periodic_u, bool periodic_v) {
  return build_grid_mesh(g, periodic_u, periodic_v);
}

}  // namespace nurbsub
