// Random sharp features on closed meshes against OpenSubdiv's Far at degree 3: random creases
// (infinitely sharp and semi-sharp, fractional values among them) and corners, CREASE_UNIFORM
// and CREASE_CHAIKIN, 1 to 3 levels, on a cube, a split cube (valence-3 EVs among regular
// vertices), a ring of cubes (valences 3, 4, 5), a torus, a spinning top (valence 5) and an
// octahedron (triangles, TRI_SUB_CATMARK and TRI_SUB_SMOOTH); and one level at a time (each
// output re-subdivided, carrying its decremented sharpness) equal to several levels at once.
#include <iostream>

#include "osd_oracle.hpp"

namespace nurbsub::test {
namespace {

// Linear subdivision of a polygon mesh (edge midpoints, face centroids): every face becomes
// quads, old vertices keep their valence, so the cube gets regular vertices beside its EVs.
Poly split(const Poly& in) {
  Poly out = in;
  std::map<std::pair<int, int>, int> mid;
  auto midpoint = [&](int a, int b) {
    const auto key = std::minmax(a, b);
    auto it = mid.find(key);
    if (it != mid.end()) return it->second;
    const P3& p = in.points[std::size_t(a)];
    const P3& q = in.points[std::size_t(b)];
    out.points.push_back({(p[0] + q[0]) / 2, (p[1] + q[1]) / 2, (p[2] + q[2]) / 2});
    return mid[key] = int(out.points.size()) - 1;
  };
  out.faces.clear();
  for (const auto& f : in.faces) {
    P3 c{0, 0, 0};
    for (int v : f)
      for (std::size_t k = 0; k < 3; ++k) c[k] += in.points[std::size_t(v)][k] / double(f.size());
    out.points.push_back(c);
    const int ci = int(out.points.size()) - 1;
    for (std::size_t k = 0; k < f.size(); ++k) {
      const int prev = f[(k + f.size() - 1) % f.size()], v = f[k], next = f[(k + 1) % f.size()];
      out.faces.push_back({v, midpoint(v, next), ci, midpoint(prev, v)});
    }
  }
  return out;
}

Poly octahedron(std::uint64_t seed) {
  Poly m;
  m.points = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  m.faces = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4}, {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
  jitter(m, seed, 0.2);
  return m;
}

struct Named {
  std::string name;
  Poly poly;
};

std::vector<Named> closed_meshes(std::uint64_t seed) {
  return {{"cube", cube(seed)},
          {"split cube", [&] {
             Poly p = split(cube(0));
             jitter(p, seed, 0.1);
             return p;
           }()},
          {"ring of cubes", cube_ring(seed)},
          {"torus 6x5", torus(6, 5, seed)},
          {"top 5", spinning_top(5, 3, seed)},
          {"octahedron", octahedron(seed)}};
}

// Random sharp features: about a third of the edges creased and a sixth of the vertices
// cornered, sharpness from a list with infinitely sharp (10), integers and fractions, or
// uniform in (0, 4).
osd::Case random_case(const Poly& p, std::uint64_t seed, CreaseMethod method, TriangleRule tri) {
  std::mt19937_64 rng(seed);
  static const float kValues[] = {10.0f, 0.3f, 1.7f, 2.5f, 1.0f, 2.0f, 0.5f, 3.2f};
  auto pick = [&]() -> float {
    const std::size_t k = std::size_t(rng() % 9);
    return k < 8 ? kValues[k] : float(4 * unit(rng) + 1e-3);
  };
  osd::Case c;
  c.points = p.points;
  c.faces = p.faces;
  c.crease_method = method;
  c.triangles = tri;
  std::set<std::pair<int, int>> edges;
  for (const auto& f : p.faces)
    for (std::size_t k = 0; k < f.size(); ++k) edges.insert(std::minmax(f[k], f[(k + 1) % f.size()]));
  for (const auto& e : edges)
    if (unit(rng) < 0.33) {
      c.crease_edges.push_back({e.first, e.second});
      c.crease_sharpness.push_back(pick());
    }
  for (int v = 0; v < int(p.points.size()); ++v)
    if (unit(rng) < 0.17) {
      c.corner_vertices.push_back(v);
      c.corner_sharpness.push_back(pick());
    }
  return c;
}

std::string describe(const std::string& mesh, std::uint64_t seed, CreaseMethod m, TriangleRule t, int levels) {
  return mesh + ", seed " + std::to_string(seed) + ", " + to_string(m) + ", triangles " + to_string(t) + ", " +
         std::to_string(levels) + " level(s)";
}

std::vector<TriangleRule> triangle_rules(const Poly& p) {
  for (const auto& f : p.faces)
    if (f.size() == 3) return {TriangleRule::catmark, TriangleRule::smooth};
  return {TriangleRule::catmark};
}

// Ours against OpenSubdiv; returns whether equal (adds a failure otherwise).
bool expect_equal_to_osd(const Mesh& ours, const osd::Case& c, int levels, const std::string& what) {
  const std::vector<P3> ref = osd::osd_points(c, levels);
  const osd::SetMatch m = osd::match_point_sets(points_of(ours), ref, 1e-12 * bbox_diagonal(ref));
  EXPECT_TRUE(m.ok) << what << ": differs from OpenSubdiv: " << m.why;
  return m.ok;
}

TEST(OsdRandom, RandomCreasesAndCornersOnClosedMeshesEqualOpenSubdiv) {
  int cases = 0, equal = 0;
  for (std::uint64_t seed = 1; seed <= 8; ++seed)
    for (const Named& n : closed_meshes(seed))
      for (CreaseMethod method : {CreaseMethod::uniform, CreaseMethod::chaikin})
        for (TriangleRule tri : triangle_rules(n.poly)) {
          const osd::Case c = random_case(n.poly, 1000 * seed + std::uint64_t(cases), method, tri);
          const Mesh mesh = osd::mesh_of(c);
          for (int levels = 1; levels <= 3; ++levels) {
            ++cases;
            const std::string what = describe(n.name, seed, method, tri, levels);
            try {
              const Mesh out = subdivide_quad_mesh(mesh, osd::options(levels, 3));
              equal += expect_equal_to_osd(out, c, levels, what);
            } catch (const InputError& e) {
              ADD_FAILURE() << what << ": refused: " << e.what();
            }
          }
        }
  std::cout << "random closed cases: " << cases << ", equal to OpenSubdiv: " << equal << "\n";
}

// The nonzero values of a list, sorted.
std::vector<float> nonzero_sorted(std::vector<float> v) {
  v.erase(std::remove(v.begin(), v.end(), 0.0f), v.end());
  std::sort(v.begin(), v.end());
  return v;
}

// CREASE_UNIFORM: each child's sharpness is its parent's less one (0 at most, infinite stays).
float decremented(float s) { return s >= kInfiniteSharpness ? kInfiniteSharpness : std::max(0.0f, s - 1.0f); }

TEST(OsdRandom, OneLevelAtATimeEqualsSeveralAtOnce) {
  constexpr int kLevels = 3;
  for (std::uint64_t seed = 11; seed <= 16; ++seed)
    for (const Named& n : closed_meshes(seed))
      for (CreaseMethod method : {CreaseMethod::uniform, CreaseMethod::chaikin})
        for (TriangleRule tri : triangle_rules(n.poly)) {
          const osd::Case c = random_case(n.poly, 7 * seed + 3, method, tri);
          const std::string what = describe(n.name, seed, method, tri, kLevels);
          try {
            const Mesh input = osd::mesh_of(c);
            const Mesh at_once = subdivide_quad_mesh(input, osd::options(kLevels, 3));
            Mesh step = input;
            for (int l = 1; l <= kLevels; ++l) {
              const SharpFeatures before = read_sharp_features(step);
              step = subdivide_quad_mesh(step, osd::options(1, 3));
              const SharpFeatures after = read_sharp_features(step);
              EXPECT_EQ(to_string(after.crease_method), to_string(method)) << what << ", level " << l;
              EXPECT_EQ(to_string(after.triangles), to_string(tri)) << what << ", level " << l;
              if (method == CreaseMethod::uniform) {
                // Every edge splits in two children, every vertex has one child; new ones are smooth.
                std::vector<float> edges, vertices;
                for (float s : before.edge) edges.insert(edges.end(), 2, decremented(s));
                for (float s : before.vertex) vertices.push_back(decremented(s));
                EXPECT_EQ(nonzero_sorted(after.edge), nonzero_sorted(edges)) << what << ", level " << l;
                EXPECT_EQ(nonzero_sorted(after.vertex), nonzero_sorted(vertices)) << what << ", level " << l;
              }
              expect_equal_to_osd(step, c, l, what + ", one at a time, level " + std::to_string(l));
            }
            const osd::SetMatch m =
                osd::match_point_sets(points_of(step), points_of(at_once), 1e-13 * bbox_diagonal(points_of(at_once)));
            EXPECT_TRUE(m.ok) << what << ": one level at a time differs from " << kLevels << " at once: " << m.why;
            const SharpFeatures fs = read_sharp_features(step), fa = read_sharp_features(at_once);
            EXPECT_EQ(nonzero_sorted(fs.edge), nonzero_sorted(fa.edge)) << what;
            EXPECT_EQ(nonzero_sorted(fs.vertex), nonzero_sorted(fa.vertex)) << what;
          } catch (const InputError& e) {
            ADD_FAILURE() << what << ": refused: " << e.what();
          }
        }
}

// The matcher and the shape parser themselves (so that a failure above is the engine's).
TEST(OsdOracle, ParserReadsTheFirstVertexAfterTheEqualsSign) {
  const std::string h =
      "// comment\nstatic const std::string s = \"v 0 0 0\\n\"\n\"v 1 0 0\\n\"\n\"v 1 1 0\\n\" \"v 0 1 0\\n\"\n"
      "\"f 1/1/1 2/2/2 3/3/3 4/4/4\\n\"\n\"t crease 2/1/0 0 1 2.5\\n\"\n\"t corner 1/1/0 2 10\\n\"\n"
      "\"t interpolateboundary 1/0/0 1\\n\"\n\"t creasemethod 0/0/1 chaikin\\n\";\n";
  const osd::Shape s = osd::parse_shape("s", osd::string_of_header(h));
  EXPECT_TRUE(s.problems.empty());
  ASSERT_EQ(s.c.points.size(), 4u);
  EXPECT_EQ(s.c.points[0], (P3{0, 0, 0}));
  ASSERT_EQ(s.c.faces.size(), 1u);
  EXPECT_EQ(s.c.faces[0], (std::vector<int>{0, 1, 2, 3}));
  ASSERT_EQ(s.c.crease_edges.size(), 1u);
  EXPECT_EQ(s.c.crease_sharpness[0], 2.5f);
  EXPECT_EQ(s.c.corner_vertices, std::vector<int>{2});
  EXPECT_EQ(s.c.boundary, BoundaryRule::edge_and_corner);
  EXPECT_EQ(s.c.crease_method, CreaseMethod::chaikin);
  EXPECT_TRUE(osd::nonmanifold_reason(4, s.c.faces).empty());
  // A fan of three quads on one edge, two faces on the same vertices, a bow tie, a lone vertex.
  EXPECT_NE(osd::nonmanifold_reason(8, {{0, 1, 2, 3}, {1, 0, 4, 5}, {0, 1, 6, 7}}), "");
  EXPECT_NE(osd::nonmanifold_reason(4, {{0, 1, 2, 3}, {3, 2, 1, 0}}), "");
  EXPECT_NE(osd::nonmanifold_reason(5, {{0, 1, 2}, {0, 3, 4}}), "");
  EXPECT_NE(osd::nonmanifold_reason(5, {{0, 1, 2, 3}}), "");
}

TEST(OsdOracle, MatcherPairsCoincidentPointsAndReportsDistances) {
  const std::vector<P3> a{{0, 0, 0}, {0, 0, 0}, {1, 0, 0}}, b{{1, 0, 0}, {0, 0, 0}, {0, 0, 0}};
  EXPECT_TRUE(osd::match_point_sets(a, b, 1e-15).ok);
  const std::vector<P3> c{{0, 0, 0}, {0, 0, 1e-9}, {1, 0, 0}};
  const osd::SetMatch m = osd::match_point_sets(a, c, 1e-12);
  EXPECT_FALSE(m.ok);
  EXPECT_NEAR(m.max_dist, 1e-9, 1e-15);
  EXPECT_FALSE(osd::match_point_sets(a, {{0, 0, 0}}, 1).ok);
  // The oracle itself: a smooth cube at one level is Catmull-Clark's (vertex count 26).
  osd::Case cube_case;
  cube_case.points = cube(0).points;
  cube_case.faces = cube(0).faces;
  EXPECT_EQ(osd::osd_points(cube_case, 1).size(), 26u);
}

}  // namespace
}  // namespace nurbsub::test
