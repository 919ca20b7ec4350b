// The regular tiles of a compact level (src/quad/regular_tiles.hpp) checked against the full
// stage tables (plan_quad_level(...).stages, applied with apply_stages), which never tile: small
// and twisted tori whose tiles and halos wrap onto themselves, a thin cylinder capped by EVs, a
// vertex of valence 2, several components, polygon faces, odd degrees 1 .. 63, one to four
// levels, rational points on two threads, and a rule with row overrides and a final stage.
//
// Tolerance: a tiled point is the same convex combination of the same input points as the
// tables' row, summed in another order (rows along x then y instead of stage by stage), so the
// two differ by rounding only: 4 ulp of the bounding box's diagonal per level, as
// RegularTiles_StayClearOfEVs_AndGiveTheTablesResult. After two levels the first level's
// rounding is carried by the second's convex combinations (weights >= 0, summing to 1), which
// cannot enlarge it, and the second adds its own: 8 ulp. Points no tile owns come from the same
// rows summed in the same order, so after one level they must agree bit for bit.
#include <cfloat>

#include "quad/regular_tiles.hpp"
#include "quad_support.hpp"
#include "tile_checks.hpp"

namespace nurbsub::test {
namespace {

using P4 = std::array<double, 4>;

// A torus nu x nv whose two ends in the u direction are glued with a shift of `shift` in v:
// vertex (i + nu, j) is vertex (i, j + shift). Every vertex has valence 4, and the tiling
// lattice meets itself out of step around u.
Poly twisted_torus(int nu, int nv, int shift, std::uint64_t seed) {
  Poly m;
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      const double a = 2 * kPi * (i + double(shift) * j / nv) / nu, b = 2 * kPi * j / nv;
      m.points.push_back({(3 + std::cos(b)) * std::cos(a), (3 + std::cos(b)) * std::sin(a),
                          std::sin(b)});
    }
  auto id = [&](int i, int j) {
    if (i >= nu) {
      i -= nu;
      j += shift;
    }
    return i * nv + (j % nv + nv) % nv;
  };
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) m.faces.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)});
  jitter(m, seed, 0.3);
  return m;
}

// A torus with quad (i, j) = (a, b, c, d) replaced by (a, b, c, x) and (a, x, c, d): x has
// valence 2 (a cone of 180 degrees, the strongest turn a quad mesh has; a and c get valence 5),
// so charts passing close by it can meet themselves turned round.
Poly torus_with_valence2(int nu, int nv, int i, int j, std::uint64_t seed) {
  Poly m = torus(nu, nv, seed);
  std::vector<int> q = m.faces[std::size_t(i * nv + j)];
  P3 x{0, 0, 0};
  for (int v : q)
    for (std::size_t k = 0; k < 3; ++k) x[k] += 0.25 * m.points[std::size_t(v)][k];
  const int xi = int(m.points.size());
  m.points.push_back(x);
  m.faces[std::size_t(i * nv + j)] = {q[0], q[1], q[2], xi};
  m.faces.push_back({q[0], xi, q[2], q[3]});
  return m;
}

// Two meshes side by side as one (vertex and face numbers of b after a's).
Poly disjoint_union(const Poly& a, Poly b) {
  Poly m = a;
  const int off = int(a.points.size());
  m.points.insert(m.points.end(), b.points.begin(), b.points.end());
  for (auto& f : b.faces) {
    for (int& v : f) v += off;
    m.faces.push_back(f);
  }
  return m;
}

EdgeKnots uniform_knots(const PolyTopology& t) {
  EdgeKnots k;
  k.interval.assign(std::size_t(t.edge_count), 1.0);
  k.left.assign(std::size_t(t.edge_count), 0.5);
  k.right = k.left;
  return k;
}

// `levels` levels by the full tables, from topology t and points pts (any point type); the
// topologies of the levels (the input's first) in `tops`.
template <class P>
std::vector<P> by_tables(PolyTopology t, std::vector<P> pts, int d, const EvRule& rule, int levels,
                         std::vector<PolyTopology>* tops = nullptr) {
  for (int l = 0; l < levels; ++l) {
    QuadLevel L = plan_quad_level(t, uniform_knots(t), d, rule);
    pts = apply_stages<P>(L.stages, pts);
    if (tops) tops->push_back(t);
    t = std::move(L.output);
  }
  return pts;
}


// subdivide_quad_mesh against the tables for `levels` levels; ownership checked on each
// level's input. Returns the number of points owned by tiles at each level.
std::vector<Index> compare_with_tables(const Mesh& mesh, int d, std::shared_ptr<const EvRule> rule, int levels,
                          int threads, const std::string& what) {
  const QuadOptions opt{.levels = levels, .degree = d, .ev_rule = rule, .threads = threads};
  const auto fast = points_of(subdivide_quad_mesh(mesh, opt));
  std::vector<PolyTopology> tops;
  const auto full = by_tables<P3>(topology_from_mesh(mesh), points_of(mesh), d, *rule, levels, &tops);
  EXPECT_EQ(fast.size(), full.size()) << what;
  if (fast.size() != full.size()) return std::vector<Index>(std::size_t(levels), 0);
  std::vector<Index> owned;
  for (std::size_t l = 0; l < tops.size(); ++l)
    owned.push_back(check_ownership(tops[l], d, what + ", level " + std::to_string(l + 1)));
  const tiles::Plan plan = tiles::plan(tops[0], d);
  const double tol = 4 * double(levels) * DBL_EPSILON * rounding_scale(points_of(mesh));
  for (std::size_t p = 0; p < full.size(); ++p) {
    if (levels == 1 && (plan.owned.empty() || !plan.owned[p])) {
      EXPECT_EQ(fast[p], full[p]) << what << ", untiled point " << p;
      if (fast[p] != full[p]) break;
    } else {
      EXPECT_LE(dist(fast[p], full[p]), tol) << what << ", point " << p;
      if (dist(fast[p], full[p]) > tol) break;
    }
  }
  return owned;
}

std::string name_of(const char* mesh, int d, int levels) {
  return std::string(mesh) + ", degree " + std::to_string(d) + ", " + std::to_string(levels) + " level(s)";
}

// The rows the tiles refine with, against the closed form of uniform B-spline subdivision of
// odd degree d: the refined point 2 i is sum_o C(d + 1, (d + 1) / 2 + 2 o) / 2^d P(i + o), the
// refined point 2 i + 1 is sum_o C(d + 1, (d + 1) / 2 + 2 o - 1) / 2^d P(i + o). The halo
// must hold every old vertex a tiled point's stage rows reach: the last stage reads its 3 x 3
// refined neighbours, each stage before it one refined step further, so the m + 1 stages
// (m = (d - 1) / 2 smoothing ones and the refine stage) reach m + 1 refined steps beyond the
// tile, i.e. floor((m + 1) / 2) old vertices; an EV there changes the rows of the points
// between (its refined ring is planned one by one). reach is the widest offset of the rows,
// and must be at least that.
TEST(TilesReview, UniformRows_AreTheBinomialMask_AndTheHaloCoversTheStages) {
  for (int d = 1; d <= 63; d += 2) {
    const tiles::UniformRows ur = tiles::uniform_rows(d);
    const int h = (d + 1) / 2, m = (d - 1) / 2;
    // Pascal's triangle row d + 1 in long double: sums of integers below C(64, 32) < 2^63,
    // exact in its 64-bit mantissa.
    std::vector<long double> row{1.0L};
    for (int n = 1; n <= d + 1; ++n) {
      std::vector<long double> next(std::size_t(n + 1), 1.0L);
      for (int j = 1; j < n; ++j) next[std::size_t(j)] = row[std::size_t(j - 1)] + row[std::size_t(j)];
      row = std::move(next);
    }
    auto binomial = [&row, d](int j) { return double(row[std::size_t(j)] / std::ldexp(1.0L, d)); };
    std::vector<int> even, odd;
    for (int o = -h; o <= h; ++o) {
      if (h + 2 * o >= 0 && h + 2 * o <= d + 1) even.push_back(o);
      if (h + 2 * o - 1 >= 0 && h + 2 * o - 1 <= d + 1) odd.push_back(o);
    }
    ASSERT_EQ(ur.even_offset, even) << "degree " << d;
    ASSERT_EQ(ur.odd_offset, odd) << "degree " << d;
    // The kernel reaches these weights through its own products and sums: to rounding.
    for (std::size_t k = 0; k < even.size(); ++k)
      EXPECT_NEAR(ur.even_weight[k], binomial(h + 2 * even[k]), 8 * DBL_EPSILON * binomial(h + 2 * even[k]))
          << "degree " << d << ", even offset " << even[k];
    for (std::size_t k = 0; k < odd.size(); ++k)
      EXPECT_NEAR(ur.odd_weight[k], binomial(h + 2 * odd[k] - 1), 8 * DBL_EPSILON * binomial(h + 2 * odd[k] - 1))
          << "degree " << d << ", odd offset " << odd[k];
    EXPECT_GE(ur.reach, (m + 1) / 2) << "degree " << d << ": the halo is narrower than the stages reach";
    EXPECT_EQ(ur.reach, (d + 1) / 4) << "degree " << d;
  }
}

// Tori too small for a 16 x 16 tile, or just that size, or one more: tiles and halos wrap onto
// themselves (a tile's left and right borders are the same vertices on torus(16, 16)).
TEST(TilesReview, SmallTori_EveryOddDegree_OneAndTwoLevels) {
  struct Case {
    int nu, nv;
  };
  for (const Case c : {Case{3, 3}, Case{3, 4}, Case{4, 4}, Case{3, 5}, Case{5, 7}, Case{16, 16},
                       Case{17, 17}, Case{16, 3}}) {
    const Mesh mesh = to_mesh(torus(c.nu, c.nv, std::uint64_t(40 + c.nu * 31 + c.nv)));
    const std::string tname = "torus(" + std::to_string(c.nu) + ", " + std::to_string(c.nv) + ")";
    for (int d : {1, 3, 5, 7, 9})
      for (int levels : {1, 2}) {
        const std::vector<Index> owned =
            compare_with_tables(mesh, d, unmodified_rule(), levels, 1, name_of(tname.c_str(), d, levels));
        // No EV: every point of every level belongs to some tile (a level of a torus of F quads
        // has 4 F refined points, and the next level 4 times as many).
        const Index F = Index(mesh.n_faces());
        for (std::size_t l = 0; l < owned.size(); ++l)
          EXPECT_EQ(owned[l], 4 * F << (2 * l)) << name_of(tname.c_str(), d, levels) << ", level " << l + 1;
      }
  }
}

// Degrees past the published tables (the level takes odd degrees up to kMaxDegree with the
// unmodified rule): the kernel's uniform rows must stay centred, and the halo wider.
TEST(TilesReview, HighDegrees_OnATorusAndARefinedCube) {
  const Mesh ring = to_mesh(torus(20, 18, 51));
  const Mesh cube4 = subdivide_quad_mesh(to_mesh(cube(52)), {.levels = 4, .degree = 1, .ev_rule = nullptr});
  for (int d = 11; d <= 63; d += 2) {
    const Index owned = compare_with_tables(ring, d, unmodified_rule(), 1, 1, name_of("torus(20, 18)", d, 1))[0];
    EXPECT_EQ(owned, Index(ring.n_vertices() + ring.n_edges() + ring.n_faces()));
  }
  for (int d : {11, 15}) {
    const Index owned = compare_with_tables(cube4, d, unmodified_rule(), 1, 1, name_of("cube, 4 levels", d, 1))[0];
    EXPECT_GT(owned, 0) << "degree " << d << ": no tile on a refined cube";
  }
}

// Gluings with a shift: the lattice grown from one quad comes back around u out of step, and
// tile grids meet themselves diagonally.
TEST(TilesReview, TwistedTori_LatticeOutOfStep) {
  struct Case {
    int nu, nv, shift;
  };
  for (const Case c : {Case{5, 7, 2}, Case{3, 20, 7}, Case{20, 3, 1}, Case{18, 17, 5}, Case{4, 4, 1}}) {
    const Mesh mesh = to_mesh(twisted_torus(c.nu, c.nv, c.shift, std::uint64_t(60 + c.nu + c.nv)));
    ASSERT_EQ(mesh.n_faces(), std::size_t(c.nu * c.nv));
    const std::string tname = "twisted torus(" + std::to_string(c.nu) + ", " + std::to_string(c.nv) +
                              ", " + std::to_string(c.shift) + ")";
    for (int d : {1, 3, 7})
      for (int levels : {1, 2}) {
        const Index owned = compare_with_tables(mesh, d, unmodified_rule(), levels, 1, name_of(tname.c_str(), d, levels))[0];
        EXPECT_EQ(owned, Index(mesh.n_vertices() + mesh.n_edges() + mesh.n_faces())) << tname;
      }
  }
}

// A long thin cylinder capped by poles (valences 3 and 4 at the caps, 3 at the poles): tiles
// narrower than the circumference with halos that wrap round it, EVs at both ends.
TEST(TilesReview, ThinCylinder_CappedByEVs) {
  const Mesh top = to_mesh(spinning_top(3, 30, 71));
  for (int d : {1, 3, 5, 7, 9})
    for (int levels : {1, 2}) {
      const Index owned = compare_with_tables(top, d, unmodified_rule(), levels, 1, name_of("thin top", d, levels))[0];
      if (d <= 5) {
        EXPECT_GT(owned, 0) << name_of("thin top", d, levels) << ": no tile";
      }
    }
  compare_with_tables(top, 3, catmull_clark_rule(), 2, 1, name_of("thin top, catmull-clark", 3, 2));
  compare_with_tables(top, 5, bounded_curvature_rule(), 2, 1, name_of("thin top, bounded-curvature", 5, 2));
}

// Rational points: the tiles refine (w x, w y, w z, w) like the tables. Two levels on two
// threads, against the tables and bit for bit against one thread; the mesh is large enough
// for the tiles (64 or more) and the per-point rows (65536 or more) to be split among threads.
TEST(TilesReview, RationalWeights_TwoThreads_TwoLevels) {
  Mesh base = subdivide_quad_mesh(to_mesh(cube(81)), {.levels = 5, .degree = 1, .ev_rule = nullptr});
  std::mt19937_64 rng(82);
  std::vector<double> w(base.n_vertices());
  for (double& x : w) x = 0.5 + 1.5 * unit(rng);
  set_weights(base, w);
  const PolyTopology t0 = topology_from_mesh(base);
  ASSERT_GE(tiles::plan(t0, 5).tiles.size(), 64u) << "the tiles would not be split among threads";
  std::vector<P4> hom;
  const auto pts = points_of(base);
  for (std::size_t i = 0; i < pts.size(); ++i)
    hom.push_back({w[i] * pts[i][0], w[i] * pts[i][1], w[i] * pts[i][2], w[i]});
  for (int d : {3, 5}) {
    const auto rule = d == 3 ? catmull_clark_rule() : bounded_curvature_rule();
    const QuadOptions one{.levels = 2, .degree = d, .ev_rule = rule, .threads = 1};
    QuadOptions two = one;
    two.threads = 2;
    const Mesh a = subdivide_quad_mesh(base, one), b = subdivide_quad_mesh(base, two);
    EXPECT_EQ(points_of(a), points_of(b)) << "degree " << d << ": threads changed the points";
    EXPECT_EQ(vertex_weights(a), vertex_weights(b)) << "degree " << d << ": threads changed the weights";
    const auto full = by_tables<P4>(t0, hom, d, *rule, 2);
    const auto fast = points_of(b);
    const auto fw = vertex_weights(b);
    ASSERT_EQ(full.size(), fast.size());
    ASSERT_EQ(fw.size(), fast.size());
    // Homogeneous sums to 8 ulp of their scale (two levels), then one division: the
    // coordinates to 8 ulp of (largest |w x| / smallest w) plus the division's ulp.
    double scale = 0, wmin = 1e300;
    for (const P4& p : full) {
      for (std::size_t k = 0; k < 4; ++k) scale = std::max(scale, std::abs(p[k]));
      wmin = std::min(wmin, p[3]);
    }
    const double tol = 10 * DBL_EPSILON * scale / wmin;
    for (std::size_t i = 0; i < full.size(); ++i) {
      const P3 ref{full[i][0] / full[i][3], full[i][1] / full[i][3], full[i][2] / full[i][3]};
      ASSERT_LE(dist(fast[i], ref), tol) << "degree " << d << ", point " << i;
      ASSERT_LE(std::abs(fw[i] - full[i][3]), 8 * DBL_EPSILON * scale) << "degree " << d << ", weight " << i;
    }
  }
}

// A rule outside the library that uses every hook: multipliers on EV contributions, row
// overrides where an EV is the target or a source, and a final stage that pulls each EV
// towards its refined neighbours. None of it may reach a tiled point.
class EveryHook final : public EvRule {
 public:
  std::string name() const override { return "every-hook"; }
  double multiplier(const EvTerm& t) const override {
    return t.relation == EvRelation::self ? 0.7 : t.relation == EvRelation::edge ? 1.3 : 0.9;
  }
  bool overrides_rows() const override { return true; }
  void override_row(const EvRowContext& ctx, Row& row) const override {
    // Half of the target's own weight moves evenly to its edge neighbours.
    double self = 0;
    for (auto& [src, w] : row)
      if (src == ctx.target) {
        self += 0.5 * w;
        w *= 0.5;
      }
    for (Index e : ctx.edge_neighbours) row.push_back({e, self / double(ctx.edge_neighbours.size())});
  }
  bool has_final_stage(int) const override { return true; }
  void final_row(const EvRowContext& ctx, Row& row) const override {
    for (auto& tw : row) tw.second *= 0.6;
    const double share = 0.4 / double(ctx.diagonal_neighbours.size() + ctx.prior_diagonal_neighbours.size());
    for (Index f : ctx.diagonal_neighbours) row.push_back({f, share});
    for (Index g : ctx.prior_diagonal_neighbours) row.push_back({g, share});
  }
};

TEST(TilesReview, CustomRuleWithFinalStage_LeavesTiledPointsToTheTables) {
  const auto rule = std::make_shared<EveryHook>();
  const Mesh cube3 = subdivide_quad_mesh(to_mesh(cube(91)), {.levels = 3, .degree = 1, .ev_rule = nullptr});
  const Mesh top = to_mesh(spinning_top(5, 8, 92));
  for (int d : {1, 3, 5, 7})
    for (int levels : {1, 2}) {
      const Index owned = compare_with_tables(cube3, d, rule, levels, 1, name_of("cube, every-hook", d, levels))[0];
      EXPECT_GT(owned, 0) << name_of("cube, every-hook", d, levels) << ": no tile";
      compare_with_tables(top, d, rule, levels, 2, name_of("top, every-hook, 2 threads", d, levels));
    }
  // The rule does change the EVs' neighbourhoods (else the comparison says nothing about it).
  const auto with = points_of(subdivide_quad_mesh(cube3, {.levels = 1, .degree = 5, .ev_rule = rule}));
  const auto without = points_of(subdivide_quad_mesh(cube3, {.levels = 1, .degree = 5, .ev_rule = unmodified_rule()}));
  ASSERT_EQ(with.size(), without.size());
  double most = 0;
  for (std::size_t i = 0; i < with.size(); ++i) most = std::max(most, dist(with[i], without[i]));
  EXPECT_GT(most, 1e-3) << "the rule had no effect";
}

// A vertex of valence 2 in a torus: tiles near it, whose halos may wrap round it.
TEST(TilesReview, Valence2Vertex_InATorus) {
  const Mesh mesh = to_mesh(torus_with_valence2(14, 13, 6, 5, 101));
  for (int d : {1, 3, 5, 7})
    for (int levels : {1, 2}) {
      const Index owned = compare_with_tables(mesh, d, unmodified_rule(), levels, 1, name_of("valence-2 torus", d, levels))[0];
      EXPECT_GT(owned, 0) << name_of("valence-2 torus", d, levels) << ": no tile";
    }
}

// Several components: the lattice is grown again from a free quad of each; one has EVs.
TEST(TilesReview, TwoComponents) {
  const Mesh mesh = to_mesh(disjoint_union(torus(19, 18, 111), spinning_top(4, 9, 112)));
  for (int d : {1, 3, 5})
    for (int levels : {1, 2}) {
      const Index owned = compare_with_tables(mesh, d, unmodified_rule(), levels, 1, name_of("torus and top", d, levels))[0];
      EXPECT_GE(owned, Index(4 * 19 * 18)) << name_of("torus and top", d, levels) << ": the torus is not tiled whole";
    }
}

// Faces that are not quads: no tiles on the first level (the plan is empty), tiles from the
// second level on, whose input the first level's numbering made.
TEST(TilesReview, PolygonFaces_TiledFromTheSecondLevel) {
  const Poly prism = pentagonal_prism();  // two pentagons, five quads
  const Mesh mesh = to_mesh(prism);
  EXPECT_TRUE(tiles::plan(topology_from_mesh(mesh), 3).tiles.empty());
  for (int d : {1, 3}) {
    const std::vector<Index> owned = compare_with_tables(mesh, d, unmodified_rule(), 4, 1, name_of("prism", d, 4));
    EXPECT_EQ(owned[0], 0);
    EXPECT_GT(owned[3], 0) << "degree " << d << ": no tile on the fourth level";
  }
  compare_with_tables(mesh, 3, catmull_clark_rule(), 4, 2, name_of("prism, catmull-clark, 2 threads", 3, 4));
}

}  // namespace
}  // namespace nurbsub::test
