// SVG plots: one polyline per level, a legend, the exact curve, and a view box that fits.
#include "nurbsub/formats/svg.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <map>

#include "nurbsub/formats/json_model.hpp"
#include "nurbsub/kernel/errors.hpp"
#include "test_util.hpp"

namespace nurbsub {
namespace {

std::vector<Curve> levels_of(const Curve& c, int count) {
  std::vector<Curve> levels{c};
  SubdivideOptions opt;
  for (int l = 1; l < count; ++l) levels.push_back(subdivide(levels.back(), opt));
  return levels;
}

const Curve& sample_curve(const std::string& name) {
  static std::map<std::string, Curve> cache;
  auto it = cache.find(name);
  if (it == cache.end())
    it = cache.emplace(name, std::get<Curve>(load_json_model(std::string(NURBSUB_DATA_DIR) + "/" + name))).first;
  return it->second;
}

TEST(CurveLevelsSvg, CubicLevels_OnePolylinePerLevelAndLegend) {
  const Curve& c = sample_curve("curve-cubic-nonuniform.json");
  const auto levels = levels_of(c, 4);
  const std::string svg = curve_levels_svg(levels, c, 400);
  EXPECT_EQ(svg.rfind("<?xml", 0), 0u);
  EXPECT_NE(svg.find("<svg xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"0 0 "), std::string::npos);
  EXPECT_EQ(svg.substr(svg.size() - 7), "</svg>\n");
  EXPECT_EQ(test::count_of(svg, "<polyline"), levels.size());
  EXPECT_EQ(test::count_of(svg, "<path"), 1u);
  for (std::size_t k = 0; k < levels.size(); ++k)
    EXPECT_NE(svg.find("level " + std::to_string(k) + ": " + std::to_string(levels[k].points.count) + " points"),
              std::string::npos)
        << k;
  EXPECT_EQ(test::count_of(svg, "<circle"), std::size_t(c.points.count + levels[1].points.count +
                                                          levels[2].points.count + levels[3].points.count));
  // Keep one for looking at in a browser, in the test's temporary folder.
  std::ofstream(::testing::TempDir() + "io_test_cubic_levels.svg") << svg;
}

TEST(CurveLevelsSvg, PeriodicLevels_ClosedPolylines) {
  const Curve& c = sample_curve("curve-periodic-quadratic.json");
  const std::string svg = curve_levels_svg(levels_of(c, 3), c, 300);
  EXPECT_EQ(test::count_of(svg, "<polyline"), 3u);
  // Each polyline ends where it starts.
  for (std::size_t p = svg.find("points=\""); p != std::string::npos; p = svg.find("points=\"", p + 1)) {
    const std::size_t b = p + 8, e = svg.find('"', b);
    const std::string pts = svg.substr(b, e - b);
    const std::string first = pts.substr(0, pts.find(' ')), last = pts.substr(pts.rfind(' ') + 1);
    EXPECT_EQ(first, last);
  }
}

// The numbers of an attribute value such as points="1,2 3,4" or d="M1 2 L3 4".
std::vector<double> numbers_in(const std::string& value) {
  std::vector<double> v;
  std::string token;
  for (char ch : value + " ") {
    if ((ch >= '0' && ch <= '9') || ch == '.' || ch == '-' || ch == 'e') {
      token += ch;
    } else if (!token.empty()) {
      v.push_back(std::stod(token));
      token.clear();
    }
  }
  return v;
}

std::vector<std::string> attribute_values(const std::string& svg, const std::string& name) {
  std::vector<std::string> values;
  const std::string key = " " + name + "=\"";
  for (std::size_t p = svg.find(key); p != std::string::npos; p = svg.find(key, p + 1)) {
    const std::size_t b = p + key.size();
    values.push_back(svg.substr(b, svg.find('"', b) - b));
  }
  return values;
}

TEST(CurveLevelsSvg, ThreeDimensionalCurve_ProjectedInsideViewBox) {
  std::mt19937_64 rng(8);
  Curve c = test::random_curve(rng, 3, 6, 3, false, true, true);
  const std::string svg = curve_levels_svg(levels_of(c, 2), c, 100);
  EXPECT_EQ(test::count_of(svg, "<polyline"), 2u);
  const std::vector<double> box = numbers_in(attribute_values(svg, "viewBox").at(0));
  ASSERT_EQ(box.size(), 4u);
  std::vector<double> xy;
  for (const auto& v : attribute_values(svg, "points")) {
    auto n = numbers_in(v);
    xy.insert(xy.end(), n.begin(), n.end());
  }
  auto d = numbers_in(attribute_values(svg, "d").at(0));
  xy.insert(xy.end(), d.begin(), d.end());
  ASSERT_EQ(xy.size() % 2, 0u);
  ASSERT_GT(xy.size(), 2u * (6 + 101));
  for (std::size_t i = 0; i < xy.size(); i += 2) {
    EXPECT_GT(xy[i], 0.0);
    EXPECT_LT(xy[i], box[2]);
    EXPECT_GT(xy[i + 1], 0.0);
    EXPECT_LT(xy[i + 1], box[3]);
  }
  // Clamped ends: the drawn curve starts and ends on the drawn control polygon of level 0.
  const auto polygon = numbers_in(attribute_values(svg, "points").at(0));
  EXPECT_NEAR(d[0], polygon[0], 0.011);
  EXPECT_NEAR(d[1], polygon[1], 0.011);
  EXPECT_NEAR(d[d.size() - 2], polygon[polygon.size() - 2], 0.011);
  EXPECT_NEAR(d[d.size() - 1], polygon[polygon.size() - 1], 0.011);
}

TEST(CurveLevelsSvg, NoLevels_ExactCurveOnly) {
  const Curve& c = sample_curve("curve-rational-circle.json");
  const std::string svg = curve_levels_svg({}, c, 200);
  EXPECT_EQ(test::count_of(svg, "<polyline"), 0u);
  EXPECT_EQ(test::count_of(svg, "<path"), 1u);
}

TEST(CurveLevelsSvg, TooFewSamples_ThrowsUsageError) {
  const Curve& c = sample_curve("curve-rational-circle.json");
  EXPECT_THROW(curve_levels_svg({c}, c, 1), UsageError);
}

}  // namespace
}  // namespace nurbsub
