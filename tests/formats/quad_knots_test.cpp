// Quad-mesh knot data (per-strip intervals, ratios, degree, weights) through every mesh format
// and the JSON mesh model: bit-exact round trips, a file subdivided again equal to two levels at
// once, OpenMesh's own .om reader seeing the properties, and the codec's refusals.
#include <OpenMesh/Core/IO/MeshIO.hh>
#include <bit>
#include <cmath>
#include <map>
#include <nlohmann/json.hpp>

#include "nurbsub/formats/documents.hpp"
#include "nurbsub/formats/json_mesh.hpp"
#include "nurbsub/formats/json_model.hpp"
#include "nurbsub/formats/knot_codec.hpp"
#include "nurbsub/formats/mesh_files.hpp"
#include "../mesh/support.hpp"
#include "../quad/quad_support.hpp"

namespace nurbsub::test {
namespace {

using VH = Mesh::VertexHandle;

std::uint64_t bits_of(double x) { return std::bit_cast<std::uint64_t>(x); }

// A closed quad mesh with EVs of valence 3 and 5, random intervals on every strip (some left at
// 1), ratios on two strips, degree 3, and (when rational) random weights.
MeshPtr knotted_top(bool rational, std::uint64_t seed) {
  auto m = std::make_shared<Mesh>(to_mesh(spinning_top(5, 3, seed)));
  std::mt19937_64 rng(seed);
  const PolyTopology t = topology_from_mesh(*m);
  const Strips s = find_strips(t);
  for (Index k = 0; k < s.count; ++k)
    if (k % 4 != 3) set_strip_interval(*m, Mesh::EdgeHandle(int(s.first_edge[std::size_t(k)])), 0.1 + 3 * unit(rng));
  set_strip_ratio(*m, m->halfedge_handle(Mesh::EdgeHandle(int(s.first_edge[0])), 0), 0.3 + 0.1 * unit(rng));
  set_strip_ratio(*m, m->halfedge_handle(Mesh::EdgeHandle(int(s.first_edge[1])), 1), 0.6 + 0.1 * unit(rng));
  set_degree(*m, 3);
  if (rational) {
    std::vector<double> w(m->n_vertices());
    for (double& x : w) x = 0.5 + 1.5 * unit(rng);
    set_weights(*m, w);
  }
  return m;
}

// Edge intervals by vertex pair (smaller index first), ratios by directed halfedge.
std::map<std::pair<int, int>, double> intervals_by_pair(const Mesh& m) {
  std::map<std::pair<int, int>, double> out;
  const std::vector<double> iv = edge_intervals(m);
  for (auto e : m.edges()) {
    const int a = m.from_vertex_handle(m.halfedge_handle(e, 0)).idx(), b = m.to_vertex_handle(m.halfedge_handle(e, 0)).idx();
    out[{std::min(a, b), std::max(a, b)}] = iv[std::size_t(e.idx())];
  }
  return out;
}
std::map<std::pair<int, int>, double> ratios_by_halfedge(const Mesh& m) {
  std::map<std::pair<int, int>, double> out;
  const std::vector<double> hr = halfedge_ratios(m);
  if (hr.empty()) return out;
  for (auto h : m.halfedges())
    if (!std::isnan(hr[std::size_t(h.idx())]))
      out[{m.from_vertex_handle(h).idx(), m.to_vertex_handle(h).idx()}] = hr[std::size_t(h.idx())];
  return out;
}

void expect_same_knots(const Mesh& a, const Mesh& b) {
  ASSERT_EQ(a.n_vertices(), b.n_vertices());
  ASSERT_EQ(a.n_faces(), b.n_faces());
  for (auto v : a.vertices())
    for (int c = 0; c < 3; ++c)
      ASSERT_EQ(bits_of(a.point(v)[c]), bits_of(b.point(v)[c])) << "vertex " << v.idx();
  const auto ia = intervals_by_pair(a), ib = intervals_by_pair(b);
  ASSERT_EQ(ia.size(), ib.size());
  for (const auto& [k, h] : ia) {
    ASSERT_TRUE(ib.count(k)) << k.first << "-" << k.second;
    EXPECT_EQ(bits_of(h), bits_of(ib.at(k))) << "edge " << k.first << "-" << k.second;
  }
  const auto ra = ratios_by_halfedge(a), rb = ratios_by_halfedge(b);
  EXPECT_EQ(ra.size(), rb.size());
  for (const auto& [k, r] : ra) {
    ASSERT_TRUE(rb.count(k)) << "ratio " << k.first << "->" << k.second;
    EXPECT_EQ(bits_of(r), bits_of(rb.at(k))) << "ratio " << k.first << "->" << k.second;
  }
  EXPECT_EQ(stored_degree(a), stored_degree(b));
  const std::vector<double> wa = vertex_weights(a), wb = vertex_weights(b);
  ASSERT_EQ(wa.size(), wb.size());
  for (std::size_t i = 0; i < wa.size(); ++i) EXPECT_EQ(bits_of(wa[i]), bits_of(wb[i])) << "weight " << i;
}

Document as_document(MeshPtr m) { return Document{Format::om, std::move(m), "memory"}; }

class QuadKnotFiles : public ::testing::TestWithParam<std::string> {};

TEST_P(QuadKnotFiles, RoundTrip_BitExact) {
  for (bool rational : {false, true}) {
    const MeshPtr m = knotted_top(rational, 7 + std::uint64_t(rational));
    TempDir dir;
    const std::string path = dir.file("top." + GetParam());
    write_document(path, as_document(m));
    const Document back = read_document(path);
    ASSERT_TRUE(back.is_mesh());
    EXPECT_EQ(knot_kind(back.mesh()), KnotKind::quad);
    expect_same_knots(*m, back.mesh());
  }
}

// Polynomial data: rational points are carried between levels in homogeneous form, and a file
// holds them divided by their weights, so there the two ways round differ by rounding.
TEST_P(QuadKnotFiles, SubdividedFileSubdividedAgain_EqualsTwoLevelsAtOnce) {
  const MeshPtr m = knotted_top(false, 11);
  QuadOptions one;
  one.levels = 1;
  QuadOptions two = one;
  two.levels = 2;
  const Mesh at_once = subdivide_quad_mesh(*m, two);
  TempDir dir;
  const std::string path = dir.file("level1." + GetParam());
  write_document(path, as_document(std::make_shared<Mesh>(subdivide_quad_mesh(*m, one))));
  const Document back = read_document(path);
  const Mesh again = subdivide_quad_mesh(back.mesh(), one);
  // The knot data of level 1 read back bit for bit (RoundTrip_BitExact), so the second level
  // has the same rows. .om keeps OpenMesh's numbering, and then the points are the same bits.
  // A text format is rebuilt face by face (add_face numbers the edges in its own order), so
  // the second level sums each point's quads in another order: equal to rounding (1e-15 of
  // the size), at other vertex indices.
  ASSERT_EQ(at_once.n_vertices(), again.n_vertices());
  if (GetParam() == "om") {
    for (auto v : at_once.vertices())
      for (int c = 0; c < 3; ++c)
        ASSERT_EQ(bits_of(at_once.point(v)[c]), bits_of(again.point(v)[c])) << "vertex " << v.idx();
  } else {
    const std::vector<P3> a = points_of(at_once), b = points_of(again);
    const MatchResult r = match_points(a, b, 1e-15 * bbox_diagonal(a));
    EXPECT_TRUE(r.ok) << r.why << " (largest distance " << r.max_dist << ")";
  }
  EXPECT_EQ(at_once.n_faces(), again.n_faces());
}

INSTANTIATE_TEST_SUITE_P(Formats, QuadKnotFiles, ::testing::Values("obj", "off", "ply", "om", "json"));

TEST(QuadKnotFiles, OpenMeshReadsOurOm_AndOurReaderKeepsThePropertiesPersistent) {
  const MeshPtr m = knotted_top(true, 21);
  TempDir dir;
  write_mesh(dir.file("top.om"), *m);
  Mesh om;
  OpenMesh::IO::Options opt;
  ASSERT_TRUE(OpenMesh::IO::read_mesh(om, dir.file("top.om"), opt));  // OpenMesh alone
  OpenMesh::EPropHandleT<double> e;
  OpenMesh::HPropHandleT<double> h;
  OpenMesh::MPropHandleT<int> d;
  OpenMesh::VPropHandleT<double> w;
  ASSERT_TRUE(om.get_property_handle(e, kQuadIntervalProperty));
  ASSERT_TRUE(om.get_property_handle(h, kQuadRatioProperty));
  ASSERT_TRUE(om.get_property_handle(d, kQuadDegreeProperty));
  ASSERT_TRUE(om.get_property_handle(w, kQuadWeightProperty));
  EXPECT_EQ(om.property(d), 3);
  expect_same_knots(*m, om);
  const Mesh ours = read_mesh(dir.file("top.om"));
  ASSERT_TRUE(ours.get_property_handle(h, kQuadRatioProperty));
  EXPECT_TRUE(ours.property(h).persistent());
  ASSERT_TRUE(ours.get_property_handle(d, kQuadDegreeProperty));
  EXPECT_TRUE(ours.mproperty(d).persistent());
  // Written again from what was read: the same bytes.
  write_mesh(dir.file("again.om"), ours);
  EXPECT_EQ(read_text(dir.file("top.om")), read_text(dir.file("again.om")));
}

TEST(QuadKnotFiles, NanIntervalInOm_RefusedBySubdivisionAndByTheTextWriters) {
  const MeshPtr m = knotted_top(false, 3);
  set_strip_interval(*m, Mesh::EdgeHandle(0), std::nan(""));
  TempDir dir;
  write_mesh(dir.file("nan.om"), *m);  // .om holds any double
  const Mesh back = read_mesh(dir.file("nan.om"));
  try {
    (void)subdivide_quad_mesh(back, {});
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("is not finite"), std::string::npos) << e.what();
  }
  try {
    write_mesh(dir.file("nan.obj"), back);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("is not finite"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(dir.file("nan.obj")));
}

TEST(QuadKnotFiles, CommentLayout_OneEntryPerStripKeyedByVertices) {
  const MeshPtr m = std::make_shared<Mesh>(to_mesh(cube(3)));
  set_strip_interval(*m, m->edge_handle(m->find_halfedge(VH(0), VH(2))), 2.5);
  set_degree(*m, 3);
  const std::optional<std::string> c = encode_knot_comment(*m);
  ASSERT_TRUE(c);
  // The cube's three strips: only the one of interval 2.5 is written, from its first edge.
  const nlohmann::json j = nlohmann::json::parse(*c);
  EXPECT_EQ(j.at("type"), "quad");
  EXPECT_EQ(j.at("version"), 1);
  EXPECT_EQ(j.at("degree"), 3);
  ASSERT_EQ(j.at("intervals").size(), 1u);
  const int a = j["intervals"][0][0], b = j["intervals"][0][1];
  const double hv = j["intervals"][0][2];
  EXPECT_EQ(hv, 2.5);
  // The edge named lies in the strip of edge (0, 2): parallel to it in the cube (same axis).
  const P3 pa = points_of(*m)[std::size_t(a)], pb = points_of(*m)[std::size_t(b)];
  EXPECT_TRUE(m->find_halfedge(VH(a), VH(b)).is_valid());
  EXPECT_GT(std::abs(pa[1] - pb[1]), 0.4);  // edge (0, 2) runs along y
  EXPECT_EQ(c->find(' '), std::string::npos);
}

std::string decode_error(const std::string& comment) {
  Mesh m = to_mesh(cube(3));
  try {
    decode_knot_comment(m, comment);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(QuadKnotFiles, CommentErrors_NameTheEntryAndTheEdge) {
  EXPECT_NE(decode_error(R"({"type":"quad","version":1,"intervals":[[0,2,-1]]})").find("intervals[0]: edge (0, 2): interval -1 is negative"),
            std::string::npos);
  // JSON has no NaN or infinity, and 1e999 is no double: the comment is not valid JSON.
  EXPECT_NE(decode_error(R"({"type":"quad","version":1,"intervals":[[0,2,1e999]]})").find("not valid JSON"),
            std::string::npos);
  EXPECT_NE(decode_error(R"({"type":"quad","version":1,"intervals":[[0,9,1]]})").find("intervals[0][1]: vertex 9 is out of range"),
            std::string::npos);
  EXPECT_NE(decode_error(R"({"type":"quad","version":1,"intervals":[[0,7,1]]})").find("edge (0, 7) is not an edge"),
            std::string::npos);
  EXPECT_NE(decode_error(R"({"type":"quad","version":1,"ratios":[[0,2,1.5]]})").find("ratio 1.5 is not inside (0, 1)"),
            std::string::npos);
  EXPECT_NE(decode_error(R"({"type":"quad","version":2})").find("version"), std::string::npos);
  EXPECT_NE(decode_error(R"({"type":"quad","version":1,"knots":[]})").find("quad knot comment: unknown key \"knots\""), std::string::npos);
  // Edges (0, 2) and (4, 6) are opposite edges of the cube's face 0 4 6 2: one strip.
  const std::string both = decode_error(R"({"type":"quad","version":1,"intervals":[[0,2,1],[4,6,2]]})");
  EXPECT_NE(both.find("intervals[1]: face "), std::string::npos) << both;
  EXPECT_NE(both.find("edge (4, 6)"), std::string::npos) << both;
  EXPECT_NE(both.find("edge (0, 2)"), std::string::npos) << both;
}

TEST(QuadKnotFiles, InconsistentStripInMemory_NothingWrittenAndTheMessageNamesFaceAndEdges) {
  Mesh m = to_mesh(cube(3));
  std::vector<double> iv(m.n_edges(), 1.0);
  iv[std::size_t(m.edge_handle(m.find_halfedge(VH(0), VH(2))).idx())] = 2.0;  // its strip-mates stay 1
  set_edge_intervals(m, iv);
  TempDir dir;
  for (const char* ext : {"obj", "off", "ply", "json"}) {
    const std::string path = dir.file(std::string("bad.") + ext);
    try {
      write_document(path, as_document(std::make_shared<Mesh>(m)));
      ADD_FAILURE() << ext << ": no error";
    } catch (const InputError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("face "), std::string::npos) << what;
      EXPECT_NE(what.find("opposite edges edge ("), std::string::npos) << what;
      EXPECT_NE(what.find("have different intervals"), std::string::npos) << what;
    }
    EXPECT_FALSE(std::filesystem::exists(path)) << ext;
  }
}

std::string json_mesh_error(const std::string& text) {
  try {
    (void)read_json_document(text, "m.json");
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(JsonMeshModel, Errors_NameTheElement) {
  const std::string pts = R"("points": [[0,0,0],[1,0,0],[1,1,0],[0,1,0],[0,0,1],[1,0,1]])";
  EXPECT_NE(json_mesh_error(R"({"type":"mesh",)" + pts + R"(,"faces":[[0,1,2,9]]})").find("m.json: faces[0][3]: 9 is outside 0..5"),
            std::string::npos);
  EXPECT_NE(json_mesh_error(R"({"type":"mesh",)" + pts + R"(,"faces":[[0,1,2,3],[0,1,4],[1,0,5]]})").find("m.json: edge (0, 1) is shared by 3 faces (non-manifold edge)"),
            std::string::npos);
  EXPECT_NE(json_mesh_error(R"({"type":"mesh",)" + pts + R"(,"faces":[[0,1,2,3],[0,1,4]]})").find("run the same way"),
            std::string::npos);
  EXPECT_NE(json_mesh_error(R"({"type":"mesh",)" + pts + R"(,"faces":[[0,1,2]],"intervals":[[0,3,1]]})").find("m.json: intervals[0]: edge (0, 3) is not an edge"),
            std::string::npos);
  // Unknown keys are refused, naming the line and the nearest known key: a mistyped
  // "intervals" would otherwise give uniform knots.
  EXPECT_EQ(json_mesh_error(R"({"type":"mesh",)" + pts + "\n" + R"(,"faces":[[0,1,2]],"interval":[[0,1,2]]})"),
            "m.json:2: unknown key \"interval\" (did you mean \"intervals\"?)");
  EXPECT_NE(json_mesh_error(R"({"type":"mesh","points":[[0,0]],"faces":[]})").find("m.json: points[0]: expected 3 coordinates"),
            std::string::npos);
}

TEST(JsonMeshModel, Moebius_NotOrientable) {
  // A Moebius band of 4 quads (6 vertices... a strip of 4 quads glued with a half twist).
  std::string pts = R"("points": [[0,0,0],[1,0,0],[2,0,0],[3,0,0],[0,1,0],[1,1,0],[2,1,0],[3,1,0]])";
  // Quads 0-1-5-4, 1-2-6-5, 2-3-7-6, and 3-0-4-7 would close a cylinder; 3-4-0-7 twists it.
  const std::string e = json_mesh_error(R"({"type":"mesh",)" + pts + R"(,"faces":[[0,1,5,4],[1,2,6,5],[2,3,7,6],[3,4,0,7]]})");
  EXPECT_NE(e.find("not orientable"), std::string::npos) << e;
}

TEST(JsonMeshModel, WrittenShape_OneIntervalEntryPerStrip) {
  const MeshPtr m = knotted_top(false, 5);
  const nlohmann::json j = nlohmann::json::parse(write_json_mesh(*m));
  EXPECT_EQ(j.at("type"), "mesh");
  EXPECT_EQ(j.at("degree"), 3);
  EXPECT_EQ(j.at("points").size(), m->n_vertices());
  EXPECT_EQ(j.at("faces").size(), m->n_faces());
  EXPECT_EQ(j.at("intervals").size(), std::size_t(find_strips(topology_from_mesh(*m)).count));
  EXPECT_EQ(j.at("ratios").size(), 2u);
}

}  // namespace
}  // namespace nurbsub::test
