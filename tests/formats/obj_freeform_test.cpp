// OBJ free-form: hand-written files checked against independently known values (bilinear and
// Bezier patches, a rational quarter circle), round trips, periodic unwrapping, and errors.
#include "nurbsub/formats/obj_freeform.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>

#include "nurbsub/formats/atomic_file.hpp"
#include "nurbsub/kernel/errors.hpp"
#include "test_util.hpp"

namespace nurbsub {
namespace {

using test::bits;

// Non-planar so that a transposed grid or a swapped corner shows.
const char* kBilinear = R"(# a bilinear patch, with statements a free-form reader must skip
mtllib patch.mtl
o patch
v 0 0 0
v 2 0 1
v 0 3 2
v 2 3 7
vt 0 0
vn 0 0 1
g patch
s off
usemtl grey
cstype bspline
deg 1 1
surf 0 1 0 1 1 2 3 4
parm u 0 0 1 1
parm v 0 0 1 1
end
f 1 2 4 3
)";

TEST(ObjRead, BilinearPatch_ControlPointsUFastestAndExactValues) {
  Model m = read_obj_freeform(kBilinear, "patch.obj");
  ASSERT_TRUE(is_surface(m));
  const Surface& s = std::get<Surface>(m);
  ASSERT_EQ(s.points.nu, 2);
  ASSERT_EQ(s.points.nv, 2);
  EXPECT_FALSE(s.rational());
  // OBJ lists control points u fastest: vertex 2 is (i, j) = (1, 0), vertex 3 is (0, 1).
  const double P[2][2][3] = {{{0, 0, 0}, {0, 3, 2}}, {{2, 0, 1}, {2, 3, 7}}};
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j)
      for (int k = 0; k < 3; ++k) EXPECT_EQ(s.points.point(i, j)[k], P[i][j][k]) << i << " " << j << " " << k;
  // S(u, v) = (1-u)(1-v) P00 + u(1-v) P10 + (1-u) v P01 + u v P11.
  for (double u : {0.0, 0.25, 0.5, 1.0})
    for (double v : {0.0, 0.75, 1.0}) {
      auto q = test::evaluate_surface(s, u, v);
      for (int k = 0; k < 3; ++k) {
        double want = (1 - u) * (1 - v) * P[0][0][k] + u * (1 - v) * P[1][0][k] + (1 - u) * v * P[0][1][k] +
                      u * v * P[1][1][k];
        EXPECT_NEAR(q[std::size_t(k)], want, 1e-14) << u << " " << v << " " << k;
      }
    }
}

TEST(ObjRead, BicubicBezierPatch_CornersAndBoundaryCurve) {
  // Vertex (i, j) = (i, j, i * j + 10 * j) for i, j in 0..3, listed u (i) fastest.
  std::string obj = "cstype bspline\ndeg 3 3\n";
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 4; ++i) obj += "v " + std::to_string(i) + " " + std::to_string(j) + " " + std::to_string(i * j + 10 * j) + "\n";
  obj += "surf 0 1 0 1";
  for (int k = 1; k <= 16; ++k) obj += " " + std::to_string(k);
  obj += "\nparm u 0 0 0 0 1 1 1 1\nparm v 0 0 0 0 1 1 1 1\nend\n";
  const Surface s = std::get<Surface>(read_obj_freeform(obj, "bezier.obj"));
  auto P = [](int i, int j) { return std::vector<double>{double(i), double(j), double(i * j + 10 * j)}; };
  auto expect_near = [](const std::vector<double>& a, const std::vector<double>& b, const char* what) {
    for (std::size_t k = 0; k < 3; ++k) EXPECT_NEAR(a[k], b[k], 1e-13) << what << " " << k;
  };
  expect_near(test::evaluate_surface(s, 0, 0), P(0, 0), "S(0,0)");
  expect_near(test::evaluate_surface(s, 1, 0), P(3, 0), "S(1,0)");
  expect_near(test::evaluate_surface(s, 0, 1), P(0, 3), "S(0,1)");
  expect_near(test::evaluate_surface(s, 1, 1), P(3, 3), "S(1,1)");
  // Along v = 1 the surface is the Bezier curve of row j = 3: Bernstein form at u = 0.3.
  const double u = 0.3, b[4] = {std::pow(1 - u, 3), 3 * u * std::pow(1 - u, 2), 3 * u * u * (1 - u), u * u * u};
  std::vector<double> want(3, 0.0);
  for (int i = 0; i < 4; ++i)
    for (std::size_t k = 0; k < 3; ++k) want[k] += b[i] * P(i, 3)[k];
  expect_near(test::evaluate_surface(s, u, 1), want, "S(0.3,1)");
}

TEST(ObjRead, RationalQuarterCircle_OnTheCircle) {
  const char* obj = R"(cstype rat bspline
deg 2
v 1 0 0 1
v 1 1 0 0.70710678118654757
v 0 1 0 1
curv 0 1 1 2 3
parm u 0 0 0 1 1 1
end
)";
  const Curve c = std::get<Curve>(read_obj_freeform(obj, "arc.obj"));
  ASSERT_TRUE(c.rational());
  EXPECT_EQ(c.points.dim, 3);
  for (int k = 0; k <= 20; ++k) {
    auto p = evaluate(c, k / 20.0);
    EXPECT_NEAR(std::hypot(p[0], p[1]), 1.0, 1e-15) << k;
    EXPECT_EQ(p[2], 0.0);
  }
}

TEST(ObjRead, RelativeIndicesContinuationsAndSlashes) {
  const char* obj = "v 9 9 9\nv 0 0 0 # origin\nv 1 2 3\nv 2 0 1\r\nv 3 3 3\n"
                    "cstype bspline\ndeg 2\n"
                    "curv 0.0 1.0 -4/1 \\\n  -3//2 -2/3/4 -1\n"
                    "parm u 0 0 0 \\\n 0.5 1 1 1\nend\n";
  const Curve c = std::get<Curve>(read_obj_freeform(obj, "rel.obj"));
  ASSERT_EQ(c.points.count, 4);
  EXPECT_EQ(c.points.point(0)[0], 0.0);
  EXPECT_EQ(c.points.point(1)[1], 2.0);
  EXPECT_EQ(c.points.point(3)[2], 3.0);
  EXPECT_EQ(c.knots.knots(), (std::vector<double>{0, 0, 0, 0.5, 1, 1, 1}));
}

TEST(ObjRead, TrimmingCurve2Element_Skipped) {
  const char* obj = "vp 0 0\nvp 1 1\ncstype bspline\ndeg 1\ncurv2 1 2\nparm u 0 0 1 1\nend\n"
                    "v 0 0 0\nv 1 0 0\ndeg 1\ncurv 0 1 1 2\nparm u 0 0 1 1\nend\n";
  EXPECT_EQ(std::get<Curve>(read_obj_freeform(obj, "t.obj")).points.count, 2);
}

TEST(ObjDetect, LooksLikeObjFreeform) {
  EXPECT_TRUE(looks_like_obj_freeform(kBilinear));
  EXPECT_TRUE(looks_like_obj_freeform("  cstype rat bspline\n"));
  EXPECT_FALSE(looks_like_obj_freeform(R"({"type": "curve", "cstype": 1})"));
  EXPECT_FALSE(looks_like_obj_freeform("v 0 0 0\nf 1 2 3\n# cstype bspline\n"));
}

TEST(ObjRoundTrip, OpenCurvesAndSurfaces_CoordinatesAndWeightsBitExact) {
  std::mt19937_64 rng(11);
  for (int degree = 1; degree <= 5; ++degree)
    for (bool clamped : {false, true})
      for (bool rational : {false, true}) {
        Curve c = test::random_curve(rng, degree, degree + 4, 3, false, clamped, rational);
        const std::string text = write_obj_freeform(c);
        ASSERT_TRUE(looks_like_obj_freeform(text));
        const Curve back = std::get<Curve>(read_obj_freeform(text, "c.obj"));
        test::expect_bits_equal(c.points.coords, back.points.coords, "coords");
        test::expect_bits_equal(c.weights, back.weights, "weights");
        // Intervals are re-derived from the knots (differences): equal to rounding.
        const auto a = c.knots.knots(), b = back.knots.knots();
        for (std::size_t i = 0; i < a.size(); ++i) EXPECT_NEAR(a[i], b[i], 1e-14 * (1 + std::abs(a[i])));
        EXPECT_EQ(write_obj_freeform(back), text);
      }
  Surface s = test::random_surface(rng, 3, 6, false, 2, 5, false, true, true);
  const Surface back = std::get<Surface>(read_obj_freeform(write_obj_freeform(s), "s.obj"));
  test::expect_bits_equal(s.points.coords, back.points.coords, "coords");
  test::expect_bits_equal(s.weights, back.weights, "weights");
  EXPECT_EQ(back.u.degree, 3);
  EXPECT_EQ(back.v.degree, 2);
}

TEST(ObjWrite, TwoDimensionalCurve_PaddedWithZero) {
  std::mt19937_64 rng(2);
  Curve c = test::random_curve(rng, 2, 5, 2, false, true, false);
  const Curve back = std::get<Curve>(read_obj_freeform(write_obj_freeform(c), "2d.obj"));
  ASSERT_EQ(back.points.dim, 3);
  for (Index i = 0; i < 5; ++i) {
    EXPECT_EQ(bits(back.points.point(i)[0]), bits(c.points.point(i)[0]));
    EXPECT_EQ(bits(back.points.point(i)[1]), bits(c.points.point(i)[1]));
    EXPECT_EQ(back.points.point(i)[2], 0.0);
  }
}

TEST(ObjWrite, PeriodicCurve_UnwrappedToSameCurve) {
  std::mt19937_64 rng(4);
  for (int degree = 1; degree <= 5; ++degree) {
    Curve c = test::random_curve(rng, degree, 7, 3, true, false, degree % 2 == 0);
    const std::string text = write_obj_freeform(c);
    EXPECT_NE(text.find("periodic"), std::string::npos);
    EXPECT_EQ(test::count_of(text, "\nv "), 7u) << "vertices are reused cyclically, not copied";
    const Curve open = std::get<Curve>(read_obj_freeform(text, "p.obj"));
    EXPECT_FALSE(open.knots.periodic);
    EXPECT_EQ(open.points.count, 7 + degree);
    auto [a, b] = domain(c.knots);
    for (int k = 0; k <= 50; ++k) {
      double t = a + (b - a) * k / 50.0;
      auto p = evaluate(c, t), q = evaluate(open, t);
      for (std::size_t i = 0; i < 3; ++i) EXPECT_NEAR(p[i], q[i], 1e-12) << "degree " << degree << " t " << t;
    }
  }
}

TEST(ObjWrite, PeriodicQuadratic_KnotPointsMatchBlossomFormula) {
  // Independent of the kernel's evaluation: a quadratic's point at the knot between the intervals
  // of P_{i-1} and P_i is (h_i P_{i-1} + h_{i-1} P_i) / (h_{i-1} + h_i), and that knot is at
  // parameter h_0 + ... + h_{i-1} (parameter 0 starts the interval of point 0).
  std::mt19937_64 rng(12);
  const Curve c = test::random_curve(rng, 2, 6, 2, true, false, false);
  const Curve open = std::get<Curve>(read_obj_freeform(write_obj_freeform(c), "q.obj"));
  const auto& h = c.knots.intervals;
  double t = 0;
  for (Index i = 0; i < 6; ++i) {
    const Index prev = (i + 5) % 6;
    const double hl = h[std::size_t(prev)], hr = h[std::size_t(i)];
    auto q = evaluate(open, t);
    for (int k = 0; k < 2; ++k) {
      double want = (hr * c.points.point(prev)[k] + hl * c.points.point(i)[k]) / (hl + hr);
      EXPECT_NEAR(q[std::size_t(k)], want, 1e-12) << "knot " << i;
    }
    t += hr;
  }
}

TEST(ObjWrite, PeriodicUniformCubic_PointAtZeroIsOneFourOne) {
  // Uniform cubic: the point at the knot centred on P_0 (parameter 0) is (P_{n-1} + 4 P_0 + P_1) / 6.
  Curve c;
  c.knots = Direction::periodic_from_intervals(3, std::vector<double>(5, 1.0));
  c.points = PointArray(5, 3);
  for (Index i = 0; i < 5; ++i)
    for (int k = 0; k < 3; ++k) c.points.point(i)[k] = double((i + 1) * (k + 2) % 7);
  const Curve open = std::get<Curve>(read_obj_freeform(write_obj_freeform(c), "u.obj"));
  auto q = evaluate(open, 0.0);
  for (int k = 0; k < 3; ++k)
    EXPECT_NEAR(q[std::size_t(k)], (c.points.point(4)[k] + 4 * c.points.point(0)[k] + c.points.point(1)[k]) / 6, 1e-14);
}

TEST(ObjWrite, PeriodicSurface_UnwrappedToSameSurface) {
  std::mt19937_64 rng(6);
  Surface s = test::random_surface(rng, 3, 5, true, 2, 4, false, true, true);
  const Surface open = std::get<Surface>(read_obj_freeform(write_obj_freeform(s), "ps.obj"));
  EXPECT_EQ(open.points.nu, 5 + 3);
  EXPECT_EQ(open.points.nv, 4);
  auto [ua, ub] = domain(s.u);
  auto [va, vb] = domain(s.v);
  for (int i = 0; i <= 8; ++i)
    for (int j = 0; j <= 8; ++j) {
      double u = ua + (ub - ua) * i / 8.0, v = va + (vb - va) * j / 8.0;
      auto p = test::evaluate_surface(s, u, v), q = test::evaluate_surface(open, u, v);
      for (std::size_t k = 0; k < 3; ++k) EXPECT_NEAR(p[k], q[k], 1e-12) << u << " " << v;
    }
}

TEST(ObjWrite, FourDimensionalPoints_ThrowInputError) {
  std::mt19937_64 rng(1);
  EXPECT_THROW(write_obj_freeform(test::random_curve(rng, 1, 3, 4, false, true, false)), InputError);
}

TEST(ObjLoad, LoadModel_DetectsFormat) {
  char dir[] = "/tmp/nurbsub-obj-XXXXXX";
  ASSERT_NE(mkdtemp(dir), nullptr);
  const std::string obj = std::string(dir) + "/patch.obj", json = std::string(dir) + "/curve.json";
  write_file_atomic(obj, kBilinear);
  write_file_atomic(json, R"({"type": "curve", "degree": 1, "knots": [0, 0, 1, 1], "points": [[0], [1]]})");
  EXPECT_TRUE(is_surface(load_model(obj)));
  EXPECT_TRUE(is_curve(load_model(json)));
  std::filesystem::remove_all(dir);
}

struct ObjErrorCase {
  std::string name;
  std::string text;
  std::vector<std::string> fragments;
};

const std::string kCurveHead = "v 0 0 0\nv 1 0 0\nv 2 1 0\nv 3 0 0\ncstype bspline\ndeg 2\n";  // lines 1-6

// Test names, not bytes, in gtest's output.
void PrintTo(const ObjErrorCase& c, std::ostream* os) { *os << c.name; }

std::vector<ObjErrorCase> obj_error_cases() {
  return {
      {"BadNumber", "v 0 x 0\n", {"bad.obj:1: ", "expected a number, got 'x'"}},
      {"OutOfRangeNumber", "v 0 1e999 0\n", {"bad.obj:1: ", "out of the range"}},
      {"VertexArity", "v 0 0\n", {"bad.obj:1: ", "x y z"}},
      {"UnsupportedCstype", "v 0 0 0\ncstype bezier\ndeg 1\ncurv 0 1 1 1\nend\n", {"bad.obj:4: ", "not supported"}},
      {"NoCstype", "v 0 0 0\ndeg 1\ncurv 0 1 1 1\nend\n", {"bad.obj:3: ", "before any cstype"}},
      {"NoDeg", "v 0 0 0\ncstype bspline\ncurv 0 1 1 1\nend\n", {"bad.obj:3: ", "before any deg"}},
      {"BadDegree", "cstype bspline\ndeg 0\n", {"bad.obj:2: ", "degree 0"}},
      {"IndexZero", kCurveHead + "curv 0 1 0 1 2 3\nparm u 0 0 0 1 2 2 2\nend\n", {"bad.obj:7: ", "index 0"}},
      {"IndexTooLarge", kCurveHead + "curv 0 1 1 2 3 9\nparm u 0 0 0 1 2 2 2\nend\n", {"bad.obj:7: ", "vertex index 9"}},
      {"RelativeIndexTooFar", kCurveHead + "curv 0 1 -1 -2 -3 -5\nparm u 0 0 0 1 2 2 2\nend\n", {"bad.obj:7: ", "-5"}},
      {"KnotCount", kCurveHead + "curv 0 1 1 2 3 4\nparm u 0 0 0 1 2 2\nend\n", {"bad.obj:8: ", "need points + degree + 1 = 7"}},
      {"DecreasingKnots", kCurveHead + "curv 0 1 1 2 3 4\nparm u 0 0 0 2 1 2 2\nend\n", {"bad.obj:8: ", "less than"}},
      {"InteriorMultiplicity", kCurveHead + "curv 0 1 1 2 3 4\nparm u 0 0 1 1 1 2 2\nend\n",
       {"bad.obj:8: parm u: ", "multiplicity 3"}},
      {"MissingParm", kCurveHead + "curv 0 1 1 2 3 4\nend\n", {"bad.obj:7: ", "no parm u"}},
      {"MissingEnd", kCurveHead + "curv 0 1 1 2 3 4\nparm u 0 0 0 1 2 2 2\n", {"bad.obj:7: ", "no matching end"}},
      {"EndWithoutElement", "end\n", {"bad.obj:1: ", "end without"}},
      {"ParmOutsideElement", "parm u 0 1\n", {"bad.obj:1: ", "outside"}},
      {"NoElement", "v 0 0 0\ncstype bspline\n", {"bad.obj: ", "no curv or surf"}},
      {"SecondElement",
       kCurveHead + "curv 0 1 1 2 3 4\nparm u 0 0 0 1 2 2 2\nend\ncurv 0 1 1 2 3 4\nparm u 0 0 0 1 2 2 2\nend\n",
       {"bad.obj:10: ", "a second curv", "line 7"}},
      {"SurfaceCount", kCurveHead + "deg 1 1\nsurf 0 1 0 1 1 2 3\nparm u 0 0 1 1\nparm v 0 0 1 1\nend\n",
       {"bad.obj:8: ", "surf lists 3 control vertices", "2 x 2"}},
      {"SurfaceOneDegree", kCurveHead + "surf 0 1 0 1 1 2 3 4\n", {"bad.obj:7: ", "two degrees"}},
      {"RationalWeightZero", "v 0 0 0 1\nv 1 0 0 0\ncstype rat bspline\ndeg 1\ncurv 0 1 1 2\nparm u 0 0 1 1\nend\n",
       {"bad.obj:2: ", "weight 0"}},
      {"NestedElement", kCurveHead + "curv 0 1 1 2 3 4\ncurv 0 1 1 2 3 4\n", {"bad.obj:8: ", "inside another element"}},
  };
}

class ObjMalformed : public ::testing::TestWithParam<ObjErrorCase> {};

TEST_P(ObjMalformed, ThrowsInputErrorNamingFileAndLine) {
  const ObjErrorCase& c = GetParam();
  try {
    read_obj_freeform(c.text, "bad.obj");
    FAIL() << "accepted: " << c.text;
  } catch (const InputError& e) {
    const std::string m = e.what();
    for (const std::string& f : c.fragments) EXPECT_NE(m.find(f), std::string::npos) << "'" << f << "' not in: " << m;
  }
}

INSTANTIATE_TEST_SUITE_P(AllKinds, ObjMalformed, ::testing::ValuesIn(obj_error_cases()),
                         [](const ::testing::TestParamInfo<ObjErrorCase>& i) { return i.param.name; });

}  // namespace
}  // namespace nurbsub
