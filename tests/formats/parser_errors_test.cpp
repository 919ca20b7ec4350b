// Malformed mesh files: every error names the file and the line (OBJ, OFF) or the element (.om).
#include <chrono>
#include <nlohmann/json.hpp>

#include "nurbsub/formats/mesh_files.hpp"
#include "../mesh/support.hpp"

namespace nurbsub::test {
namespace {

// OBJ lines for vertices (0-based indices written 1-based), one face a line.
std::string obj_faces(const std::vector<std::vector<int>>& faces) {
  std::ostringstream s;
  for (const auto& f : faces) {
    s << 'f';
    for (int v : f) s << ' ' << v + 1;
    s << '\n';
  }
  return s.str();
}

// An OBJ file: the nu * nv vertices of a grid on lines 1..nu*nv, then the faces.
std::string obj_text(int nu, int nv, const std::vector<std::vector<int>>& faces) {
  std::ostringstream s;
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) s << "v " << i << ' ' << j << ' ' << (i * j) % 3 << '\n';
  return s.str() + obj_faces(faces);
}

class ParserErrors : public ::testing::Test {
 protected:
  // Writes `text` to `name` and returns the message of loading it as a surface.
  std::string load_error(const std::string& name, const std::string& text,
                         const MeshDefaults& defaults = {}) {
    path_ = dir_.file(name);
    write_text(path_, text);
    return input_error([&] { load_mesh_surface(path_, defaults); });
  }
  // "path:line: "
  std::string at(int line) const { return path_ + ":" + std::to_string(line) + ": "; }

  TempDir dir_;
  std::string path_;
};

#define EXPECT_STARTS(text, prefix)                                          \
  EXPECT_EQ(std::string(text).substr(0, std::string(prefix).size()), prefix) \
      << "message: " << (text)

TEST_F(ParserErrors, Obj_NonNumericToken) {
  const std::string msg = load_error("a.obj", "v 0 0 0\nv 1 abc 3\n");
  EXPECT_STARTS(msg, at(2));
  EXPECT_CONTAINS(msg, "'abc' is not a number");
}

TEST_F(ParserErrors, Obj_NaNCoordinate) {
  const std::string msg = load_error("a.obj", "v 0 0 0\n# comment\nv nan 0 0\n");
  EXPECT_STARTS(msg, at(3));
  EXPECT_CONTAINS(msg, "coordinate 'nan' is not finite");
}

TEST_F(ParserErrors, Off_InfiniteCoordinate) {
  const std::string msg = load_error("a.off", "OFF\n3 1 0\n0 0 0\n1 -inf 0\n0 1 0\n3 0 1 2\n");
  EXPECT_STARTS(msg, at(4));
  EXPECT_CONTAINS(msg, "not finite");
}

TEST_F(ParserErrors, Obj_HugeNumberOutOfRange) {
  const std::string msg = load_error("a.obj", "v 0 0 1e999\n");
  EXPECT_STARTS(msg, at(1));
  EXPECT_CONTAINS(msg, "out of range");
}

TEST_F(ParserErrors, Obj_TooFewCoordinates) {
  const std::string msg = load_error("a.obj", "v 0 0 0\nv 1 2\n");
  EXPECT_STARTS(msg, at(2));
  EXPECT_CONTAINS(msg, "a vertex needs 3 coordinates, this one has 2");
}

TEST_F(ParserErrors, Obj_IndexOutOfRange) {
  std::string text = obj_text(2, 2, {{0, 2, 3, 1}});
  text += "f 1 2 3 99\n";
  const std::string msg = load_error("a.obj", text);
  EXPECT_STARTS(msg, at(6));
  EXPECT_CONTAINS(msg, "vertex index 99 is out of range: the file has 4 vertices");
}

TEST_F(ParserErrors, Obj_IndexZeroAndRelativeBeforeTheFirst) {
  const std::string zero = load_error("a.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nf 0 1 2\n");
  EXPECT_STARTS(zero, at(4));
  EXPECT_CONTAINS(zero, "vertex index 0: OBJ indices start at 1");
  const std::string msg = load_error("b.obj", "v 0 0 0\nv 1 0 0\nf -1 -2 -3\nv 1 1 0\n");
  EXPECT_STARTS(msg, at(3));
  EXPECT_CONTAINS(msg, "relative vertex index -3 points before the first vertex");
}

TEST_F(ParserErrors, Obj_FaceWithTwoVertices) {
  const std::string msg = load_error("a.obj", "v 0 0 0\nv 1 0 0\n\nf 1 2\n");
  EXPECT_STARTS(msg, at(4));
  EXPECT_CONTAINS(msg, "a face needs at least 3 vertices, this one has 2");
}

TEST_F(ParserErrors, Obj_BadIndexToken) {
  const std::string msg = load_error("a.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nf 1 2/x 3\n");
  EXPECT_STARTS(msg, at(4));
  EXPECT_CONTAINS(msg, "'2/x' is not a vertex index");
}

TEST_F(ParserErrors, Obj_FreeFormGeometry) {
  const std::string msg = load_error("a.obj", "# free-form\ncstype bspline\ndeg 3 3\n");
  EXPECT_STARTS(msg, at(2));
  EXPECT_CONTAINS(msg, "free-form geometry");
}

// Vertex lines long enough that the declared counts are plausible for the file's size.
const std::string kLongVertex = "0.0000000001 0.0000000001 0.0000000001\n";

TEST_F(ParserErrors, Off_TruncatedVertices) {
  std::string text = "OFF\n9 1 0\n";
  for (int v = 0; v < 5; ++v) text += kLongVertex;
  const std::string msg = load_error("a.off", text);
  EXPECT_STARTS(msg, at(7));
  EXPECT_CONTAINS(msg, "the file ends after 5 of the 9 vertices");
}

TEST_F(ParserErrors, Off_TruncatedFaces) {
  std::string text = "OFF\n4 3 0\n";
  for (int v = 0; v < 4; ++v) text += kLongVertex;
  const std::string msg = load_error("a.off", text + "4 0 1 3 2\n");
  EXPECT_STARTS(msg, at(7));
  EXPECT_CONTAINS(msg, "the file ends after 1 of the 3 faces");
}

TEST_F(ParserErrors, Off_WrongCounts_DataAfterTheLastFace) {
  const std::string msg =
      load_error("a.off", "OFF\n6 1 0\n0 0 0\n0 1 0\n1 0 0\n1 1 0\n2 0 0\n2 1 0\n4 0 2 3 1\n4 2 4 5 3\n");
  EXPECT_STARTS(msg, at(10));
  EXPECT_CONTAINS(msg, "unexpected data after the last of the 1 faces");
}

TEST_F(ParserErrors, Off_FaceIndexCountShort) {
  const std::string msg = load_error("a.off", "OFF\n4 1 0\n0 0 0\n1 0 0\n0 1 0\n1 1 0\n4 0 1 3\n");
  EXPECT_STARTS(msg, at(7));
  EXPECT_CONTAINS(msg, "the face has 3 of the 4 vertex indices it declares");
}

TEST_F(ParserErrors, Off_AbsurdCounts_RefusedBeforeAllocating) {
  const auto start = std::chrono::steady_clock::now();
  const std::string msg = load_error("a.off", "OFF\n1000000000000 1000000000000 0\n0 0 0\n");
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_STARTS(msg, at(2));
  EXPECT_CONTAINS(msg, "declares 1000000000000 vertices");
  EXPECT_LT(seconds, 0.5);
  const std::string overflow = load_error("b.off", "OFF\n18446744073709551615 1 0\n");
  EXPECT_STARTS(overflow, at(2));
}

TEST_F(ParserErrors, Off_IndexOutOfRange) {
  const std::string msg = load_error("a.off", "OFF\n4 1 0\n0 0 0\n1 0 0\n0 1 0\n1 1 0\n4 0 1 4 2\n");
  EXPECT_STARTS(msg, at(7));
  EXPECT_CONTAINS(msg, "vertex index 4 is out of range: the file has 4 vertices");
}

TEST_F(ParserErrors, Off_BadHeaderCountsAndVariants) {
  const std::string header = load_error("a.off", "\n\nOFX\n4 1 0\n");
  EXPECT_STARTS(header, at(3));
  EXPECT_CONTAINS(header, "not an OFF file");
  const std::string counts = load_error("b.off", "OFF\n# c\n4 two 0\n");
  EXPECT_STARTS(counts, at(3));
  EXPECT_CONTAINS(counts, "bad counts line");
  EXPECT_CONTAINS(load_error("c.off", "4OFF\n1 0 0\n0 0 0 0\n"), "unsupported OFF variant");
  EXPECT_CONTAINS(load_error("d.off", ""), "empty file");
  EXPECT_CONTAINS(load_error("e.off", "OFF\n3 1 0 7\n"), "bad counts line");
}

TEST_F(ParserErrors, Grid_Triangle_NamesTheFaceLine) {
  auto faces = grid_faces(3, 3, false, false);
  faces.push_back({2, 5, 9});
  std::string text = obj_text(3, 3, faces);
  text.insert(text.find("f "), "v 0 3 0\n");  // vertex 9, line 10; faces from line 11
  const std::string msg = load_error("a.obj", text);
  EXPECT_STARTS(msg, at(15));
  EXPECT_CONTAINS(msg, "face 4 has 3 vertices");
}

TEST_F(ParserErrors, Grid_Pentagon_NamesTheFaceLine) {
  const std::string msg = load_error(
      "a.off", "OFF\n7 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n2 0 0\n2 1 0\n1.5 2 0\n4 0 1 2 3\n5 1 4 5 6 2\n");
  EXPECT_STARTS(msg, at(11));
  EXPECT_CONTAINS(msg, "face 1 has 5 vertices");
}

TEST_F(ParserErrors, Grid_ExtraordinaryVertex_NamesTheVertexLine) {
  std::vector<std::vector<int>> faces;
  for (int k = 0; k < 5; ++k) faces.push_back({0, 1 + 2 * k, 2 + 2 * k, 1 + (2 * k + 2) % 10});
  std::ostringstream vertices;
  vertices << "# five quads around the first vertex\n";
  for (int v = 0; v < 11; ++v) vertices << "v " << v << " 0 0\n";
  const std::string text = vertices.str() + obj_faces(faces);
  const std::string msg = load_error("a.obj", text);
  EXPECT_STARTS(msg, at(2));
  EXPECT_CONTAINS(msg, "vertex 0 is extraordinary");
}

TEST_F(ParserErrors, Grid_TwoComponents_NamesAVertexLine) {
  auto faces = grid_faces(3, 3, false, false);
  faces.push_back({9, 10, 11, 12});
  const std::string text =
      obj_text(3, 3, {}) + "v 5 0 0\nv 5 1 0\nv 5 2 0\nv 5 3 0\n" + obj_faces(faces);
  const std::string msg = load_error("a.obj", text);
  EXPECT_STARTS(msg, at(10));
  EXPECT_CONTAINS(msg, "2 connected components");
}

TEST_F(ParserErrors, Grid_Hole_NamesAVertexLine) {
  auto faces = grid_faces(4, 4, false, false);
  faces.erase(faces.begin() + 4);
  const std::string msg = load_error("a.obj", obj_text(4, 4, faces));
  EXPECT_STARTS(msg, at(6));
  EXPECT_CONTAINS(msg, "hole");
}

TEST_F(ParserErrors, Grid_NonManifoldVertex_NamesTheVertexLine) {
  const std::string msg = load_error(
      "a.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv -1 1 0\nv -1 2 0\nv 0 2 0\nf 1 2 3 4\nf 4 5 6 7\n");
  EXPECT_STARTS(msg, at(4));
  EXPECT_CONTAINS(msg, "vertex 3 is non-manifold");
}

TEST_F(ParserErrors, Obj_DuplicateFace) {
  auto faces = grid_faces(3, 3, false, false);
  faces.push_back({7, 8, 5, 4});  // face (1, 1) again, from another corner
  const std::string msg = load_error("a.obj", obj_text(3, 3, faces));
  EXPECT_STARTS(msg, at(14));
  EXPECT_CONTAINS(msg, "face 4 duplicates face 3 (line 13)");
  faces.back() = {5, 8, 7, 4};  // reversed: OpenMesh would accept it
  const std::string reversed = load_error("b.obj", obj_text(3, 3, faces));
  EXPECT_STARTS(reversed, at(14));
  EXPECT_CONTAINS(reversed, "duplicates face 3");
}

TEST_F(ParserErrors, Obj_NonManifoldEdge) {
  const std::string msg = load_error(
      "a.obj", obj_text(2, 4, {{0, 4, 5, 1}, {4, 0, 3, 7}, {0, 4, 6, 2}}));
  EXPECT_STARTS(msg, at(11));
  EXPECT_CONTAINS(msg, "face 2: the edge between vertices 0 and 4 has 3 faces (non-manifold edge): "
                       "faces 0 (line 9), 1 (line 10) and 2");
}

TEST_F(ParserErrors, Obj_NonManifoldEdge_TwoFacesTheSameWayFirst) {
  // A fan of three faces on edge 0-4 whose first two run the same way along it (as in
  // OpenSubdiv's catmark_fan): the edge is the fault, not their orientation.
  const std::string msg = load_error(
      "a.obj", obj_text(2, 4, {{0, 4, 5, 1}, {0, 4, 6, 2}, {4, 0, 3, 7}}));
  EXPECT_STARTS(msg, at(11));
  EXPECT_CONTAINS(msg, "the edge between vertices 0 and 4 has 3 faces (non-manifold edge)");
  EXPECT_EQ(msg.find("orientation"), std::string::npos) << msg;
}

TEST_F(ParserErrors, Obj_OrientationsDisagree) {
  const std::string msg = load_error("a.obj", obj_text(3, 2, {{0, 2, 3, 1}, {2, 3, 5, 4}}));
  EXPECT_STARTS(msg, at(8));
  EXPECT_CONTAINS(msg, "the same way as face 0 (line 7): their orientations disagree");
}

TEST_F(ParserErrors, Obj_FaceRepeatsAVertex) {
  const std::string msg = load_error("a.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nf 1 2 2 3\n");
  EXPECT_STARTS(msg, at(4));
  EXPECT_CONTAINS(msg, "uses vertex 1 twice");
}

TEST_F(ParserErrors, KnotComment_MalformedJson) {
  std::string text = obj_text(4, 4, grid_faces(4, 4, false, false));
  text += "# nurbsub-knots {\"version\":1,\"points\":[4,4]\n";
  const std::string msg = load_error("a.obj", text);
  EXPECT_STARTS(msg, at(26));
  EXPECT_CONTAINS(msg, "knot comment: not valid JSON");
}

TEST_F(ParserErrors, KnotComment_DoesNotFitTheMesh) {
  Surface s = random_surface(3, 3, 4, 4, false, false, false, 60);
  save_mesh_surface(dir_.file("good.obj"), s);
  std::string text = read_text(dir_.file("good.obj"));
  const std::size_t at_comment = text.find("# nurbsub-knots ") + 16;
  nlohmann::json j = nlohmann::json::parse(text.substr(at_comment));
  const int comment_line = 16 + 9 + 1;
  j["u"]["intervals"].erase(0);
  std::string shorter = text.substr(0, at_comment) + j.dump() + "\n";
  const std::string msg = load_error("a.obj", shorter);
  EXPECT_STARTS(msg, at(comment_line));
  EXPECT_CONTAINS(msg, "6 u intervals, degree 3 open with 4 points needs 7");
  j = nlohmann::json::parse(text.substr(at_comment));
  j["corner"] = {5, 6};
  const std::string corner = load_error("b.obj", text.substr(0, at_comment) + j.dump() + "\n");
  EXPECT_STARTS(corner, at(comment_line));
  EXPECT_CONTAINS(corner, "not a corner");
  j = nlohmann::json::parse(text.substr(at_comment));
  j["u"]["degree"] = 0;
  EXPECT_CONTAINS(load_error("c.obj", text.substr(0, at_comment) + j.dump() + "\n"),
                  "knot comment: u.degree: 0 is outside 1..");
}

TEST_F(ParserErrors, KnotComment_Twice) {
  Surface s = random_surface(3, 3, 4, 4, false, false, false, 61);
  save_mesh_surface(dir_.file("good.off"), s);
  std::string text = read_text(dir_.file("good.off"));
  const std::string comment = text.substr(text.find("# nurbsub-knots"));
  const std::string msg = load_error("a.off", text + "\n" + comment);
  EXPECT_STARTS(msg, at(2 + 16 + 9 + 2 + 1));
  EXPECT_CONTAINS(msg, "a second knot comment (the first is on line 28)");
}

TEST_F(ParserErrors, Om_InconsistentStrip_NamesTheFileAndFace) {
  Mesh m = surface_to_mesh(random_surface(3, 3, 6, 5, false, false, false, 62));
  OpenMesh::EPropHandleT<double> e;
  m.get_property_handle(e, kEdgeIntervalProperty);
  auto eh = m.edge_handle(m.find_halfedge(m.vertex_handle(13), m.vertex_handle(18)));
  m.property(e, eh) += 0.5;
  path_ = dir_.file("strip.om");
  write_mesh(path_, m);
  const std::string msg = input_error([&] { load_mesh_surface(path_); });
  EXPECT_STARTS(msg, path_ + ": face 10: ");
  EXPECT_CONTAINS(msg, "different knot intervals");
}

TEST_F(ParserErrors, Ply_HeaderTruncationAndCounts) {
  const std::string head =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty double x\nproperty double y\n"
      "property double z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
  const std::string missing = load_error("a.ply", head + "0.000000001 0 0\n1.000000001 0 0\n");
  EXPECT_STARTS(missing, at(11));
  EXPECT_CONTAINS(missing, "the file ends after 2 of the 3 'vertex' entries");
  const std::string nan = load_error("b.ply", head + "0 0 0\n1 nan 0\n0 1 0\n3 0 1 2\n");
  EXPECT_STARTS(nan, at(11));
  EXPECT_CONTAINS(nan, "not finite");
  const std::string range = load_error("c.ply", head + "0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n");
  EXPECT_STARTS(range, at(13));
  EXPECT_CONTAINS(range, "vertex index 3 is out of range");
  const std::string huge = load_error(
      "d.ply", "ply\nformat binary_little_endian 1.0\nelement vertex 1000000000000\n"
               "property double x\nproperty double y\nproperty double z\nend_header\n");
  EXPECT_STARTS(huge, at(3));
  EXPECT_CONTAINS(huge, "declares 1000000000000 entries");
  // Binary: fixed-size entries are covered by the size check; a list can still run short.
  const std::string short_binary = load_error(
      "e.ply", "ply\nformat binary_little_endian 1.0\nelement vertex 2\nproperty double x\n"
               "property double y\nproperty double z\nend_header\n" + std::string(30, '\0'));
  EXPECT_STARTS(short_binary, at(3));
  std::string body(3 * 24, '\0');
  body += '\x04';
  body += std::string(8, '\0');
  const std::string binary = load_error(
      "f.ply", "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty double x\n"
               "property double y\nproperty double z\nelement face 1\n"
               "property list uchar int vertex_indices\nend_header\n" + body);
  EXPECT_EQ(binary, path_ + ": the file ends inside face 0 of 1");
  EXPECT_CONTAINS(load_error("n.ply", "ply\nformat ascii 1.0\nelement vertex 0\n"), "no end_header");
  EXPECT_CONTAINS(load_error("g.ply", "PLY\n"), "not a PLY file");
  EXPECT_CONTAINS(load_error("h.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty double x\nend_header\n0\n"),
                  "lacks one of the properties x, y, z");
}

TEST_F(ParserErrors, Om_NotAnOmFile) {
  path_ = dir_.file("junk.om");
  write_text(path_, "this is not an OpenMesh file\n");
  EXPECT_CONTAINS(input_error([&] { read_mesh(path_); }), path_ + ": not a .om file");
}

}  // namespace
}  // namespace nurbsub::test
