// JSON model format: bit-exact round trips, the knots/intervals rules, and one test per kind of
// malformed input, each checking the exception type and that the message names the location.
#include "nurbsub/formats/json_model.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>

#include "nurbsub/formats/atomic_file.hpp"
#include "nurbsub/kernel/errors.hpp"
#include "formats/json_read.hpp"
#include "test_util.hpp"

namespace nurbsub {
namespace {

using test::bits;
using test::expect_identical;

Model round_trip(const Model& m) { return read_json_model(write_json_model(m), "round-trip.json"); }

TEST(JsonRoundTrip, RandomCurves_AllKinds_BitExact) {
  std::mt19937_64 rng(20240611);
  for (int degree = 1; degree <= 6; ++degree)
    for (int kind = 0; kind < 3; ++kind)  // 0 open unclamped, 1 clamped, 2 periodic
      for (bool rational : {false, true})
        for (int dim : {1, 2, 3, 4}) {
          SCOPED_TRACE("degree " + std::to_string(degree) + " kind " + std::to_string(kind) +
                       (rational ? " rational" : "") + " dim " + std::to_string(dim));
          Index points = degree + 1 + Index(rng() % 6);
          Curve c = test::random_curve(rng, degree, points, dim, kind == 2, kind == 1, rational);
          std::string text = write_json_model(c);
          Model back = read_json_model(text, "curve.json");
          expect_identical(Model(c), back);
          EXPECT_EQ(write_json_model(back), text) << "writing is not idempotent";
        }
}

TEST(JsonRoundTrip, RandomSurfaces_AllKinds_BitExact) {
  std::mt19937_64 rng(7);
  for (int du = 1; du <= 4; ++du)
    for (int dv = 1; dv <= 4; ++dv)
      for (int kind = 0; kind < 4; ++kind) {
        const bool pu = kind == 1 || kind == 3, pv = kind == 2 || kind == 3;
        SCOPED_TRACE("degrees " + std::to_string(du) + " " + std::to_string(dv) + " kind " +
                     std::to_string(kind));
        Surface s = test::random_surface(rng, du, du + 2, pu, dv, dv + 3, pv, kind == 0, (du + dv) % 2 == 0);
        expect_identical(Model(s), round_trip(s));
      }
}

TEST(JsonRoundTrip, SubdividedCurveAndSurface_IntervalsBitExact) {
  // Subdivision output has normalised (zero) outer intervals and tiny ones after a few levels.
  std::mt19937_64 rng(3);
  Curve c = test::random_curve(rng, 3, 9, 2, false, true, true);
  SubdivideOptions opt;
  opt.levels = 4;
  Curve fine = subdivide(c, opt);
  expect_identical(Model(fine), round_trip(fine));
  Curve p = test::random_curve(rng, 2, 7, 3, true, false, false);
  expect_identical(Model(subdivide(p, opt)), round_trip(subdivide(p, opt)));
  Surface s = test::random_surface(rng, 3, 5, false, 2, 4, true, true, true);
  opt.levels = 2;
  Surface sf = subdivide(s, opt);
  expect_identical(Model(sf), round_trip(sf));
}

TEST(JsonRoundTrip, ExtremeDoubles_BitExact) {
  const double values[] = {0.1,
                           1.0 / 3.0,
                           -0.0,
                           0.0,
                           std::numeric_limits<double>::denorm_min(),
                           std::numeric_limits<double>::min(),
                           std::numeric_limits<double>::max(),
                           -std::numeric_limits<double>::max(),
                           1e-300,
                           123456789.123456789,
                           9007199254740993.0,
                           18446744073709551616.0,
                           1e22,
                           5e-324 * 3,
                           std::nextafter(1.0, 2.0),
                           -std::nextafter(0.5, 0.0)};
  const Index n = Index(std::size(values));
  Curve c;
  c.knots = Direction::uniform(1, n, false);
  c.points = PointArray(n, 1);
  for (Index i = 0; i < n; ++i) c.points.point(i)[0] = values[i];
  expect_identical(Model(c), round_trip(c));
}

TEST(JsonRoundTrip, RandomBitPatterns_BitExact) {
  // Arbitrary finite doubles, all exponents and mantissas.
  std::mt19937_64 rng(99);
  const Index n = 4000;
  Curve c;
  c.knots = Direction::uniform(3, n, true);
  c.points = PointArray(n, 2);
  for (double& x : c.points.coords) {
    do x = std::bit_cast<double>(rng());
    while (!std::isfinite(x));
  }
  expect_identical(Model(c), round_trip(c));
}

TEST(JsonRoundTrip, NlohmannDefaultDump_IsShortestRoundTrip) {
  // The reader relies on nlohmann's parser; its writer agrees with ours on round trips.
  std::mt19937_64 rng(5);
  for (int i = 0; i < 20000; ++i) {
    double x;
    do x = std::bit_cast<double>(rng());
    while (!std::isfinite(x));
    const double back = nlohmann::json::parse(nlohmann::json(x).dump()).get<double>();
    ASSERT_EQ(bits(x), bits(back)) << x;
  }
}

TEST(JsonWrite, OpenDirection_HasKnotsAndIntervals) {
  Curve c;
  c.knots = Direction::open_from_knots(2, std::vector<double>{1, 1, 1, 2, 4, 4, 4});
  c.points = PointArray(4, 2);
  nlohmann::json j = nlohmann::json::parse(write_json_model(c));
  EXPECT_EQ(j["type"], "curve");
  EXPECT_EQ(j["degree"], 2);
  EXPECT_EQ(j["knots"], (std::vector<double>{1, 1, 1, 2, 4, 4, 4}));
  EXPECT_EQ(j["intervals"], (std::vector<double>{0, 0, 1, 2, 0, 0}));
  EXPECT_FALSE(j.contains("periodic"));
  EXPECT_FALSE(j.contains("weights"));
}

TEST(JsonWrite, PeriodicSurface_HasIntervalsOnlyAndRowsOfPoints) {
  Surface s;
  s.u = Direction::periodic_from_intervals(3, {1, 2, 3, 4});
  s.v = Direction::uniform(1, 3, false);
  s.points = Grid(4, 3, 3);
  s.weights.assign(12, 2.0);
  nlohmann::json j = nlohmann::json::parse(write_json_model(s));
  EXPECT_EQ(j["u"]["periodic"], true);
  EXPECT_FALSE(j["u"].contains("knots"));
  EXPECT_EQ(j["u"]["intervals"], (std::vector<double>{1, 2, 3, 4}));
  EXPECT_TRUE(j["v"].contains("knots"));
  ASSERT_EQ(j["points"].size(), 4u);
  EXPECT_EQ(j["points"][0].size(), 3u);
  EXPECT_EQ(j["weights"][3].size(), 3u);
}

TEST(JsonWrite, NonFiniteCoordinate_ThrowsValidationError) {
  Curve c;
  c.knots = Direction::uniform(1, 2, false);
  c.points = PointArray(2, 2);
  c.points.point(1)[0] = std::nan("");
  EXPECT_THROW(write_json_model(c), ValidationError);
}

TEST(JsonRead, KnotsOnly_IntervalsAreDifferences) {
  Model m = read_json_model(R"({"type": "curve", "degree": 1, "knots": [5, 5, 5.5, 7, 7],
                                 "points": [[0], [1], [2]]})",
                            "k.json");
  const Curve& c = std::get<Curve>(m);
  EXPECT_EQ(c.knots.origin, 5.0);
  EXPECT_EQ(c.knots.intervals, (std::vector<double>{0, 0.5, 1.5, 0}));
  EXPECT_FALSE(c.rational());
}

TEST(JsonRead, KnotsAndIntervals_IntervalsAuthoritative) {
  // 0.1 + 0.2 != 0.3 in doubles: the knots agree to the tolerance, the intervals are kept as given.
  Model m = read_json_model(R"({"type": "curve", "degree": 1, "knots": [0, 0.1, 0.3, 0.6],
                                 "intervals": [0.1, 0.2, 0.3], "points": [[0], [1]]})",
                            "ki.json");
  const Curve& c = std::get<Curve>(m);
  EXPECT_EQ(c.knots.origin, 0.0);
  EXPECT_EQ(c.knots.intervals, (std::vector<double>{0.1, 0.2, 0.3}));
}

TEST(JsonRead, IntervalsOnlyWithOrigin_Accepted) {
  Model m = read_json_model(R"({"type": "curve", "degree": 1, "origin": -2, "intervals": [1, 1, 1],
                                 "points": [[0], [1]]})",
                            "i.json");
  const Curve& c = std::get<Curve>(m);
  EXPECT_EQ(c.knots.origin, -2.0);
  EXPECT_EQ(c.knots.knots(), (std::vector<double>{-2, -1, 0, 1}));
}

std::string model_error(const std::string& text) {
  try {
    (void)read_json_model(text, "u.json");
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(JsonRead, UnknownKeys_RefusedWithLineAndNearestKey) {
  // A typo would otherwise lose the weights unnoticed.
  EXPECT_EQ(model_error("{\"type\": \"curve\", \"degree\": 1, \"knots\": [0, 0, 1, 1],\n"
                        " \"points\": [[0, 1], [1, 0]],\n \"weigths\": [1, 2]}"),
            "u.json:3: unknown key \"weigths\" (did you mean \"weights\"?)");
  // In a direction object, located by its path (the same key at the top level is known).
  EXPECT_EQ(model_error(R"({"type": "surface", "points": [[[0], [1]], [[2], [3]]],
      "v": {"degree": 1, "knots": [0, 0, 1, 1]},
      "u": {"degree": 1, "knot": [0, 0, 1, 1]}})"),
            "u.json:3: u: unknown key \"knot\" (did you mean \"knots\"?)");
  // Nothing near: the known keys are listed.
  const std::string far = model_error(R"({"type": "curve", "degree": 1, "knots": [0, 0, 1, 1],
      "points": [[0, 1], [1, 0]], "colour": {"r": 1}})");
  EXPECT_EQ(far.rfind("u.json:2: unknown key \"colour\" (known keys: \"type\"", 0), 0u) << far;
  // A "note" is a comment, read and ignored.
  EXPECT_TRUE(is_curve(read_json_model(R"({"type": "curve", "note": "x", "degree": 1,
      "knots": [0, 0, 1, 1], "points": [[0, 1], [1, 0]]})", "u.json")));
}

TEST(JsonRead, NearestKey_ByEditDistance) {
  EXPECT_EQ(nearest_key("interval", {"degree", "intervals", "ratios"}), "intervals");
  EXPECT_EQ(nearest_key("degre", {"degree", "intervals"}), "degree");
  EXPECT_EQ(nearest_key("knost", {"knots", "points"}), "knots");  // two edits
  EXPECT_EQ(nearest_key("colour", {"degree", "knots", "points"}), "");
}

TEST(JsonRead, KeyLine_FollowsThePath) {
  const std::string text = R"({"a": [{"k": 1},
 {"k": 2}],
 "k": "[{,\"k\"}",
 "b": {"k": 3}})";
  EXPECT_EQ(json_key_line(text, "", "k"), 3);  // (not the "k" inside the string after it)
  EXPECT_EQ(json_key_line(text, "a[0]", "k"), 1);
  EXPECT_EQ(json_key_line(text, "a[1]", "k"), 2);
  EXPECT_EQ(json_key_line(text, "b", "k"), 4);
  EXPECT_EQ(json_key_line(text, "c", "k"), 0);
}

TEST(JsonRead, SurfaceLayout_PointsIAlongU) {
  Model m = read_json_model(R"({"type": "surface",
      "u": {"degree": 1, "knots": [0, 0, 1, 1]},
      "v": {"degree": 1, "knots": [0, 0, 1, 2, 2]},
      "points": [[[0, 0], [0, 1], [0, 2]], [[1, 0], [1, 1], [1, 2]]],
      "weights": [[1, 2, 3], [4, 5, 6]]})",
                            "s.json");
  const Surface& s = std::get<Surface>(m);
  ASSERT_EQ(s.points.nu, 2);
  ASSERT_EQ(s.points.nv, 3);
  EXPECT_EQ(s.points.point(1, 2)[0], 1.0);
  EXPECT_EQ(s.points.point(1, 2)[1], 2.0);
  EXPECT_EQ(s.weights[std::size_t(1 * 3 + 2)], 6.0);
}

TEST(JsonLoad, MissingFile_ThrowsIoErrorNamingPath) {
  try {
    load_json_model("/nonexistent-dir/model.json");
    FAIL() << "no error";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent-dir/model.json"), std::string::npos) << e.what();
    EXPECT_EQ(e.exit_code(), 5);
  }
}

// ---- Malformed input ---------------------------------------------------------------------------

struct ErrorCase {
  std::string name;
  std::string text;
  std::vector<std::string> fragments;  // each must appear in the message
};

// 5 points, degree 2, 8 knots.
const std::string kCurve =
    R"({"type": "curve", "degree": 2, "knots": [0, 0, 0, 1, 2, 3, 3, 3], "points": [[0, 0], [1, 1], [2, 0], [3, 1], [4, 0]]})";
// u: degree 3, 5 points, 9 knots; v: degree 2, 3 points, 6 knots.
const std::string kSurface =
    R"({"type": "surface",
        "u": {"degree": 3, "knots": [0, 0, 0, 0, 0.5, 1, 1, 1, 1]},
        "v": {"degree": 2, "knots": [0, 0, 0, 1, 1, 1]},
        "points": [[[0, 0, 0], [0, 1, 0], [0, 2, 0]],
                   [[1, 0, 0], [1, 1, 1], [1, 2, 0]],
                   [[2, 0, 0], [2, 1, 1], [2, 2, 0]],
                   [[3, 0, 0], [3, 1, 1], [3, 2, 0]],
                   [[4, 0, 0], [4, 1, 0], [4, 2, 0]]],
        "weights": [[1, 1, 1], [1, 1, 1], [1, 1, 1], [1, 1, 1], [1, 1, 1]]})";

std::string replaced(const std::string& base, const std::string& from, const std::string& to) {
  auto p = base.find(from);
  if (p == std::string::npos) throw std::logic_error("test setup: '" + from + "' not in the base text");
  std::string s = base;
  return s.replace(p, from.size(), to);
}

// Test names, not bytes, in gtest's output.
void PrintTo(const ErrorCase& c, std::ostream* os) { *os << c.name; }

std::vector<ErrorCase> error_cases() {
  const std::string K = R"("knots": [0, 0, 0, 1, 2, 3, 3, 3])";
  const std::string P = R"("points": [[0, 0], [1, 1], [2, 0], [3, 1], [4, 0]])";
  const std::string periodic_points = R"("periodic": true, "intervals": [1, 1, 1, 1, 1], )" + P;
  return {
      {"Syntax", "{\"type\": \"curve\",\n \"degree\": 2,,\n}", {"invalid JSON", "line 2"}},
      {"Truncated", R"({"type": "curve", "degree": 2)", {"invalid JSON", "end of input"}},
      {"Empty", "", {"invalid JSON"}},
      {"TopLevelArray", "[1, 2]", {"top level", "an array"}},
      {"MissingType", R"({"degree": 2})", {"type: missing"}},
      {"TypeNotString", R"({"type": 3})", {"type: ", "the number 3"}},
      {"UnknownType", R"({"type": "volume"})", {"type: ", "unknown model type \"volume\""}},
      {"MissingDegree", replaced(kCurve, R"("degree": 2, )", ""), {"degree: missing"}},
      {"FractionalDegree", replaced(kCurve, R"("degree": 2)", R"("degree": 2.5)"), {"degree: ", "integer"}},
      {"DegreeZero", replaced(kCurve, R"("degree": 2)", R"("degree": 0)"), {"degree: ", "outside 1..63"}},
      {"DegreeString", replaced(kCurve, R"("degree": 2)", R"("degree": "2")"), {"degree: ", "the string \"2\""}},
      {"KnotsNotArray", replaced(kCurve, K, R"("knots": "0 0 0 1")"), {"knots: ", "expected an array"}},
      {"KnotNotNumber", replaced(kCurve, K, R"("knots": [0, 0, 0, "1", 2, 3, 3, 3])"),
       {"knots[3]: ", "expected a number"}},
      {"DecreasingKnots", replaced(kCurve, K, R"("knots": [0, 0, 0, 2, 1, 3, 3, 3])"),
       {"knots[4]: ", "must not decrease"}},
      {"TooFewKnots", replaced(kCurve, K, R"("knots": [0, 0, 0, 1, 3, 3, 3])"),
       {"knots: ", "expected 8 knots", "5 points"}},
      {"NoKnotData", replaced(kCurve, K + ",", ""), {"knots: missing"}},
      {"MissingPoints", replaced(kCurve, ", " + P, ""), {"points: missing"}},
      {"EmptyPoints", replaced(kCurve, P, R"("points": [])"), {"points: ", "no points"}},
      {"PointNotArray", replaced(kCurve, P, R"("points": [[0, 0], [1, 1], 5, [3, 1], [4, 0]])"),
       {"points[2]: ", "expected a point"}},
      {"CoordinateNotNumber", replaced(kCurve, P, R"("points": [[0, 0], [1, 1], [2, 0], [3, true], [4, 0]])"),
       {"points[3][1]: ", "expected a number, got true"}},
      {"CoordinateNull", replaced(kCurve, P, R"("points": [[0, 0], [1, 1], [2, null], [3, 1], [4, 0]])"),
       {"points[2][1]: ", "null"}},
      {"DimensionMismatch", replaced(kCurve, P, R"("points": [[0, 0], [1, 1], [2, 0, 5], [3, 1], [4, 0]])"),
       {"points[2]: ", "3 coordinates", "points[0] has 2"}},
      {"HugeNumber", replaced(kCurve, P, R"("points": [[0, 0], [1e999, 1], [2, 0], [3, 1], [4, 0]])"),
       {"points[1][0]: ", "too large"}},
      {"TooFewPointsForDegree",
       R"({"type": "curve", "degree": 3, "knots": [0, 0, 0, 0, 1, 1], "points": [[0, 0], [1, 1]]})",
       {"points: ", "at least 4 points", "got 2"}},
      {"NegativeWeight", replaced(kCurve, "}", R"(, "weights": [1, 1, -1, 1, 1]})"),
       {"weights[2]: ", "not positive"}},
      {"ZeroWeight", replaced(kCurve, "}", R"(, "weights": [1, 0, 1, 1, 1]})"), {"weights[1]: ", "not positive"}},
      {"WeightCount", replaced(kCurve, "}", R"(, "weights": [1, 1, 1, 1]})"),
       {"weights: ", "expected 5 weights"}},
      {"WeightsNotArray", replaced(kCurve, "}", R"(, "weights": 1})"), {"weights: ", "expected an array"}},
      {"InteriorMultiplicity", replaced(kCurve, K, R"("knots": [0, 0, 0, 1, 1, 1, 3, 3])"),
       {"bad.json: knots: ", "multiplicity 3"}},
      {"EndMultiplicity", replaced(kCurve, K, R"("knots": [0, 0, 0, 0, 1, 3, 3, 3])"),
       {"bad.json: knots: ", "multiplicity 4"}},
      {"NegativeInterval", replaced(kCurve, K, K + R"(, "intervals": [0, 0, 1, -1, 1, 0, 0])"),
       {"intervals[3]: ", "negative"}},
      {"KnotsDisagreeWithIntervals", replaced(kCurve, K, K + R"(, "intervals": [0, 0, 1, 1.5, 1, 0, 0])"),
       {"knots[4]: ", "disagrees", "2.5"}},
      {"IntervalCount", replaced(kCurve, K, K + R"(, "intervals": [0, 0, 1, 1, 1, 0])"),
       {"intervals: ", "expected 7 intervals"}},
      {"PeriodicNotBoolean", replaced(kCurve, R"("degree": 2)", R"("degree": 2, "periodic": "yes")"),
       {"periodic: ", "true or false"}},
      {"PeriodicWithoutIntervals", replaced(kCurve, K, R"("periodic": true)"), {"intervals: missing"}},
      {"PeriodicWithKnots", replaced(kCurve, K, R"("periodic": true, )" + K), {"knots: ", "periodic"}},
      {"PeriodicIntervalCount", replaced(kCurve, K + ", " + P, R"("periodic": true, "intervals": [1, 1, 1, 1], )" + P),
       {"intervals: ", "expected 5 intervals"}},
      {"PeriodicAllZero", replaced(kCurve, K + ", " + P, R"("periodic": true, "intervals": [0, 0, 0, 0, 0], )" + P),
       {"bad.json: intervals: ", "zero"}},
      {"PeriodicIntervalNotNumber", replaced(replaced(kCurve, K + ", " + P, periodic_points), "[1, 1, 1, 1, 1]", "[1, 1, {}, 1, 1]"),
       {"intervals[2]: ", "an object"}},
      {"SurfaceMissingU", replaced(kSurface, R"("u": {"degree": 3, "knots": [0, 0, 0, 0, 0.5, 1, 1, 1, 1]},)", ""),
       {"u: missing"}},
      {"SurfaceUNotObject", replaced(kSurface, R"({"degree": 3, "knots": [0, 0, 0, 0, 0.5, 1, 1, 1, 1]})", "[3]"),
       {"u: ", "expected an object"}},
      {"SurfaceMissingVDegree", replaced(kSurface, R"({"degree": 2, )", "{"), {"v.degree: missing"}},
      {"SurfaceDecreasingKnot", replaced(kSurface, "[0, 0, 0, 0, 0.5, 1, 1, 1, 1]", "[0, 0, 0, 0, 0.5, 1, 1, 0.9, 1]"),
       {"u.knots[7]: ", "must not decrease"}},
      {"SurfaceUKnotCount", replaced(kSurface, "[0, 0, 0, 0, 0.5, 1, 1, 1, 1]", "[0, 0, 0, 0, 1, 1, 1, 1]"),
       {"u.knots: ", "expected 9 knots", "along u"}},
      {"SurfaceVKnotCount", replaced(kSurface, "[0, 0, 0, 1, 1, 1]", "[0, 0, 0, 0.5, 1, 1, 1]"),
       {"v.knots: ", "expected 6 knots", "along v"}},
      {"SurfaceRowLength", replaced(kSurface, "[[1, 0, 0], [1, 1, 1], [1, 2, 0]]", "[[1, 0, 0], [1, 1, 1]]"),
       {"points[1]: ", "row has 2 points"}},
      {"SurfaceCoordinate", replaced(kSurface, "[[2, 0, 0], [2, 1, 1], [2, 2, 0]]", R"([[2, 0, 0], [2, 1, "z"], [2, 2, 0]])"),
       {"points[2][1][2]: ", "expected a number"}},
      {"SurfacePointDimension", replaced(kSurface, "[[3, 0, 0], [3, 1, 1], [3, 2, 0]]", "[[3, 0, 0], [3, 1], [3, 2, 0]]"),
       {"points[3][1]: ", "2 coordinates", "points[0][0] has 3"}},
      {"SurfaceWeightZero", replaced(kSurface, R"("weights": [[1, 1, 1], [1, 1, 1])", R"("weights": [[1, 1, 1], [1, 1, 0])"),
       {"weights[1][2]: ", "not positive"}},
      {"SurfaceWeightRows", replaced(kSurface, R"("weights": [[1, 1, 1], [1, 1, 1], )", R"("weights": [[1, 1, 1], )"),
       {"weights: ", "expected 5 rows"}},
      {"SurfaceWeightRowLength", replaced(kSurface, R"("weights": [[1, 1, 1], [1, 1, 1], )", R"("weights": [[1, 1, 1], [1, 1], )"),
       {"weights[1]: ", "expected 3 weights"}},
  };
}

class JsonMalformed : public ::testing::TestWithParam<ErrorCase> {};

TEST_P(JsonMalformed, ThrowsInputErrorNamingSourceAndLocation) {
  const ErrorCase& c = GetParam();
  try {
    read_json_model(c.text, "bad.json");
    FAIL() << "accepted: " << c.text;
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_EQ(m.rfind("bad.json: ", 0), 0u) << m;
    for (const std::string& f : c.fragments) EXPECT_NE(m.find(f), std::string::npos) << "'" << f << "' not in: " << m;
    EXPECT_EQ(e.exit_code(), 3);
  }
}

INSTANTIATE_TEST_SUITE_P(AllKinds, JsonMalformed, ::testing::ValuesIn(error_cases()),
                         [](const ::testing::TestParamInfo<ErrorCase>& i) { return i.param.name; });

TEST(JsonMalformed, BaseTexts_AreValid) {
  // The malformed cases are small edits of these: they must be accepted as they stand.
  EXPECT_NO_THROW(read_json_model(kCurve, "base.json"));
  EXPECT_NO_THROW(read_json_model(kSurface, "base.json"));
}

}  // namespace
}  // namespace nurbsub
