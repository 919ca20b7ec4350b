// The per-face rules built in exact rational arithmetic (gmpxx) by the same code that builds the
// planner's double tables (quad/point_rules.hpp): every weight of every stage agrees with the
// double tables to rounding, and the exact rows sum to exactly 1 with no negative weight.
#include <gmpxx.h>

#include "nurbsub/kernel/stage.hpp"
#include "quad/point_rules.hpp"
#include "quad_support.hpp"

namespace nurbsub::test {
namespace {

// Random strip intervals k/8 (k = 1..24) and ratios j/16 (j = 1..15): exact in double, so the
// double and the exact computation start from the same knots.
void exact_knots(Mesh& mesh, std::uint64_t seed, bool ratios) {
  std::mt19937_64 rng(seed);
  const PolyTopology t = topology_from_mesh(mesh);
  const Strips s = find_strips(t);
  std::vector<double> per_strip(std::size_t(s.count));
  for (double& h : per_strip) h = double(1 + rng() % 24) / 8;
  std::vector<double> iv(mesh.n_edges());
  for (std::size_t e = 0; e < iv.size(); ++e) iv[e] = per_strip[std::size_t(s.of_edge[e])];
  set_edge_intervals(mesh, iv);
  if (!ratios) return;
  for (Index st = 0; st < s.count; ++st)
    if (s.orientable[std::size_t(st)])
      set_strip_ratio(mesh, mesh.halfedge_handle(Mesh::EdgeHandle(int(s.first_edge[std::size_t(st)])), 0),
                      double(1 + rng() % 15) / 16);
}

struct Case {
  const char* name;
  Poly poly;
  bool knots, ratios;
};

TEST(QuadExact, RationalRows_AgreeWithTheDoubleTables_AndSumToExactlyOne) {
  const std::vector<Case> cases = {
      {"torus, uniform", torus(5, 6, 1), false, false},
      {"torus, strip intervals and ratios", torus(5, 6, 2), true, true},
      {"spinning top n = 5, strip intervals", spinning_top(5, 3, 3), true, false},
      {"spinning top n = 6, intervals and ratios", spinning_top(6, 3, 4), true, true},
      {"ring of cubes, intervals and ratios", cube_ring(5), true, true},
      {"cube, uniform", cube(6), false, false}};
  std::size_t compared = 0;
  for (const Case& c : cases) {
    Mesh mesh = to_mesh(c.poly);
    if (c.knots) exact_knots(mesh, 17, c.ratios);
    const PolyTopology t = topology_from_mesh(mesh);
    const EdgeKnots k = read_edge_knots(mesh, t);
    std::vector<mpq_class> left(k.left.begin(), k.left.end()), right(k.right.begin(), k.right.end());
    for (int d : {1, 3, 5, 7}) {
      const std::shared_ptr<const EvRule> rules[2] = {unmodified_rule(), catmull_clark_rule()};
      for (int r = 0; r < (d == 3 ? 2 : 1); ++r) {
        const auto& rule = rules[r];
        const QuadLevel L = plan_quad_level(t, k, d, *rule);
        const per_face::RefinedIntervals<mpq_class> ri(t, d, left, right);
        per_face::Neighbourhood nb;
        per_face::PointScratch<mpq_class> scratch;
        std::vector<per_face::RowOf<mpq_class>> rows;
        const Index N = t.vertex_count + t.edge_count + t.face_count();
        double worst = 0;
        for (Index p = 0; p < N; ++p) {
          per_face::neighbourhood(t, p, nb);
          per_face::point_rows<mpq_class>(t, ri, *rule, p, nb, scratch, rows);
          ASSERT_EQ(rows.size(), L.stages.size());
          for (std::size_t s = 0; s < rows.size(); ++s) {
            const auto src = L.stages[s].sources(p);
            const auto w = L.stages[s].weights(p);
            ASSERT_EQ(src.size(), rows[s].size()) << c.name << ", d " << d << ", point " << p;
            mpq_class sum = 0;
            for (std::size_t j = 0; j < src.size(); ++j) {
              EXPECT_EQ(src[j], rows[s][j].first);
              sum += rows[s][j].second;
              EXPECT_GE(rows[s][j].second, 0) << c.name << ", d " << d << ", point " << p;
              worst = std::max(worst, std::abs(w[j] - rows[s][j].second.get_d()));
              ++compared;
            }
            EXPECT_EQ(sum, 1) << c.name << ", d " << d << ", point " << p << ", stage " << s;
          }
        }
        EXPECT_LE(worst, 4e-16) << c.name << ", d " << d << ", " << rule->name();
      }
    }
  }
  EXPECT_GT(compared, 10000u);
}

}  // namespace
}  // namespace nurbsub::test
