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

// ---- Surface and mesh pictures --------------------------------------------------------------

namespace nurbsub {
namespace {

std::vector<Surface> surface_levels(const Surface& s, int count) {
  std::vector<Surface> levels{s};
  for (int l = 1; l < count; ++l) levels.push_back(subdivide(levels.back()));
  return levels;
}

std::size_t faces_of(const Surface& s) {
  const Index fu = s.u.periodic ? s.points.nu : s.points.nu - 1, fv = s.v.periodic ? s.points.nv : s.points.nv - 1;
  return std::size_t(fu * fv);
}

TEST(SurfaceLevelsSvg, OneFacePerNetFaceAndIsolinesPerPanel) {
  const Surface s = std::get<Surface>(load_json_model(std::string(NURBSUB_DATA_DIR) + "/surface-small.json"));
  const auto levels = surface_levels(s, 3);
  NetPictureOptions opt;
  opt.isolines = 5;
  opt.isoline_samples = 20;
  const std::string svg = surface_levels_svg(levels, opt);
  EXPECT_EQ(svg.rfind("<?xml", 0), 0u);
  EXPECT_EQ(svg.substr(svg.size() - 7), "</svg>\n");
  std::size_t faces = 0;
  for (const Surface& l : levels) faces += faces_of(l);
  EXPECT_EQ(test::count_of(svg, "<polygon class=\"face\""), faces);
  EXPECT_EQ(test::count_of(svg, "<polyline class=\"isoline\""), levels.size() * 10);
  for (std::size_t k = 0; k < levels.size(); ++k)
    EXPECT_NE(svg.find("level " + std::to_string(k) + ": " + std::to_string(levels[k].points.nu) + " x " +
                       std::to_string(levels[k].points.nv) + " points"),
              std::string::npos);
  // Clamped bicubic: the boundary strips have zero-length intervals, drawn in red and in the legend.
  EXPECT_NE(svg.find("fill=\"#e41a1c\""), std::string::npos);
  EXPECT_NE(svg.find("zero-length strip"), std::string::npos);
  // Each isoline has its samples.
  const auto at = svg.find("<polyline class=\"isoline\"");
  const auto pts = svg.substr(svg.find("points=\"", at) + 8);
  EXPECT_EQ(test::count_of(pts.substr(0, pts.find('"')), ","), 20u);
}

TEST(SurfaceLevelsSvg, PeriodicDirectionsCloseTheNet) {
  std::mt19937_64 rng(3);
  const Surface s = test::random_surface(rng, 3, 6, true, 2, 5, true, false, false);
  const std::string svg = surface_levels_svg({s});
  EXPECT_EQ(test::count_of(svg, "<polygon class=\"face\""), 30u);  // 6 x 5 faces, wrapping both ways
  EXPECT_EQ(test::count_of(svg, "<polyline class=\"isoline\""), 0u);
  // Uniform-free random intervals: no zero strip, so no red.
  EXPECT_EQ(svg.find("#e41a1c"), std::string::npos);
}

TEST(SurfaceLevelsSvg, PlainFacesWithoutColours) {
  const Surface s = std::get<Surface>(load_json_model(std::string(NURBSUB_DATA_DIR) + "/surface-small.json"));
  NetPictureOptions opt;
  opt.colour_by_interval = false;
  const std::string svg = surface_levels_svg({s}, opt);
  EXPECT_EQ(test::count_of(svg, "fill=\"#dcdcdc\""), faces_of(s));
  EXPECT_EQ(svg.find("knot-interval area"), std::string::npos);
}

TEST(SurfaceLevelsSvg, BadRequestsAreUsageErrors) {
  EXPECT_THROW(surface_levels_svg({}), UsageError);
  const Surface s = std::get<Surface>(load_json_model(std::string(NURBSUB_DATA_DIR) + "/surface-small.json"));
  NetPictureOptions opt;
  opt.isolines = 3;
  opt.isoline_samples = 1;
  EXPECT_THROW(surface_levels_svg({s}, opt), UsageError);
  if (png_available()) {
    EXPECT_THROW(surface_levels_png({s}, 8), UsageError);
  } else {
    EXPECT_THROW(surface_levels_png({s}, 800), UsageError);
  }
}

TEST(SurfaceLevelsPng, IsAPngOfTheAskedWidth) {
  if (!png_available()) GTEST_SKIP() << "built without cairo";
  const Surface s = std::get<Surface>(load_json_model(std::string(NURBSUB_DATA_DIR) + "/surface-small.json"));
  const std::string png = surface_levels_png(surface_levels(s, 2), 640);
  ASSERT_GT(png.size(), 33u);
  EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  EXPECT_EQ(png.substr(12, 4), "IHDR");
  const auto be32 = [&](std::size_t at) {
    return (std::uint32_t(std::uint8_t(png[at])) << 24) | (std::uint32_t(std::uint8_t(png[at + 1])) << 16) |
           (std::uint32_t(std::uint8_t(png[at + 2])) << 8) | std::uint32_t(std::uint8_t(png[at + 3]));
  };
  EXPECT_EQ(be32(16), 640u);
  EXPECT_GT(be32(20), 50u);
  EXPECT_EQ(png.substr(png.size() - 8, 4), "IEND");
}

}  // namespace
}  // namespace nurbsub
