// Subdivides a non-uniform cubic curve twice, checks that the new control polygon describes the
// same curve (subdivision is knot insertion: 4 knots inserted, then 8, so 7 + 4 + 8 = 19 points),
// and writes the result as a JSON model.
// Usage: subdivide-curve [OUTPUT.json]. Exit code 0 when the check passes.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "nurbsub/formats/documents.hpp"
#include "nurbsub/kernel/curve.hpp"
#include "nurbsub/kernel/evaluate.hpp"
#include "nurbsub/kernel/version.hpp"

int main(int argc, char** argv) {
  using namespace nurbsub;
  const double knots[] = {0, 0, 0, 0, 1, 1.5, 3, 4, 4, 4, 4};  // clamped, 7 points
  const double xy[][2] = {{0, 0}, {1, 2}, {2, -1}, {4, 3}, {5, 0}, {6, 2}, {8, 1}};
  Curve c;
  c.knots = Direction::open_from_knots(3, knots);
  c.points = PointArray(7, 2);
  for (Index i = 0; i < 7; ++i) std::copy(xy[i], xy[i] + 2, c.points.point(i));

  SubdivideOptions opt;
  opt.levels = 2;
  const Curve fine = subdivide(c, opt);

  // The same curve, so the same points at any parameter.
  auto [a, b] = domain(c.knots);
  double worst = 0;
  for (int k = 0; k <= 100; ++k) {
    const double t = a + (b - a) * k / 100.0;
    auto p = evaluate(c, t), q = evaluate(fine, t);
    for (std::size_t j = 0; j < p.size(); ++j) worst = std::max(worst, std::abs(p[j] - q[j]));
  }
  std::printf("nurbsub %s: %ld -> %ld control points, %zu knots, largest deviation %.3g\n", kVersion,
              long(c.points.count), long(fine.points.count), fine.knots.knots().size(), worst);
  if (argc > 1) write_document(argv[1], Document{Format::json, fine, "subdivided curve"});
  return worst < 1e-12 && fine.points.count == 19 ? 0 : 1;
}
