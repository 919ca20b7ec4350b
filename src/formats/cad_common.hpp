#pragma once
// What the STEP/IGES translation units share, without OCCT: recovering a periodic direction from
// the unrolled form in which CAD files hold it.
#include <functional>
#include <optional>
#include <vector>

#include "nurbsub/kernel/knots.hpp"

namespace nurbsub::cad {

// The inverse of unwrap_periodic (nurbsub/kernel/evaluate.hpp). `open` is an open direction of
// N points; `same(a, b)` tells whether its points a and b are equal (with their weights). If the
// data is one period of a periodic direction of n = N - degree points unrolled (its last
// `degree` points repeat the first ones, and its intervals repeat with period n to a relative
// 1e-12 of the period), returns that direction, intervals taken from the domain's window, and
// `pick[p]`, the open point that periodic point p is. Parameter 0 moves to the domain's start.
struct Rewrapped {
  Direction knots;
  std::vector<Index> pick;
};
std::optional<Rewrapped> rewrap_periodic(const Direction& open,
                                         const std::function<bool(Index, Index)>& same);

}  // namespace nurbsub::cad
