#pragma once
// Checks of the tiles of a compact level (src/quad/regular_tiles.hpp), shared by the quad tests.
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "quad/regular_tiles.hpp"
#include "quad_support.hpp"

namespace nurbsub::test {

// Every refined point written by exactly the tiles that Plan::owned says, once; returns the
// number of owned points.
inline Index check_ownership(const PolyTopology& t, int d, const std::string& what) {
  const tiles::Plan plan = tiles::plan(t, d);
  const Index N = t.vertex_count + t.edge_count + t.face_count();
  if (plan.tiles.empty()) return 0;
  std::vector<int> writes(std::size_t(N), 0);
  std::vector<P3> zero(std::size_t(t.vertex_count), P3{0, 0, 0});
  auto count = [&writes](Index r, const P3&) { ++writes[std::size_t(r)]; };
  tiles::apply<P3>(t, plan, zero.data(), 1, count);
  Index owned = 0;
  for (Index p = 0; p < N; ++p) {
    EXPECT_EQ(writes[std::size_t(p)], int(plan.owned[std::size_t(p)])) << what << ", point " << p;
    if (writes[std::size_t(p)] != int(plan.owned[std::size_t(p)])) break;
    owned += plan.owned[std::size_t(p)];
  }
  return owned;
}

}  // namespace nurbsub::test
