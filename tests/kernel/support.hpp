#pragma once
// Test support: random knot data, and the expected result of one level computed by the
// independent oracle (exact rational blossoms), written from the specification only:
// every interval selected by the policy gets a new knot at its ratio, the parameter domain is
// kept, and each output point is the blossom of the original curve at its knots.
#include <gmpxx.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "bspline_oracle.hpp"
#include "nurbsub/kernel/curve.hpp"

namespace nurbsub::test {

using Q = mpq_class;

inline Q exact(double x) { return oracle::to_mpq(x); }

struct RandomKnots {
  int degree = 3;
  Index points = 8;
  bool clamped = true;
  bool periodic = false;
  int max_multiplicity = 1;   // interior
  double min_interval = 1e-6, max_interval = 1e3;
};

inline double log_uniform(std::mt19937_64& rng, double lo, double hi) {
  std::uniform_real_distribution<double> u(std::log(lo), std::log(hi));
  return std::exp(u(rng));
}

// Random intervals; interior knots get random multiplicities up to max_multiplicity.
inline Direction random_direction(std::mt19937_64& rng, const RandomKnots& k) {
  for (int attempt = 0;; ++attempt) {
    Direction dir;
    dir.degree = k.degree;
    dir.periodic = k.periodic;
    const Index count = k.periodic ? k.points : k.points + k.degree;
    for (Index c = 0; c < count; ++c) dir.intervals.push_back(log_uniform(rng, k.min_interval, k.max_interval));
    if (!k.periodic && k.clamped)
      for (int c = 0; c < k.degree; ++c) dir.intervals[std::size_t(c)] = dir.intervals[std::size_t(count - 1 - c)] = 0.0;
    if (k.max_multiplicity > 1) {
      std::uniform_int_distribution<int> mult(2, k.max_multiplicity);
      Index lo = k.periodic ? 0 : k.degree + 1, hi = k.periodic ? count : k.points - 1;
      for (Index c = lo; c + k.max_multiplicity < hi; c += k.max_multiplicity + 2)
        if (rng() % 2) {
          int m = mult(rng);
          for (int z = 0; z < m - 1; ++z) dir.intervals[std::size_t(c + z)] = 0.0;
        }
    }
    try {
      validate(dir);
      return dir;
    } catch (...) {
      if (attempt > 100) throw;
    }
  }
}

inline PointArray random_points(std::mt19937_64& rng, Index n, int dim) {
  PointArray p(n, dim);
  std::uniform_real_distribution<double> u(-10.0, 10.0);
  for (auto& x : p.coords) x = u(rng);
  return p;
}

// Exact full knot vector of an open direction: origin plus exact running sums.
inline std::vector<Q> exact_knots(const Direction& dir) {
  std::vector<Q> t{exact(dir.origin)};
  for (double h : dir.intervals) t.push_back(t.back() + exact(h));
  return t;
}

inline oracle::Curve<Q> exact_curve(const Direction& dir, const PointArray& p) {
  oracle::Curve<Q> c;
  c.degree = dir.degree;
  c.knots = exact_knots(dir);
  for (Index i = 0; i < p.count; ++i) {
    oracle::Point<Q> q;
    for (int k = 0; k < p.dim; ++k) q.push_back(exact(p.point(i)[k]));
    c.points.push_back(q);
  }
  return c;
}

struct Expected {
  std::vector<Q> knots;                     // full knot vector of the output (ends normalised)
  std::vector<std::optional<oracle::Point<Q>>> points;  // nullopt: no influence on the curve
};

enum class Selection { all, positive };

// Points on the refined knot vector u, as blossoms of the original curve on an original span
// that contains one of the point's nonempty refined spans inside the domain.
inline std::vector<std::optional<oracle::Point<Q>>> blossom_points(const oracle::Curve<Q>& orig,
                                                                   const std::vector<Q>& u) {
  const int d = orig.degree;
  const Index n = Index(orig.points.size());
  const auto& t = orig.knots;
  const Index N = Index(u.size()) - d - 1;
  std::vector<std::optional<oracle::Point<Q>>> out;
  for (Index i = 0; i < N; ++i) {
    std::optional<oracle::Point<Q>> q;
    for (Index j = std::max<Index>(i, d); j <= std::min<Index>(i + d, N - 1) && !q; ++j) {
      if (!(u[std::size_t(j)] < u[std::size_t(j + 1)])) continue;
      Q middle = (u[std::size_t(j)] + u[std::size_t(j + 1)]) / 2;
      Index k = n - 1;
      while (k > d && middle < t[std::size_t(k)]) --k;
      while (k > d && !(t[std::size_t(k)] < t[std::size_t(k + 1)])) --k;
      std::vector<Q> args(u.begin() + i + 1, u.begin() + i + d + 1);
      q = oracle::blossom(orig, args, int(k));
    }
    out.push_back(q);
  }
  return out;
}

// The refined knot vector and points, from the specification (open directions).
inline Expected expected_level(const Direction& dir, const PointArray& p, double ratio,
                               Selection sel, bool filter) {
  const int d = dir.degree;
  const Index n = dir.point_count();
  const auto t = exact_knots(dir);
  const Index K = Index(dir.intervals.size());
  // Merge: every interval between the first and the last one that is selected gets its knot.
  std::vector<Q> merged;
  Index pos_d = -1, pos_n = -1;
  for (Index c = 0; c <= K; ++c) {
    if (c == d) pos_d = Index(merged.size());
    if (c == n) pos_n = Index(merged.size());
    merged.push_back(t[std::size_t(c)]);
    if (c >= 1 && c <= K - 2 && (sel == Selection::all || dir.intervals[std::size_t(c)] > 0))
      merged.push_back(t[std::size_t(c)] + exact(ratio * dir.intervals[std::size_t(c)]));
  }
  // Keep the domain: output knot d is t_d and output knot N' is t_n.
  const Index o = pos_d - d, count = pos_n - o;
  std::vector<Q> u(merged.begin() + o, merged.begin() + o + count + d + 1);
  u.front() = u[1];
  u.back() = u[u.size() - 2];
  if (filter) {
    // Runs of equal knots above multiplicity d (d + 1 at the two ends) lose their excess.
    std::vector<Q> f;
    std::size_t i = 0;
    while (i < u.size()) {
      std::size_t j = i;
      while (j + 1 < u.size() && u[j + 1] == u[i]) ++j;
      std::size_t allowed = (i == 0 || j == u.size() - 1) ? std::size_t(d + 1) : std::size_t(d);
      for (std::size_t k = 0; k < std::min(j - i + 1, allowed); ++k) f.push_back(u[i]);
      i = j + 1;
    }
    u = f;
  }
  Expected e;
  e.knots = u;
  e.points = blossom_points(exact_curve(dir, p), u);
  return e;
}

// Size of a control polygon: largest bounding-box extent.
inline double polygon_size(const PointArray& p) {
  double s = 0;
  for (int k = 0; k < p.dim; ++k) {
    double lo = INFINITY, hi = -INFINITY;
    for (Index i = 0; i < p.count; ++i) {
      lo = std::min(lo, p.point(i)[k]);
      hi = std::max(hi, p.point(i)[k]);
    }
    s = std::max(s, hi - lo);
  }
  return s > 0 ? s : 1.0;
}

// Largest difference between computed and expected points, relative to the input polygon.
inline double point_error(const PointArray& got, const Expected& e, double size) {
  if (got.count != Index(e.points.size())) return INFINITY;
  double err = 0;
  for (Index i = 0; i < got.count; ++i) {
    if (!e.points[std::size_t(i)]) continue;
    for (int k = 0; k < got.dim; ++k)
      err = std::max(err, std::abs(got.point(i)[k] - oracle::to_double((*e.points[std::size_t(i)])[std::size_t(k)])));
  }
  return err / size;
}

// Largest difference of the knots, relative to the knot span or magnitude.
inline double knot_error(const Direction& got, const Expected& e) {
  auto k = got.knots();
  if (k.size() != e.knots.size()) return INFINITY;
  // Absolute knots far from zero carry their own representation error: scale by magnitude too.
  double scale = std::abs(oracle::to_double(e.knots.back() - e.knots.front())), err = 0;
  for (std::size_t i = 0; i < k.size(); ++i) {
    err = std::max(err, std::abs(k[i] - oracle::to_double(e.knots[i])));
    scale = std::max(scale, std::abs(k[i]));
  }
  return err / (scale > 0 ? scale : 1.0);
}

}  // namespace nurbsub::test
