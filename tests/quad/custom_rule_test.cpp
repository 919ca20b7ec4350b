// A worked example of an EV rule written outside the library (docs/quad-meshes.md points here):
// the rule scales every contribution from an extraordinary vertex to its edge neighbours by a
// factor beta, everything else as the unmodified rule. It only implements EvRule::multiplier;
// topology, knots and I/O are the library's.
#include "quad_support.hpp"

namespace nurbsub::test {
namespace {

class ScaledBeta final : public EvRule {
 public:
  explicit ScaledBeta(double beta) : beta_(beta) {}
  std::string name() const override { return "scaled-beta"; }
  double multiplier(const EvTerm& t) const override {
    return t.relation == EvRelation::edge ? beta_ : 1.0;
  }

 private:
  double beta_;
};

// Weight of `src` in row `row` of a stage (0 if absent).
double weight_of(const Stage& s, Index row, Index src) {
  double w = 0;
  for (std::size_t k = 0; k < s.sources(row).size(); ++k)
    if (s.sources(row)[k] == src) w += s.weights(row)[k];
  return w;
}

TEST(QuadCustomRule, ScaledBeta_ChangesTheRefineRowOfEdgePointsAtEvs) {
  // Uniform knots on a cube (all eight vertices have valence 3): the refine stage puts an edge
  // point at (beta X + Y) / (beta + 1) for an edge from EV X to EV Y... both ends are EVs here,
  // so the cube ring (valences 3, 4, 5) is used: an edge from an EV to a regular vertex.
  const double beta = 0.5;
  const Mesh mesh = to_mesh(cube_ring(1));
  QuadOptions opt;
  opt.degree = 3;
  opt.ev_rule = std::make_shared<ScaledBeta>(beta);
  const QuadLevel L = plan_quad_level(mesh, opt);
  const Stage& refine = L.stages.at(0);
  int checked = 0;
  const Index nV = Index(mesh.n_vertices());
  for (auto e : mesh.edges()) {
    const auto h = mesh.halfedge_handle(e, 0);
    const int a = mesh.from_vertex_handle(h).idx(), b = mesh.to_vertex_handle(h).idx();
    const bool ea = mesh.valence(mesh.from_vertex_handle(h)) != 4, eb = mesh.valence(mesh.to_vertex_handle(h)) != 4;
    const Index row = nV + e.idx();  // edge point of edge e
    // Uniform knots: each end gets 1/2 before the multiplier, then the row is normalised.
    const double wa = ea ? beta : 1.0, wb = eb ? beta : 1.0;
    EXPECT_NEAR(weight_of(refine, row, a), wa / (wa + wb), 1e-15);
    EXPECT_NEAR(weight_of(refine, row, b), wb / (wa + wb), 1e-15);
    checked += ea != eb;
  }
  EXPECT_GT(checked, 0) << "no edge from an EV to a regular vertex";
  // Rows whose sources are all regular vertices are those of the unmodified rule.
  opt.ev_rule = unmodified_rule();
  const QuadLevel U = plan_quad_level(mesh, opt);
  for (std::size_t s = 0; s < L.stages.size(); ++s)
    for (Index r = 0; r < L.stages[s].output_size(); ++r) {
      bool ev = false;
      for (Index src : U.stages[s].sources(r)) ev |= (s == 0 ? mesh.valence(Mesh::VertexHandle(int(src))) : L.output.valence[std::size_t(src)]) != 4;
      if (ev) continue;
      ASSERT_EQ(L.stages[s].sources(r).size(), U.stages[s].sources(r).size());
      for (std::size_t k = 0; k < U.stages[s].sources(r).size(); ++k)
        EXPECT_EQ(L.stages[s].weights(r)[k], U.stages[s].weights(r)[k]);
    }
}

TEST(QuadCustomRule, ScaledBeta_RunsThroughSubdivideQuadMesh) {
  QuadOptions opt;
  opt.degree = 5;
  opt.levels = 2;
  opt.ev_rule = std::make_shared<ScaledBeta>(0.8);
  const Mesh out = subdivide_quad_mesh(to_mesh(spinning_top(5, 3, 2)), opt);
  const Mesh ref = subdivide_quad_mesh(to_mesh(spinning_top(5, 3, 2)), {.levels = 2, .degree = 5, .ev_rule = unmodified_rule()});
  ASSERT_EQ(out.n_vertices(), ref.n_vertices());
  const auto a = points_of(out), b = points_of(ref);
  double most = 0;
  for (std::size_t i = 0; i < a.size(); ++i) most = std::max(most, dist(a[i], b[i]));
  EXPECT_GT(most, 1e-6) << "the multiplier had no effect";
}

}  // namespace
}  // namespace nurbsub::test
