#pragma once
// Knot data of one parametric direction, held as intervals (the authoritative form: weights are
// computed from sums of intervals, never from differences of absolute knot values).
#include <cstddef>
#include <span>
#include <string>
#include <vector>

namespace nurbsub {

using Index = std::ptrdiff_t;

inline constexpr int kMaxDegree = 63;

struct Direction {
  int degree = 3;
  bool periodic = false;
  // Open: value of the first knot of the full knot vector (only used to report absolute knots).
  double origin = 0.0;
  // Open: the intervals of the full knot vector (n + d + 2 knots for n + 1 points, so n + d + 1
  //       intervals; the first and the last never influence the curve).
  // Periodic: one interval per control point; odd degree: interval i belongs to the edge from
  //       point i to point i + 1 (cyclically); even degree: to point i.
  std::vector<double> intervals;

  // Number of control points this knot data describes.
  Index point_count() const {
    return periodic ? Index(intervals.size()) : Index(intervals.size()) - degree;
  }
  // Open only: the full absolute knot vector, origin plus compensated running sums.
  std::vector<double> knots() const;

  static Direction open_from_knots(int degree, std::span<const double> full_knots);
  static Direction periodic_from_intervals(int degree, std::vector<double> intervals);
  // Uniform intervals of 1; clamped ends when `clamped` (open only).
  static Direction uniform(int degree, Index points, bool periodic, bool clamped = true);
};

// Throws InputError naming `what` and the offending knot if the data is unusable:
// non-finite or negative intervals, too few points, multiplicity above d inside (d + 1 at the ends),
// an empty domain, a degree out of range.
// With check_multiplicity false, any multiplicity is accepted (the `grow` policy makes them).
void validate(const Direction& dir, const std::string& what = "knots",
              bool check_multiplicity = true);

// Largest multiplicity of an interior knot (open) or of any knot (periodic).
int max_interior_multiplicity(const Direction& dir);

std::string describe(const Direction& dir);

}  // namespace nurbsub
