#pragma once
// SVG plots of curve subdivision: the control polygon of every level over the exact curve.
#include <string>
#include <vector>

#include "nurbsub/kernel/curve.hpp"

namespace nurbsub {

// An SVG document showing each level's control polygon (one <polyline> per level, with its
// points, in its own colour, listed in a legend as "level k: N points") and `exact` sampled at
// `samples` + 1 parameters over its domain (one <path>). Points are projected to (x, y): a 3D
// curve is seen from above, a 1D one lies on the x axis. The view fits the data with a margin.
// Throws UsageError if samples < 2.
std::string curve_levels_svg(const std::vector<Curve>& levels, const Curve& exact, int samples);

}  // namespace nurbsub
