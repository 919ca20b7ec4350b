#pragma once
// The one colour map of knot-interval areas (internal to the formats layer), used by the PLY
// writer's face colours and by the pictures (.svg, .png), so that a face of a given area has the
// same colour in every output: a logarithmic scale from the smallest nonzero area shown (light
// yellow) to the largest (dark violet), viridis reversed; a zero area (a zero-length strip,
// a multiple knot) is red, a colour the ramp does not contain. docs/formats-mesh.md describes it.
#include <array>
#include <string>

namespace nurbsub {

using Rgb = std::array<unsigned char, 3>;

// The ramp at t in [0, 1] (clamped): 0 light (small areas), 1 dark (large).
Rgb ramp_colour(double t);
// The colour of a face of area `area`, on the scale from `lo` to `hi` (the smallest and largest
// nonzero areas shown; lo == hi puts every nonzero area at the light end).
Rgb area_colour(double area, double lo, double hi);
// The colour of a zero area.
Rgb zero_area_colour();
// "#rrggbb".
std::string hex_colour(const Rgb& c);

}  // namespace nurbsub
