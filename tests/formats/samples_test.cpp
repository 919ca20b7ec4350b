// The sample models in data/: every one loads, and each named sample is what it says it is.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "nurbsub/formats/json_model.hpp"
#include "nurbsub/kernel/evaluate.hpp"
#include "test_util.hpp"

namespace nurbsub {
namespace {

std::string data(const std::string& name) { return std::string(NURBSUB_DATA_DIR) + "/" + name; }

TEST(Samples, EveryJsonFile_LoadsAndRoundTrips) {
  int count = 0;
  for (const auto& e : std::filesystem::directory_iterator(NURBSUB_DATA_DIR)) {
    if (e.path().extension() != ".json") continue;
    SCOPED_TRACE(e.path().string());
    Model m = load_json_model(e.path().string());
    test::expect_identical(m, read_json_model(write_json_model(m), "again.json"));
    ++count;
  }
  EXPECT_GE(count, 4);
}

TEST(Samples, CubicNonuniform_ClampedEightPoints2D) {
  const Curve c = std::get<Curve>(load_json_model(data("curve-cubic-nonuniform.json")));
  EXPECT_EQ(c.knots.degree, 3);
  EXPECT_FALSE(c.knots.periodic);
  EXPECT_EQ(c.points.count, 8);
  EXPECT_EQ(c.points.dim, 2);
  // Clamped: d zero intervals at each end; non-uniform inside.
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(c.knots.intervals[std::size_t(i)], 0.0);
    EXPECT_EQ(c.knots.intervals[c.knots.intervals.size() - 1 - std::size_t(i)], 0.0);
  }
  auto [a, b] = domain(c.knots);
  auto p0 = evaluate(c, a), p1 = evaluate(c, b);
  EXPECT_NEAR(p0[0], c.points.point(0)[0], 1e-15);
  EXPECT_NEAR(p1[1], c.points.point(7)[1], 1e-15);
}

TEST(Samples, PeriodicQuadratic_SixPointsNonuniform) {
  const Curve c = std::get<Curve>(load_json_model(data("curve-periodic-quadratic.json")));
  EXPECT_EQ(c.knots.degree, 2);
  EXPECT_TRUE(c.knots.periodic);
  EXPECT_EQ(c.points.count, 6);
  const auto& h = c.knots.intervals;
  EXPECT_NE(*std::min_element(h.begin(), h.end()), *std::max_element(h.begin(), h.end()));
  // Closed: the curve returns to its start after one period.
  auto [a, b] = domain(c.knots);
  auto p = evaluate(c, a), q = evaluate(c, b - 1e-12);
  EXPECT_NEAR(p[0], q[0], 1e-9);
  EXPECT_NEAR(p[1], q[1], 1e-9);
}

TEST(Samples, RationalCircle_EverySampleAtUnitDistance) {
  const Curve c = std::get<Curve>(load_json_model(data("curve-rational-circle.json")));
  EXPECT_EQ(c.knots.degree, 2);
  EXPECT_EQ(c.points.count, 9);
  ASSERT_TRUE(c.rational());
  EXPECT_EQ(c.knots.knots(), (std::vector<double>{0, 0, 0, 1, 1, 2, 2, 3, 3, 4, 4, 4}));
  auto [a, b] = domain(c.knots);
  double worst = 0;
  for (int k = 0; k <= 4000; ++k) {
    auto p = evaluate(c, a + (b - a) * k / 4000.0);
    worst = std::max(worst, std::abs(std::hypot(p[0], p[1]) - 1.0));
  }
  EXPECT_LE(worst, 1e-14);
  // And it stays a circle through subdivision (rational data subdivided homogeneously).
  SubdivideOptions opt;
  opt.levels = 3;
  const Curve fine = subdivide(c, opt);
  for (int k = 0; k <= 1000; ++k) {
    auto p = evaluate(fine, a + (b - a) * k / 1000.0);
    EXPECT_NEAR(std::hypot(p[0], p[1]), 1.0, 1e-14);
  }
}

TEST(Samples, SmallSurface_ClampedBicubicFiveBySix) {
  const Surface s = std::get<Surface>(load_json_model(data("surface-small.json")));
  EXPECT_EQ(s.u.degree, 3);
  EXPECT_EQ(s.v.degree, 3);
  EXPECT_EQ(s.points.nu, 5);
  EXPECT_EQ(s.points.nv, 6);
  EXPECT_EQ(s.points.dim, 3);
  // Clamped: corner control points are interpolated.
  auto [ua, ub] = domain(s.u);
  auto [va, vb] = domain(s.v);
  auto corner = test::evaluate_surface(s, ub, vb);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(corner[std::size_t(k)], s.points.point(4, 5)[k], 1e-14);
  corner = test::evaluate_surface(s, ua, va);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(corner[std::size_t(k)], s.points.point(0, 0)[k], 1e-14);
}

}  // namespace
}  // namespace nurbsub
