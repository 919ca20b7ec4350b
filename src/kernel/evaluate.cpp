#include "nurbsub/kernel/evaluate.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace nurbsub {

namespace {
Index offset(int d) { return d % 2 == 1 ? (d - 1) / 2 + 1 : d / 2; }
}  // namespace

Unwrapped unwrap_periodic(const Direction& dir) {
  const Index n = dir.point_count(), d = dir.degree, off = offset(dir.degree);
  Unwrapped u;
  u.knots.degree = dir.degree;
  u.knots.periodic = false;
  // Open point j copies periodic point (j + s) mod n; interval c belongs to point c - off.
  // Choose s so that knot d (the domain start) is parameter 0 as described in domain().
  const Index s = (off - d) % n;
  for (Index j = 0; j < n + d; ++j) u.source.push_back(((j + s) % n + n) % n);
  for (Index c = 0; c < n + 2 * d; ++c)
    u.knots.intervals.push_back(dir.intervals[std::size_t((((c - off + s) % n) + n) % n)]);
  // Knot d sits at parameter 0.
  double before = 0;
  for (Index c = 0; c < d; ++c) before += u.knots.intervals[std::size_t(c)];
  u.knots.origin = -before;
  return u;
}

std::pair<double, double> domain(const Direction& dir) {
  if (dir.periodic) {
    double total = std::accumulate(dir.intervals.begin(), dir.intervals.end(), 0.0);
    return {0.0, total};
  }
  auto k = dir.knots();
  return {k[std::size_t(dir.degree)], k[std::size_t(dir.point_count())]};
}

Index basis(const Direction& dir, const std::vector<double>& t_, double t, double* N) {
  const Index d = dir.degree, n = dir.point_count();
  // Span: the last nonempty [t_k, t_k+1) with d <= k <= n - 1 containing t.
  Index k = d;
  for (Index c = d; c < n; ++c)
    if (t_[std::size_t(c)] <= t && t_[std::size_t(c)] < t_[std::size_t(c + 1)]) k = c;
  // Cox-de Boor, triangular, with left/right differences.
  std::vector<double> left(std::size_t(d + 1)), right(std::size_t(d + 1));
  N[0] = 1.0;
  for (Index j = 1; j <= d; ++j) {
    left[std::size_t(j)] = t - t_[std::size_t(k + 1 - j)];
    right[std::size_t(j)] = t_[std::size_t(k + j)] - t;
    double saved = 0.0;
    for (Index r = 0; r < j; ++r) {
      double den = right[std::size_t(r + 1)] + left[std::size_t(j - r)];
      double tmp = den != 0 ? N[r] / den : 0.0;
      N[r] = saved + right[std::size_t(r + 1)] * tmp;
      saved = left[std::size_t(j - r)] * tmp;
    }
    N[j] = saved;
  }
  // Full-vector knot k is the left end of span k; basis function of point i covers
  // knots i .. i + d + 1, so the nonzero ones are points k - d .. k.
  return k - d;
}

std::vector<double> evaluate(const Curve& c, double t) {
  Direction dir = c.knots;
  std::vector<Index> src;
  if (dir.periodic) {
    auto [a, b] = domain(dir);
    double period = b - a;
    t = a + std::fmod(std::fmod(t - a, period) + period, period);
    Unwrapped u = unwrap_periodic(dir);
    dir = u.knots;
    src = u.source;
  }
  auto knots = dir.knots();
  std::vector<double> N(std::size_t(dir.degree + 1));
  Index first = basis(dir, knots, t, N.data());
  const int dim = c.points.dim;
  std::vector<double> p(std::size_t(dim), 0.0);
  double w = 0;
  for (Index r = 0; r <= dir.degree; ++r) {
    Index i = first + r;
    Index pi = src.empty() ? i : src[std::size_t(i)];
    double wi = c.weights.empty() ? 1.0 : c.weights[std::size_t(pi)];
    for (int k = 0; k < dim; ++k) p[std::size_t(k)] += N[std::size_t(r)] * wi * c.points.point(pi)[k];
    w += N[std::size_t(r)] * wi;
  }
  for (auto& x : p) x /= w;
  return p;
}

}  // namespace nurbsub
