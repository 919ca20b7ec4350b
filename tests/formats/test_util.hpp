#pragma once
// Shared helpers for the io tests: bitwise comparison of models, random valid models, and a
// surface evaluator built from the kernel's curve evaluation only.
#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "nurbsub/formats/model.hpp"
#include "nurbsub/kernel/evaluate.hpp"

namespace nurbsub::test {

inline std::uint64_t bits(double x) { return std::bit_cast<std::uint64_t>(x); }

inline void expect_bits_equal(const double* a, const double* b, std::size_t n, const std::string& what) {
  for (std::size_t i = 0; i < n; ++i)
    EXPECT_EQ(bits(a[i]), bits(b[i])) << what << "[" << i << "]: " << a[i] << " vs " << b[i];
}
inline void expect_bits_equal(const std::vector<double>& a, const std::vector<double>& b,
                              const std::string& what) {
  ASSERT_EQ(a.size(), b.size()) << what;
  expect_bits_equal(a.data(), b.data(), a.size(), what);
}

inline void expect_identical(const Direction& a, const Direction& b, const std::string& what) {
  EXPECT_EQ(a.degree, b.degree) << what;
  EXPECT_EQ(a.periodic, b.periodic) << what;
  if (!a.periodic) {
    EXPECT_EQ(bits(a.origin), bits(b.origin)) << what << " origin";
  }
  expect_bits_equal(a.intervals, b.intervals, what + " intervals");
}

inline void expect_identical(const Curve& a, const Curve& b) {
  expect_identical(a.knots, b.knots, "knots");
  ASSERT_EQ(a.points.count, b.points.count);
  ASSERT_EQ(a.points.dim, b.points.dim);
  expect_bits_equal(a.points.coords, b.points.coords, "coords");
  expect_bits_equal(a.weights, b.weights, "weights");
}

inline void expect_identical(const Surface& a, const Surface& b) {
  expect_identical(a.u, b.u, "u");
  expect_identical(a.v, b.v, "v");
  ASSERT_EQ(a.points.nu, b.points.nu);
  ASSERT_EQ(a.points.nv, b.points.nv);
  ASSERT_EQ(a.points.dim, b.points.dim);
  expect_bits_equal(a.points.coords, b.points.coords, "coords");
  expect_bits_equal(a.weights, b.weights, "weights");
}

inline void expect_identical(const Model& a, const Model& b) {
  ASSERT_EQ(a.index(), b.index());
  if (is_curve(a))
    expect_identical(std::get<Curve>(a), std::get<Curve>(b));
  else
    expect_identical(std::get<Surface>(a), std::get<Surface>(b));
}

// Random doubles use every mantissa bit, so a lossy writer cannot pass by luck.
inline double uniform(std::mt19937_64& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}

// Valid knot data: open (clamped or not) or periodic, with non-uniform intervals.
inline Direction random_direction(std::mt19937_64& rng, int degree, Index points, bool periodic,
                                  bool clamped) {
  Direction d;
  d.degree = degree;
  d.periodic = periodic;
  const Index count = periodic ? points : points + degree;
  for (Index i = 0; i < count; ++i) d.intervals.push_back(uniform(rng, 0.05, 2.0));
  if (!periodic) {
    d.origin = uniform(rng, -5.0, 5.0);
    if (clamped)
      for (int i = 0; i < degree; ++i) {
        d.intervals[std::size_t(i)] = 0.0;
        d.intervals[d.intervals.size() - 1 - std::size_t(i)] = 0.0;
      }
  }
  return d;
}

inline Curve random_curve(std::mt19937_64& rng, int degree, Index points, int dim, bool periodic,
                          bool clamped, bool rational) {
  Curve c;
  c.knots = random_direction(rng, degree, points, periodic, clamped);
  c.points = PointArray(points, dim);
  for (double& x : c.points.coords) x = uniform(rng, -10.0, 10.0);
  if (rational)
    for (Index i = 0; i < points; ++i) c.weights.push_back(uniform(rng, 0.2, 3.0));
  return c;
}

inline Surface random_surface(std::mt19937_64& rng, int du, Index nu, bool pu, int dv, Index nv,
                              bool pv, bool clamped, bool rational, int dim = 3) {
  Surface s;
  s.u = random_direction(rng, du, nu, pu, clamped);
  s.v = random_direction(rng, dv, nv, pv, clamped);
  s.points = Grid(nu, nv, dim);
  for (double& x : s.points.coords) x = uniform(rng, -10.0, 10.0);
  if (rational)
    for (Index i = 0; i < nu * nv; ++i) s.weights.push_back(uniform(rng, 0.2, 3.0));
  return s;
}

// S(u, v) by evaluating along v for every row, then along u, in homogeneous coordinates.
inline std::vector<double> evaluate_surface(const Surface& s, double u, double v) {
  const Grid& g = s.points;
  const int hd = g.dim + 1;
  Curve across_u;
  across_u.knots = s.u;
  across_u.points = PointArray(g.nu, hd);
  for (Index i = 0; i < g.nu; ++i) {
    Curve row;
    row.knots = s.v;
    row.points = PointArray(g.nv, hd);
    for (Index j = 0; j < g.nv; ++j) {
      const double w = s.rational() ? s.weights[std::size_t(i * g.nv + j)] : 1.0;
      for (int k = 0; k < g.dim; ++k) row.points.point(j)[k] = w * g.point(i, j)[k];
      row.points.point(j)[g.dim] = w;
    }
    std::vector<double> p = evaluate(row, v);
    for (int k = 0; k < hd; ++k) across_u.points.point(i)[k] = p[std::size_t(k)];
  }
  std::vector<double> h = evaluate(across_u, u);
  std::vector<double> p(std::size_t(g.dim));
  for (int k = 0; k < g.dim; ++k) p[std::size_t(k)] = h[std::size_t(k)] / h[std::size_t(g.dim)];
  return p;
}

inline std::size_t count_of(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t p = text.find(what); p != std::string::npos; p = text.find(what, p + what.size())) ++n;
  return n;
}

}  // namespace nurbsub::test
