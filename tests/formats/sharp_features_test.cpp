// Sharp features (edge and corner sharpness, boundary rule, crease method, triangle rule)
// through OBJ (OpenSubdiv's `t` tags), PLY (edge element, corner property, comments), .om
// (persistent properties) and the JSON mesh model: bit-exact round trips, the written layout,
// and every refusal naming the file and the line (or the element).
#include <OpenMesh/Core/IO/MeshIO.hh>
#include <bit>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>

#include "nurbsub/formats/documents.hpp"
#include "nurbsub/formats/json_mesh.hpp"
#include "nurbsub/formats/knot_codec.hpp"
#include "nurbsub/formats/mesh_files.hpp"
#include "nurbsub/mesh/sharp_features.hpp"
#include "nurbsub/quad/quad_mesh.hpp"
#include "formats/mesh_text.hpp"
#include "formats/sharp_text.hpp"
#include "../mesh/support.hpp"
#include "../quad/quad_support.hpp"

namespace nurbsub::test {
namespace {

using VH = Mesh::VertexHandle;

std::uint32_t fbits(float x) { return std::bit_cast<std::uint32_t>(x); }

// Awkward floats: shortest texts of 9 digits, subnormal-free tiny values, values next to 10,
// random bit patterns in [0, 12).
float awkward(std::mt19937_64& rng, int k) {
  switch (k % 6) {
    case 0: return 0.1f;
    case 1: return std::nextafter(10.0f, 0.0f);
    case 2: return 1e-7f * float(1 + rng() % 100);
    case 3: return std::nextafter(1.0f, 2.0f);
    default: {
      const float x = float(unit(rng) * 12.0);
      return std::bit_cast<float>(std::bit_cast<std::uint32_t>(x) ^ std::uint32_t(rng() & 0xff));
    }
  }
}

// Sharp features on every third edge and every fifth vertex (awkward values), the given rules.
SharpFeatures sharpen(Mesh& m, std::uint64_t seed, std::optional<BoundaryRule> b, CreaseMethod c,
                      TriangleRule t) {
  std::mt19937_64 rng(seed);
  SharpFeatures f;
  f.edge.assign(m.n_edges(), 0.0f);
  f.vertex.assign(m.n_vertices(), 0.0f);
  for (std::size_t e = 0; e < f.edge.size(); e += 3) f.edge[e] = awkward(rng, int(e));
  f.edge[1] = 10.0f;  // infinitely sharp
  for (std::size_t v = 0; v < f.vertex.size(); v += 5) f.vertex[v] = awkward(rng, int(v) + 1);
  f.boundary = b;
  f.crease_method = c;
  f.triangles = t;
  write_sharp_features(m, f);
  return f;
}

// Sharpness by vertex pair (smaller first), and per vertex.
std::map<std::pair<int, int>, std::uint32_t> edge_sharpness(const Mesh& m) {
  std::map<std::pair<int, int>, std::uint32_t> out;
  const SharpFeatures f = read_sharp_features(m);
  for (std::size_t e = 0; e < f.edge.size(); ++e) {
    if (f.edge[e] == 0) continue;
    const auto h = m.halfedge_handle(Mesh::EdgeHandle(int(e)), 0);
    const int a = m.from_vertex_handle(h).idx(), b = m.to_vertex_handle(h).idx();
    out[{std::min(a, b), std::max(a, b)}] = fbits(f.edge[e]);
  }
  return out;
}

void expect_same_sharp_features(const Mesh& a, const Mesh& b, const std::string& what) {
  const auto ea = edge_sharpness(a), eb = edge_sharpness(b);
  ASSERT_FALSE(ea.empty()) << what;
  EXPECT_EQ(ea, eb) << what;
  const SharpFeatures fa = read_sharp_features(a), fb = read_sharp_features(b);
  ASSERT_EQ(fa.vertex.size(), fb.vertex.size()) << what;
  for (std::size_t v = 0; v < fa.vertex.size(); ++v)
    EXPECT_EQ(fbits(fa.vertex[v]), fbits(fb.vertex[v])) << what << ": vertex " << v;
  EXPECT_EQ(fa.boundary, fb.boundary) << what;
  EXPECT_EQ(fa.crease_method, fb.crease_method) << what;
  EXPECT_EQ(fa.triangles, fb.triangles) << what;
}

Document as_document(MeshPtr m) { return Document{Format::om, std::move(m), "memory"}; }

// An open 5 x 4 grid of quads (boundary) with two faces split into triangles.
Mesh open_mesh() {
  std::vector<std::vector<int>> faces = grid_faces(6, 5, false, false);
  const std::vector<int> q = faces[7];
  faces[7] = {q[0], q[1], q[2]};
  faces.push_back({q[0], q[2], q[3]});
  return mesh_from_faces(30, faces);
}

// Writes and reads back `m` as `ext` ("ply-ascii": ASCII PLY).
Mesh round_trip(const Mesh& m, const std::string& ext, const TempDir& dir) {
  if (ext == "ply-ascii") {
    const std::string path = dir.file("m-ascii.ply");
    std::FILE* f = std::fopen(path.c_str(), "wb");
    EXPECT_NE(f, nullptr);
    write_mesh_ply(f, m, false);
    std::fclose(f);
    return read_mesh(path);
  }
  const std::string path = dir.file("m." + ext);
  write_document(path, as_document(std::make_shared<Mesh>(m)));
  const Document back = read_document(path);
  EXPECT_TRUE(back.is_mesh());
  return Mesh(back.mesh());
}

class SharpFiles : public ::testing::TestWithParam<std::string> {};

TEST_P(SharpFiles, RoundTrip_BitExact_EveryRule) {
  TempDir dir;
  int k = 0;
  for (std::optional<BoundaryRule> b : {std::optional<BoundaryRule>(), std::optional(BoundaryRule::clamped),
                                        std::optional(BoundaryRule::edge_only),
                                        std::optional(BoundaryRule::edge_and_corner)})
    for (CreaseMethod c : {CreaseMethod::uniform, CreaseMethod::chaikin})
      for (TriangleRule t : {TriangleRule::catmark, TriangleRule::smooth}) {
        Mesh m = open_mesh();
        sharpen(m, std::uint64_t(++k), b, c, t);
        const Mesh back = round_trip(m, GetParam(), dir);
        expect_same_sharp_features(m, back, GetParam() + " case " + std::to_string(k));
      }
}

// With quad knot data on a closed mesh: both kinds of data come back, neither disturbs the other.
TEST_P(SharpFiles, WithQuadKnotData_BothComeBack) {
  TempDir dir;
  Mesh m = to_mesh(spinning_top(5, 3, 3));
  set_strip_interval(m, Mesh::EdgeHandle(0), 2.5);
  set_degree(m, 3);
  sharpen(m, 99, BoundaryRule::edge_only, CreaseMethod::chaikin, TriangleRule::catmark);
  const Mesh back = round_trip(m, GetParam(), dir);
  expect_same_sharp_features(m, back, GetParam());
  EXPECT_EQ(knot_kind(back), KnotKind::quad);
  EXPECT_EQ(stored_degree(back), std::optional<int>(3));
  const std::vector<double> iv = edge_intervals(back);
  EXPECT_EQ(std::count(iv.begin(), iv.end(), 2.5), std::count_if(iv.begin(), iv.end(), [](double h) { return h != 1; }));
  EXPECT_GT(std::count(iv.begin(), iv.end(), 2.5), 0);
}

INSTANTIATE_TEST_SUITE_P(Formats, SharpFiles, ::testing::Values("obj", "off", "ply", "ply-ascii", "om", "json"));

TEST(SharpFiles, FloatText_ShortestAndBackThroughADouble) {
  std::mt19937_64 rng(5);
  for (int i = 0; i < 200000; ++i) {
    const float f = std::bit_cast<float>(std::uint32_t(rng() % 0x7f800000u));  // finite, >= 0
    const std::string s = shortest_float(f);
    EXPECT_EQ(fbits(*parse_float_token(s)), fbits(f)) << s;
    const double d = std::strtod(s.c_str(), nullptr);  // as a JSON parser reads it
    ASSERT_EQ(fbits(float_from_double_text(d)), fbits(f)) << s;
  }
  EXPECT_EQ(shortest_float(0.1f), "0.1");
  EXPECT_EQ(shortest_float(10.0f), "10");
}

TEST(SharpFiles, ObjLayout_OpenSubdivTagLines) {
  Mesh m = open_mesh();
  SharpFeatures f;
  f.edge.assign(m.n_edges(), 0.0f);
  f.edge[std::size_t(m.edge_handle(m.find_halfedge(VH(6), VH(1))).idx())] = 2.5f;
  f.edge[std::size_t(m.edge_handle(m.find_halfedge(VH(0), VH(1))).idx())] = 0.1f;
  f.vertex.assign(m.n_vertices(), 0.0f);
  f.vertex[7] = 10.0f;
  f.boundary = BoundaryRule::edge_only;
  f.crease_method = CreaseMethod::chaikin;
  f.triangles = TriangleRule::smooth;
  write_sharp_features(m, f);
  TempDir dir;
  write_mesh(dir.file("m.obj"), m);
  const std::string text = read_text(dir.file("m.obj"));
  EXPECT_NE(text.find("\nt crease 2/1/0 0 1 0.1\nt crease 2/1/0 1 6 2.5\nt corner 1/1/0 7 10\n"
                      "t interpolateboundary 1/0/0 2\nt creasemethod 0/0/1 chaikin\n"
                      "t smoothtriangles 0/0/1 smooth\n"),
            std::string::npos)
      << text;
  f.boundary = BoundaryRule::edge_and_corner;
  write_sharp_features(m, f);
  write_mesh(dir.file("m.obj"), m);
  EXPECT_NE(read_text(dir.file("m.obj")).find("\nt interpolateboundary 1/0/0 1\n"), std::string::npos);
  // Clamped has no OpenSubdiv tag: a comment OpenSubdiv's reader skips.
  f.boundary = BoundaryRule::clamped;
  write_sharp_features(m, f);
  write_mesh(dir.file("m.obj"), m);
  const std::string clamped = read_text(dir.file("m.obj"));
  EXPECT_NE(clamped.find("\n# nurbsub-boundary clamped\n"), std::string::npos);
  EXPECT_EQ(clamped.find("interpolateboundary"), std::string::npos);
  // Nothing sharp, default rules: no tag at all.
  remove_sharp_features(m);
  write_mesh(dir.file("m.obj"), m);
  EXPECT_EQ(read_text(dir.file("m.obj")).find("\nt "), std::string::npos);
}

// A 2 x 2 grid of quads (vertices 0..8, row-major), the tags after it, as OpenSubdiv's
// regression shapes write them (spacing, a trailing space, a tag OpenSubdiv reads and we ignore).
const char* kGrid =
    "v 0 0 0\nv 1 0 0\nv 2 0 0\nv 0 1 0\nv 1 1 0\nv 2 1 0\nv 0 2 0\nv 1 2 0\nv 2 2 0\n"
    "f 1 2 5 4\nf 2 3 6 5\nf 4 5 8 7\nf 5 6 9 8\n";  // lines 1..13

Mesh read_obj_text(const std::string& text, const std::string& name = "g.obj") {
  MeshText t = parse_obj(text, name);
  return build_mesh(t, name);
}

std::string obj_error(const std::string& tags) {
  try {
    (void)read_obj_text(std::string(kGrid) + tags);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(SharpFiles, ObjTags_AsOpenSubdivWritesThem) {
  const Mesh m = read_obj_text(std::string(kGrid) +
                               "t crease 2/1/0  0 1  2.5\n"
                               "t crease 4/2/0 1 4 4 7 1 3\n"           // pairs, one value each
                               "t crease 4/1/0 3 4 4 5 10.0\n"          // pairs, one value for all
                               "t corner 2/1/0 0 8 0.7\n"
                               "t corner 1/1/0 2 1.4 \n"
                               "t interpolateboundary 1/0/0 1 \n"
                               "t facevaryinginterpolateboundary 1/0/0 1\n"
                               "t creasemethod 0/0/1 chaikin\n"
                               "t smoothtriangles 0/0/1 smooth\n");
  const auto e = edge_sharpness(m);
  const std::map<std::pair<int, int>, std::uint32_t> want = {
      {{0, 1}, fbits(2.5f)}, {{1, 4}, fbits(1.0f)}, {{4, 7}, fbits(3.0f)},
      {{3, 4}, fbits(10.0f)}, {{4, 5}, fbits(10.0f)}};
  EXPECT_EQ(e, want);
  const SharpFeatures f = read_sharp_features(m);
  ASSERT_EQ(f.vertex.size(), 9u);
  EXPECT_EQ(f.vertex[0], 0.7f);
  EXPECT_EQ(f.vertex[8], 0.7f);
  EXPECT_EQ(f.vertex[2], 1.4f);
  EXPECT_EQ(f.vertex[4], 0.0f);
  EXPECT_EQ(f.boundary, BoundaryRule::edge_and_corner);
  EXPECT_EQ(f.crease_method, CreaseMethod::chaikin);
  EXPECT_EQ(f.triangles, TriangleRule::smooth);
  // interpolateboundary 2 is edge-only, "normal" the uniform method; a repeated crease: the last.
  const Mesh n = read_obj_text(std::string(kGrid) + "t interpolateboundary 1/0/0 2\nt creasemethod 0/0/1 normal\n"
                                                    "t crease 2/1/0 0 1 1\nt crease 2/1/0 1 0 3\n");
  const SharpFeatures g = read_sharp_features(n);
  EXPECT_EQ(g.boundary, BoundaryRule::edge_only);
  EXPECT_EQ(g.crease_method, CreaseMethod::uniform);
  EXPECT_EQ(edge_sharpness(n), (std::map<std::pair<int, int>, std::uint32_t>{{{0, 1}, fbits(3.0f)}}));
  // No tag: no boundary rule stored (boundary_rule_of decides).
  EXPECT_FALSE(read_sharp_features(read_obj_text(kGrid)).boundary);
}

TEST(SharpFiles, ObjTagErrors_NameTheFileAndTheLine) {
  struct Case {
    const char* tags;
    const char* expected;  // after "g.obj:LINE: "
    int line;
  };
  const Case cases[] = {
      {"t hole 1/0/0 0\n", "t hole: holes are not supported", 14},
      {"t vertexedit 1/0/0 0\n", "t vertexedit: hierarchical edits are not supported", 14},
      {"t edgeedit 1/0/0 0\n", "t edgeedit: hierarchical edits are not supported", 14},
      {"t faceedit 1/0/0 0\n", "t faceedit: hierarchical edits are not supported", 14},
      {"t interpolateboundary 1/0/0 0\n", "holes are not supported", 14},
      {"t interpolateboundary 1/0/0 3\n", "t interpolateboundary: 3 is not a boundary rule", 14},
      {"t interpolateboundary 2/0/0 1 1\n", "t interpolateboundary: expected 1/0/0", 14},
      {"\nt sharpness 1/1/0 0 1\n", "unknown tag 'sharpness'", 15},
      {"t crease 2/1/0 0 1\n", "t crease: the counts declare 1 numbers after the 2 integers, the line has 0", 14},
      {"t crease 2/1/0 0 1 1 7\n", "t crease: more values than the counts 2/1/0 declare: '7'", 14},
      {"t crease 3/1/0 0 1 2 1\n", "t crease: expected vertex pairs", 14},
      {"t crease 4/3/0 0 1 1 2 1 1 1\n", "t crease: expected vertex pairs", 14},
      {"t crease 2/x/0 0 1 1\n", "t crease: '2/x/0' is not the counts", 14},
      {"t crease 2/1 0 1 1\n", "is not the counts", 14},
      {"t crease 2/1/0 0 1 -1\n", "t crease: sharpness -1 is negative", 14},
      {"t crease 2/1/0 0 1 nan\n", "t crease: sharpness nan is not a number", 14},
      {"t crease 2/1/0 0 1 inf\n", "t crease: sharpness inf is not finite", 14},
      {"t crease 2/1/0 0 1 soft\n", "t crease: 'soft' is not a number", 14},
      {"t crease 2/1/0 0 a 1\n", "t crease: 'a' is not an integer", 14},
      {"t crease 2/1/0 0 -1 1\n", "t crease: vertex -1 is out of range", 14},
      {"t crease 2/1/0 0 99 1\n", "t crease: vertex 99 is out of range (the mesh has 9 vertices", 14},
      {"t crease 2/1/0 0 4 1\n", "t crease: edge (0, 4) is not an edge of the mesh", 14},
      {"t corner 1/1/0 99 1\n", "t corner: vertex 99 is out of range", 14},
      {"t corner 2/3/0 0 1 1 1 1\n", "t corner: expected vertices and one sharpness", 14},
      {"t corner 1/1/0 0 -0.5\n", "t corner: sharpness -0.5 is negative", 14},
      {"t creasemethod 0/0/1 fancy\n", "t creasemethod: 'fancy' is not a crease method", 14},
      {"t smoothtriangles 0/0/1 loop\n", "t smoothtriangles: 'loop' is not a triangle rule", 14},
      {"t creasemethod 0/0/1 chaikin\nt creasemethod 0/0/1 normal\n", "the crease method is given twice (first on line 14)", 15},
      {"# nurbsub-boundary clamped\nt interpolateboundary 1/0/0 2\n", "the boundary rule is given twice (first on line 14)", 15},
      {"# nurbsub-boundary sideways\n", "nurbsub-boundary: 'sideways' is not a boundary rule", 14},
      {"t\n", "a t line without a tag name", 14},
  };
  for (const Case& c : cases) {
    const std::string got = obj_error(c.tags);
    const std::string prefix = "g.obj:" + std::to_string(c.line) + ": ";
    EXPECT_EQ(got.rfind(prefix, 0), 0u) << c.tags << " -> " << got;
    EXPECT_NE(got.find(c.expected), std::string::npos) << c.tags << " -> " << got;
  }
  // A tag before the vertices it names is read once they are all in.
  EXPECT_EQ(edge_sharpness(read_obj_text("t crease 2/1/0 0 1 1\n" + std::string(kGrid))).size(), 1u);
}

// The rules of a clamped comment round-trip; the OBJ reader accepts the comment after faces too.
TEST(SharpFiles, ObjClampedComment_Read) {
  const Mesh m = read_obj_text(std::string(kGrid) + "#   nurbsub-boundary clamped\n");
  EXPECT_EQ(read_sharp_features(m).boundary, BoundaryRule::clamped);
}

std::string ply_error(const std::string& text) {
  try {
    MeshText t = parse_ply(text, "e.ply");
    (void)build_mesh(t, "e.ply");
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

const char* kPlyHead =
    "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
    "property float corner\nelement face 1\nproperty list uchar int vertex_indices\n"
    "element edge 1\nproperty int vertex1\nproperty int vertex2\nproperty float crease\nend_header\n"
    "0 0 0 0\n1 0 0 0.5\n1 1 0 0\n0 1 0 0\n4 0 1 2 3\n";  // the edge entry is line 20

TEST(SharpFiles, PlyEdgeElement_ReadAndErrors) {
  MeshText t = parse_ply(std::string(kPlyHead) + "1 2 3.25\n", "e.ply");
  const Mesh m = build_mesh(t, "e.ply");
  EXPECT_EQ(edge_sharpness(m), (std::map<std::pair<int, int>, std::uint32_t>{{{1, 2}, fbits(3.25f)}}));
  EXPECT_EQ(read_sharp_features(m).vertex.at(1), 0.5f);
  EXPECT_NE(ply_error(std::string(kPlyHead) + "0 2 1\n").find("e.ply:20: edge 0: edge (0, 2) is not an edge of the mesh"),
            std::string::npos);
  EXPECT_NE(ply_error(std::string(kPlyHead) + "0 1 -2\n").find("e.ply:20: crease sharpness -2 is negative"),
            std::string::npos);
  EXPECT_NE(ply_error(std::string(kPlyHead) + "0 7 1\n").find("e.ply:20: vertex index 7 is out of range"),
            std::string::npos);
  std::string bad_corner = kPlyHead;
  bad_corner.replace(bad_corner.find("1 0 0 0.5"), 9, "1 0 0 nan");
  EXPECT_NE(ply_error(bad_corner + "0 1 1\n").find("e.ply:16: corner sharpness nan is not a number"), std::string::npos);
  // An edge element without crease is another tool's (plain edges): skipped.
  std::string plain = kPlyHead;
  plain.replace(plain.find("property float crease\n"), 22, "");
  plain.replace(plain.find("element edge 1\n"), 0, "comment nurbsub-boundary edge-and-corner\n");
  MeshText p = parse_ply(plain + "0 1\n", "p.ply");
  const Mesh pm = build_mesh(p, "p.ply");
  EXPECT_TRUE(edge_sharpness(pm).empty());
  EXPECT_EQ(read_sharp_features(pm).boundary, BoundaryRule::edge_and_corner);
  std::string no_ends = kPlyHead;
  no_ends.replace(no_ends.find("property int vertex2\n"), 21, "");
  EXPECT_NE(ply_error(no_ends + "0 1\n").find("e.ply:10: the edge element has a crease property but lacks vertex1 or vertex2"),
            std::string::npos);
  EXPECT_NE(ply_error("ply\nformat ascii 1.0\ncomment nurbsub-triangles loop\nelement vertex 0\nproperty float x\n"
                      "property float y\nproperty float z\nend_header\n")
                .find("e.ply:3: nurbsub-triangles: 'loop' is not a triangle rule"),
            std::string::npos);
}

TEST(SharpFiles, BinaryPlyNegativeCrease_NamesTheEdgeEntry) {
  Mesh m = open_mesh();
  SharpFeatures f;
  f.edge.assign(m.n_edges(), 0.0f);
  f.edge[4] = 2.0f;
  write_sharp_features(m, f);
  TempDir dir;
  write_mesh(dir.file("b.ply"), m);
  std::string bytes = read_text(dir.file("b.ply"));
  // The last 4 bytes are the only edge entry's crease (float, little-endian).
  const float minus = -2.0f;
  std::memcpy(&bytes[bytes.size() - 4], &minus, 4);
  write_text(dir.file("b.ply"), bytes);
  try {
    (void)read_mesh(dir.file("b.ply"));
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), dir.file("b.ply") + ": edge 0: crease sharpness -2 is negative (0 is smooth)");
  }
}

TEST(SharpFiles, Om_OpenMeshReadsOurProperties_AndOursValidatesThem) {
  Mesh m = open_mesh();
  const SharpFeatures f = sharpen(m, 4, BoundaryRule::edge_and_corner, CreaseMethod::chaikin, TriangleRule::smooth);
  TempDir dir;
  write_mesh(dir.file("s.om"), m);
  Mesh om;
  OpenMesh::IO::Options opt;
  ASSERT_TRUE(OpenMesh::IO::read_mesh(om, dir.file("s.om"), opt));  // OpenMesh alone
  OpenMesh::EPropHandleT<float> s;
  ASSERT_TRUE(om.get_property_handle(s, kSharpnessProperty));
  for (auto e : om.edges()) EXPECT_EQ(fbits(om.property(s, e)), fbits(f.edge[std::size_t(e.idx())]));
  OpenMesh::MPropHandleT<int> b;
  ASSERT_TRUE(om.get_property_handle(b, kBoundaryRuleProperty));
  EXPECT_EQ(om.property(b), int(BoundaryRule::edge_and_corner));
  // Ours keeps them persistent: read and written again, the same bytes.
  write_mesh(dir.file("again.om"), read_mesh(dir.file("s.om")));
  EXPECT_EQ(read_text(dir.file("s.om")), read_text(dir.file("again.om")));

  // A negative sharpness, a NaN corner, a rule out of range: errors naming the file.
  Mesh bad = open_mesh();
  SharpFeatures g;
  g.edge.assign(bad.n_edges(), 0.0f);
  g.edge[3] = -1.0f;
  write_sharp_features(bad, g);
  write_mesh(dir.file("neg.om"), bad);
  try {
    (void)read_mesh(dir.file("neg.om"));
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind(dir.file("neg.om") + ": edge 3 (vertices ", 0), 0u) << what;
    EXPECT_NE(what.find("has sharpness -1"), std::string::npos) << what;
  }
  g.edge[3] = 0;
  g.vertex.assign(bad.n_vertices(), 0.0f);
  g.vertex[2] = std::nanf("");
  write_sharp_features(bad, g);
  write_mesh(dir.file("nan.om"), bad);
  try {
    (void)read_mesh(dir.file("nan.om"));
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(dir.file("nan.om") + ": vertex 2 has corner sharpness"), std::string::npos) << e.what();
  }
  remove_sharp_features(bad);
  OpenMesh::MPropHandleT<int> rule;
  bad.add_property(rule, kTriangleRuleProperty);
  bad.mproperty(rule).set_persistent(true);
  bad.property(rule) = 7;
  write_mesh(dir.file("rule.om"), bad);
  try {
    (void)read_mesh(dir.file("rule.om"));
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(dir.file("rule.om") + ": mesh property \"nurbsub:triangles\" holds 7"),
              std::string::npos) << e.what();
  }
  // A sharpness of another type (a double) is refused, not dropped.
  Mesh typed = open_mesh();
  OpenMesh::EPropHandleT<double> wrong;
  typed.add_property(wrong, kSharpnessProperty);
  typed.property(wrong).set_persistent(true);
  write_mesh(dir.file("double.om"), typed);
  try {
    (void)read_mesh(dir.file("double.om"));
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("property 'nurbsub:sharpness' has type double, not the float it needs"),
              std::string::npos) << e.what();
    EXPECT_EQ(std::string(e.what()).rfind(dir.file("double.om"), 0), 0u) << e.what();
  }
}

std::string json_error(const std::string& extra) {
  const std::string doc = R"({"type":"mesh","points":[[0,0,0],[1,0,0],[1,1,0],[0,1,0]],"faces":[[0,1,2,3]])" + extra + "}";
  try {
    (void)read_json_document(doc, "m.json");
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(SharpFiles, JsonModel_ReadWrittenAndErrorsNameTheElement) {
  const JsonDocument d = read_json_document(
      R"({"type":"mesh","points":[[0,0,0],[1,0,0],[1,1,0],[0,1,0]],"faces":[[0,1,2,3]],)"
      R"("boundary":"edge-only","creases":[[0,1,2.5],[2,1,0.1]],"corners":[[3,10]],"crease_method":"chaikin","triangles":"smooth"})",
      "m.json");
  ASSERT_TRUE(d.mesh);
  EXPECT_EQ(edge_sharpness(*d.mesh),
            (std::map<std::pair<int, int>, std::uint32_t>{{{0, 1}, fbits(2.5f)}, {{1, 2}, fbits(0.1f)}}));
  const SharpFeatures f = read_sharp_features(*d.mesh);
  EXPECT_EQ(f.vertex.at(3), 10.0f);
  EXPECT_EQ(f.boundary, BoundaryRule::edge_only);
  EXPECT_EQ(f.crease_method, CreaseMethod::chaikin);
  EXPECT_EQ(f.triangles, TriangleRule::smooth);
  const nlohmann::json j = nlohmann::json::parse(write_json_mesh(*d.mesh));
  EXPECT_EQ(j.at("boundary"), "edge-only");
  EXPECT_EQ(j.at("crease_method"), "chaikin");
  EXPECT_EQ(j.at("triangles"), "smooth");
  EXPECT_EQ(j.at("creases"), nlohmann::json::parse("[[0,1,2.5],[1,2,0.1]]"));
  EXPECT_EQ(j.at("corners"), nlohmann::json::parse("[[3,10]]"));

  EXPECT_NE(json_error(R"(,"creases":[[0,2,1]])").find("m.json: creases[0]: edge (0, 2) is not an edge of the mesh"), std::string::npos);
  EXPECT_NE(json_error(R"(,"creases":[[0,1,1],[1,2,-3]])").find("m.json: creases[1][2]: sharpness -3 is negative"), std::string::npos);
  EXPECT_NE(json_error(R"(,"creases":[[0,9,1]])").find("m.json: creases[0][1]: "), std::string::npos);
  EXPECT_NE(json_error(R"(,"creases":[[0,1]])").find("m.json: creases[0]: expected [i, j, sharpness]"), std::string::npos);
  EXPECT_NE(json_error(R"(,"corners":[[0,"sharp"]])").find("m.json: corners[0][1]: expected a sharpness"), std::string::npos);
  EXPECT_NE(json_error(R"(,"boundary":"none")").find("m.json: boundary: \"none\" is not one of"), std::string::npos);
  EXPECT_NE(json_error(R"(,"triangles":3)").find("m.json: triangles: expected"), std::string::npos);
  EXPECT_NE(json_error(R"(,"crease":[[0,1,1]])").find("unknown key \"crease\" (did you mean \"creases\"?)"), std::string::npos);
}

// A plain grid with sharp features is written to JSON as a mesh, not as the surface it is.
TEST(SharpFiles, JsonPlainGridWithCreases_StaysAMesh) {
  Mesh m = mesh_from_faces(20, grid_faces(5, 4, false, false));
  SharpFeatures f;
  f.edge.assign(m.n_edges(), 0.0f);
  f.edge[0] = 3.0f;
  write_sharp_features(m, f);
  TempDir dir;
  write_document(dir.file("g.json"), as_document(std::make_shared<Mesh>(m)));
  const Document back = read_document(dir.file("g.json"));
  ASSERT_TRUE(back.is_mesh());
  EXPECT_EQ(edge_sharpness(back.mesh()), edge_sharpness(m));
}

TEST(SharpFiles, InfiniteSharpness_TextWritersRefuseAndWriteNothing) {
  Mesh m = open_mesh();
  SharpFeatures f;
  f.edge.assign(m.n_edges(), 0.0f);
  f.edge[2] = INFINITY;
  write_sharp_features(m, f);
  TempDir dir;
  for (const char* ext : {"obj", "ply", "json"}) {
    const std::string path = dir.file(std::string("inf.") + ext);
    try {
      write_document(path, as_document(std::make_shared<Mesh>(m)));
      ADD_FAILURE() << ext << ": no error";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("has sharpness inf, which only .om files hold"), std::string::npos)
          << ext << ": " << e.what();
    }
    EXPECT_FALSE(std::filesystem::exists(path)) << ext;
  }
  // .om holds it (as OpenSubdiv's sharpness, anything from 10 up is infinitely sharp).
  write_mesh(dir.file("inf.om"), m);
  EXPECT_TRUE(std::isinf(read_sharp_features(read_mesh(dir.file("inf.om"))).edge.at(2)));
}

}  // namespace
}  // namespace nurbsub::test
