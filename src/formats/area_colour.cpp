#include "area_colour.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace nurbsub {

namespace {
// Viridis, reversed: small areas light.
constexpr unsigned char kRamp[6][3] = {{0xfd, 0xe7, 0x25}, {0x7a, 0xd1, 0x51}, {0x22, 0xa8, 0x84},
                                       {0x2a, 0x78, 0x8e}, {0x41, 0x44, 0x87}, {0x44, 0x01, 0x54}};
}  // namespace

Rgb ramp_colour(double t) {
  constexpr std::size_t n = std::size(kRamp);
  t = std::clamp(std::isnan(t) ? 0.0 : t, 0.0, 1.0) * double(n - 1);
  const std::size_t i = std::min(std::size_t(t), n - 2);
  const double f = t - double(i);
  Rgb c;
  for (std::size_t k = 0; k < 3; ++k)
    c[k] = static_cast<unsigned char>(std::lround(kRamp[i][k] + f * (kRamp[i + 1][k] - kRamp[i][k])));
  return c;
}

Rgb area_colour(double area, double lo, double hi) {
  if (!(area > 0)) return zero_area_colour();
  return ramp_colour(hi > lo && lo > 0 ? std::log(area / lo) / std::log(hi / lo) : 0.0);
}

Rgb zero_area_colour() { return {0xe4, 0x1a, 0x1c}; }

std::string hex_colour(const Rgb& c) {
  char buf[8];
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x", c[0], c[1], c[2]);
  return buf;
}

}  // namespace nurbsub
