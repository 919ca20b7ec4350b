#pragma once
// Evaluation of the exact curve (de Boor's algorithm), used to sample limit curves and surfaces.
#include <utility>

#include "nurbsub/kernel/curve.hpp"

namespace nurbsub {

// The parameter domain: [t_d, t_n] for open data; for periodic data one period [0, sum of
// intervals), parameter 0 being the start of the interval of point 0 (even degree) or the knot
// centred on point 0 (odd degree).
std::pair<double, double> domain(const Direction& dir);

// An open direction covering exactly one period, with points repeated cyclically:
// `source[j]` is the periodic point that open point j copies.
struct Unwrapped {
  Direction knots;
  std::vector<Index> source;
};
Unwrapped unwrap_periodic(const Direction& dir);

// Basis function values at t: the d + 1 nonzero ones and the index of the first.
// Open directions only (unwrap periodic ones first).
Index basis(const Direction& dir, const std::vector<double>& full_knots, double t, double* values);

// The curve point at parameter t (rational curves are divided through).
std::vector<double> evaluate(const Curve& c, double t);

}  // namespace nurbsub
