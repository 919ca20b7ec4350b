// Mesh files: bit-exact round trips through .obj, .off and .om, OpenMesh's own readers on our
// output, the tolerated input variants, atomic writing.
#include <OpenMesh/Core/IO/MeshIO.hh>
#include <cmath>
#include <limits>

#include "nurbsub/formats/knot_codec.hpp"
#include "nurbsub/formats/mesh_files.hpp"
#include "formats/mesh_text.hpp"
#include "nurbsub/mesh/sample.hpp"
#include "../mesh/support.hpp"

namespace nurbsub::test {
namespace {

struct RoundTripCase {
  int du, dv;
  bool pu, pv, rational;
};

class FileRoundTrip : public ::testing::TestWithParam<std::tuple<std::string, RoundTripCase>> {};

TEST_P(FileRoundTrip, SaveThenLoad_BitExact) {
  const auto& [ext, c] = GetParam();
  TempDir dir;
  for (unsigned seed = 0; seed < 3; ++seed) {
    const Surface s =
        random_surface(c.du, c.dv, c.du + 3 + seed, c.dv + 4, c.pu, c.pv, c.rational, 40 + seed);
    const std::string path = dir.file("surface" + ext);
    save_mesh_surface(path, s);
    EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));
    EXPECT_TRUE(same_surface(load_mesh_surface(path), s)) << path;
    // Reading and writing again changes nothing.
    write_mesh(dir.file("again" + ext), read_mesh(path));
    EXPECT_TRUE(same_surface(load_mesh_surface(dir.file("again" + ext)), s));
  }
}

std::string round_trip_name(
    const ::testing::TestParamInfo<std::tuple<std::string, RoundTripCase>>& p) {
  const std::string& ext = std::get<0>(p.param);
  const RoundTripCase& c = std::get<1>(p.param);
  return ext.substr(1) + "_degrees" + std::to_string(c.du) + std::to_string(c.dv) +
         (c.pu ? "_periodicU" : "") + (c.pv ? "_periodicV" : "") + (c.rational ? "_rational" : "");
}

INSTANTIATE_TEST_SUITE_P(
    Formats, FileRoundTrip,
    ::testing::Combine(::testing::Values(".obj", ".off", ".om", ".ply"),
                       ::testing::Values(RoundTripCase{3, 3, false, false, false},
                                         RoundTripCase{2, 2, false, false, true},
                                         RoundTripCase{3, 2, false, true, false},
                                         RoundTripCase{2, 5, true, false, true},
                                         RoundTripCase{3, 3, true, true, true},
                                         RoundTripCase{4, 1, false, false, false})),
    round_trip_name);

TEST(MeshFiles, ExtremeCoordinates_ReadBackBitExact) {
  Surface s = random_surface(1, 1, 3, 3, false, false, true, 50);
  const double values[] = {-0.0,
                           5e-324,
                           std::numeric_limits<double>::denorm_min() * 3,
                           std::numeric_limits<double>::min(),
                           std::numeric_limits<double>::max(),
                           -std::numeric_limits<double>::max(),
                           1.0 / 3.0,
                           0.1,
                           1e22,
                           123456789012345678.0,
                           -2.5e-300,
                           std::nextafter(1.0, 2.0),
                           std::nextafter(1.0, 0.0)};
  for (std::size_t k = 0; k < s.points.coords.size(); ++k)
    s.points.coords[k] = values[k % std::size(values)];
  s.u.origin = -1e-310;
  s.v.intervals[1] = 1e-300;  // beyond the boundary: no influence, still stored
  s.weights[4] = std::nextafter(1.0, 2.0);
  TempDir dir;
  for (const char* ext : {".obj", ".off", ".om", ".ply"}) {
    const std::string path = dir.file(std::string("extreme") + ext);
    save_mesh_surface(path, s);
    EXPECT_TRUE(same_surface(load_mesh_surface(path), s)) << ext;
  }
}

TEST(MeshFiles, ObjLayout_VerticesFacesThenTheKnotComment) {
  Surface s = random_surface(3, 3, 4, 4, false, false, false, 51);
  s.points.coords.assign(s.points.coords.size(), 0.5);
  TempDir dir;
  save_mesh_surface(dir.file("a.obj"), s);
  const std::string text = read_text(dir.file("a.obj"));
  EXPECT_EQ(text.substr(0, 14), "v 0.5 0.5 0.5\n");
  EXPECT_NE(text.find("\nf 1 5 6 2\n"), std::string::npos);
  const std::size_t comment = text.find("# nurbsub-knots {");
  ASSERT_NE(comment, std::string::npos);
  EXPECT_GT(comment, text.rfind("\nf "));
  EXPECT_EQ(text.back(), '\n');
  save_mesh_surface(dir.file("a.off"), s);
  const std::string off = read_text(dir.file("a.off"));
  EXPECT_EQ(off.substr(0, 11), "OFF\n16 9 0\n");
  EXPECT_GT(off.find("# nurbsub-knots {"), off.rfind("\n4 "));
}

// OpenMesh's own readers must see the same mesh in what we write.
void expect_openmesh_reads(const std::string& path, const Mesh& original, double tolerance) {
  Mesh m;
  OpenMesh::IO::Options opt;
  ASSERT_TRUE(OpenMesh::IO::read_mesh(m, path, opt)) << path;
  ASSERT_EQ(m.n_vertices(), original.n_vertices()) << path;
  ASSERT_EQ(m.n_faces(), original.n_faces()) << path;
  for (auto v : original.vertices())
    for (int c = 0; c < 3; ++c) {
      const double want = original.point(v)[c], got = m.point(m.vertex_handle(unsigned(v.idx())))[c];
      EXPECT_NEAR(got, want, tolerance * std::max(1.0, std::abs(want))) << path << " vertex " << v.idx();
    }
  for (auto f : original.faces()) EXPECT_EQ(m.valence(m.face_handle(unsigned(f.idx()))), 4u) << path;
}

TEST(MeshFiles, OpenMeshReaders_ReadOurObjOffPly) {
  const Surface s = random_surface(3, 2, 7, 5, true, false, true, 52);
  const Mesh mesh = surface_to_mesh(s);
  TempDir dir;
  for (const char* name : {"m.obj", "m.off", "m.ply"}) write_mesh(dir.file(name), mesh);
  {
    std::FILE* f = std::fopen(dir.file("ascii.ply").c_str(), "wb");
    write_mesh_ply(f, mesh, false);
    std::fclose(f);
  }
  // OpenMesh's readers go through single precision.
  expect_openmesh_reads(dir.file("m.obj"), mesh, 1e-6);
  expect_openmesh_reads(dir.file("m.off"), mesh, 1e-6);
  expect_openmesh_reads(dir.file("m.ply"), mesh, 1e-6);
  expect_openmesh_reads(dir.file("ascii.ply"), mesh, 1e-6);
  // Ours does not.
  EXPECT_TRUE(same_surface(load_mesh_surface(dir.file("ascii.ply")), s));
}

TEST(MeshFiles, PlyHeader_DoubleCoordinatesAndUcharIntFaces) {
  const Surface s = random_surface(1, 1, 3, 2, false, false, false, 53);
  const Mesh mesh = grid_to_plain_mesh(s.points, false, false);
  TempDir dir;
  write_mesh(dir.file("m.ply"), mesh);
  const std::string bytes = read_text(dir.file("m.ply"));
  const std::string header =
      "ply\nformat binary_little_endian 1.0\ncomment written by nurbsub\nelement vertex 6\n"
      "property double x\nproperty double y\nproperty double z\nelement face 2\n"
      "property list uchar int vertex_indices\nend_header\n";
  ASSERT_EQ(bytes.substr(0, header.size()), header);
  EXPECT_EQ(bytes.size(), header.size() + 6 * 24 + 2 * (1 + 16));
  const Mesh back = read_mesh(dir.file("m.ply"));
  for (auto v : mesh.vertices()) EXPECT_EQ(back.point(v), mesh.point(v));
  // With knot data, one more header comment.
  write_mesh(dir.file("k.ply"), surface_to_mesh(s));
  const std::string with_knots = read_text(dir.file("k.ply"));
  EXPECT_NE(with_knots.find("\ncomment nurbsub-knots {"), std::string::npos);
  EXPECT_LT(with_knots.find("\ncomment nurbsub-knots {"), with_knots.find("end_header"));
}

TEST(MeshFiles, PlyFromOtherWriters_FloatBigEndianExtraProperties) {
  // Big-endian float coordinates, an extra vertex property, int8 count and uint32 indices,
  // and an element of another kind before the faces.
  std::string body;
  auto put = [&](const void* p, std::size_t n) {
    const auto* b = static_cast<const unsigned char*>(p);
    for (std::size_t k = n; k-- > 0;) body += char(b[k]);  // byte-reversed: big-endian
  };
  const float xyz[4][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0.5f}, {0, 1, 0}};
  for (const auto& p : xyz) {
    for (float c : p) put(&c, 4);
    const unsigned char red = 200;
    body += char(red);
  }
  const float weight = 1.5f;
  put(&weight, 4);
  const std::int8_t count = 4;
  body += char(count);
  for (std::uint32_t i : {0u, 1u, 2u, 3u}) put(&i, 4);
  const std::string text =
      "ply\nformat binary_big_endian 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
      "property float z\nproperty uchar red\nelement extra 1\nproperty float w\nelement face 1\n"
      "property list char uint vertex_indices\nend_header\n" + body;
  TempDir dir;
  write_text(dir.file("big.ply"), text);
  const Surface s = load_mesh_surface(dir.file("big.ply"), MeshDefaults{1, 1, std::nullopt});
  EXPECT_EQ(s.points.point(1, 1)[2], 0.5);
  EXPECT_EQ(s.points.point(1, 0)[0], 1.0);
}

TEST(MeshFiles, OmFile_KeepsPersistentKnotProperties) {
  const Surface s = random_surface(3, 2, 6, 5, false, true, true, 54);
  TempDir dir;
  save_mesh_surface(dir.file("k.om"), s);
  Mesh m;
  OpenMesh::IO::Options opt;
  ASSERT_TRUE(OpenMesh::IO::read_mesh(m, dir.file("k.om"), opt));  // OpenMesh alone
  OpenMesh::EPropHandleT<double> e;
  OpenMesh::VPropHandleT<double> v, w;
  OpenMesh::MPropHandleT<int> degree;
  OpenMesh::MPropHandleT<bool> periodic;
  OpenMesh::MPropHandleT<std::vector<double>> before;
  EXPECT_TRUE(m.get_property_handle(e, kEdgeIntervalProperty));
  EXPECT_TRUE(m.get_property_handle(v, kVIntervalProperty));
  EXPECT_TRUE(m.get_property_handle(w, kWeightProperty));
  EXPECT_TRUE(m.get_property_handle(degree, kUDegreeProperty));
  EXPECT_TRUE(m.get_property_handle(periodic, kVPeriodicProperty));
  EXPECT_TRUE(m.get_property_handle(before, kUBeforeProperty));
  EXPECT_TRUE(same_surface(mesh_to_surface(m), s));
  // Through read_mesh they are persistent again, so writing keeps them.
  const Mesh r = read_mesh(dir.file("k.om"));
  ASSERT_TRUE(r.get_property_handle(e, kEdgeIntervalProperty));
  EXPECT_TRUE(r.property(e).persistent());
  ASSERT_TRUE(r.get_property_handle(degree, kUDegreeProperty));
  EXPECT_TRUE(r.mproperty(degree).persistent());
  ASSERT_TRUE(r.get_property_handle(periodic, kVPeriodicProperty));
  EXPECT_TRUE(r.mproperty(periodic).persistent());
  EXPECT_TRUE(r.property(periodic));
  ASSERT_TRUE(r.get_property_handle(before, kUBeforeProperty));
  EXPECT_TRUE(r.mproperty(before).persistent());
}

TEST(MeshFiles, FormatConversion_ObjToOmToOff) {
  const Surface s = random_surface(2, 3, 6, 6, true, false, true, 55);
  TempDir dir;
  save_mesh_surface(dir.file("a.obj"), s);
  write_mesh(dir.file("b.om"), read_mesh(dir.file("a.obj")));
  write_mesh(dir.file("c.off"), read_mesh(dir.file("b.om")));
  EXPECT_TRUE(same_surface(load_mesh_surface(dir.file("c.off")), s));
}

TEST(MeshFiles, CrlfAndBom_Accepted) {
  const Surface s = random_surface(3, 3, 5, 4, false, false, true, 56);
  TempDir dir;
  for (const char* ext : {".obj", ".off"}) {
    save_mesh_surface(dir.file(std::string("lf") + ext), s);
    std::string text = read_text(dir.file(std::string("lf") + ext)), crlf = "\xEF\xBB\xBF";
    for (char ch : text) {
      if (ch == '\n') crlf += '\r';
      crlf += ch;
    }
    write_text(dir.file(std::string("crlf") + ext), crlf);
    EXPECT_TRUE(same_surface(load_mesh_surface(dir.file(std::string("crlf") + ext)), s)) << ext;
  }
}

TEST(MeshFiles, ObjVariants_TexturesNormalsSlashesRelativeIndicesGroups) {
  TempDir dir;
  const std::string path = dir.file("variants.obj");
  write_text(path,
             "# a 3 x 3 grid written by some other tool\n"
             "mtllib grid.mtl\n"
             "o grid\n"
             "v 0 0 0\nv 0 1 0\nv 0 2 0\n"
             "v 1 0 0.5  # trailing comment\n"
             "v 1 1 0.5\nv 1 2 0.5\n"
             "vt 0 0\nvt 1 1\nvn 0 0 1\n"
             "v 2 0 0 1.0\nv 2 1 0\nv\t2  2   0\n"
             "\n"
             "g patch\nusemtl red\ns off\n"
             "f 1/1/1 4/2/1 5/1/1 2/2/1\n"
             "f 2//1 5//1 6//1 3//1\n"
             "f -6/1 -3/2 -2/1 -5/2\n"
             "f 5 8 9 6\n"
             "l 1 2\n");
  const Surface s = load_mesh_surface(path, MeshDefaults{2, 2, std::nullopt});
  EXPECT_EQ(s.points.nu, 3);
  EXPECT_EQ(s.points.nv, 3);
  EXPECT_EQ(s.points.point(1, 0)[2], 0.5);
  EXPECT_EQ(s.points.point(2, 2)[1], 2.0);
  EXPECT_EQ(s.u.degree, 2);
}

TEST(MeshFiles, OffVariants_CommentsBeforeCountsCountsOnHeaderNoHeaderColours) {
  const std::string body =
      "0 0 0\n0 1 0\n1 0 0\n1 1 0\n2 0 0\n2 1 0\n"
      "4 0 2 3 1\n4 2 4 5 3 255 0 0\n";
  TempDir dir;
  const std::string variants[] = {
      "OFF\n# a comment before the counts\n\n6 2 0\n" + body,
      "OFF 6 2 0\n" + body,
      "6 2 0\n" + body,
      "COFF\n6 2\n" + body + "\n# trailing comment\n",
  };
  int k = 0;
  for (const std::string& text : variants) {
    const std::string path = dir.file("v" + std::to_string(k++) + ".off");
    write_text(path, text);
    const Mesh m = read_mesh(path);
    EXPECT_EQ(m.n_vertices(), 6u) << text;
    EXPECT_EQ(m.n_faces(), 2u) << text;
    const Surface s = load_mesh_surface(path, MeshDefaults{2, 1, std::nullopt});
    EXPECT_EQ(s.points.nu, 3);
    EXPECT_EQ(s.points.nv, 2);
  }
}

TEST(MeshFiles, WriteFailures_LeaveNothingBehind) {
  TempDir dir;
  const Mesh mesh = surface_to_mesh(random_surface(3, 3, 4, 4, false, false, false, 57));
  EXPECT_THROW(write_mesh(dir.file("missing/dir/a.obj"), mesh), IoError);
  // Inconsistent knot data: nothing is written, no temporary file remains.
  Mesh bad = mesh;
  OpenMesh::EPropHandleT<double> e;
  bad.get_property_handle(e, kEdgeIntervalProperty);
  bad.property(e, bad.edge_handle(bad.find_halfedge(bad.vertex_handle(5), bad.vertex_handle(9)))) = 7.0;
  for (const char* name : {"bad.obj", "bad.off"}) {
    EXPECT_THROW(write_mesh(dir.file(name), bad), InputError);
    EXPECT_FALSE(std::filesystem::exists(dir.file(name)));
    EXPECT_FALSE(std::filesystem::exists(dir.file(std::string(name) + ".tmp")));
  }
  // An existing file is replaced only by a complete one.
  write_mesh(dir.file("keep.obj"), mesh);
  const std::string before = read_text(dir.file("keep.obj"));
  EXPECT_THROW(write_mesh(dir.file("keep.obj"), bad), InputError);
  EXPECT_EQ(read_text(dir.file("keep.obj")), before);
}

TEST(MeshFiles, UnknownExtensionAndMissingFile) {
  EXPECT_THROW(mesh_format("a.stl"), UsageError);
  EXPECT_THROW(mesh_format("noextension"), UsageError);
  EXPECT_THROW(mesh_format("dir.v2/noextension"), UsageError);
  EXPECT_EQ(mesh_format("A.OBJ"), MeshFormat::obj);
  EXPECT_EQ(mesh_format("x.Off"), MeshFormat::off);
  EXPECT_THROW(read_mesh("/nonexistent/file.obj"), IoError);
  EXPECT_THROW(read_mesh("/nonexistent/file.om"), IoError);
}

TEST(MeshFiles, PlainGridWithoutKnots_WritesNoComment) {
  Grid g(4, 3, 3);
  for (std::size_t k = 0; k < g.coords.size(); ++k) g.coords[k] = double(k) * 0.25;
  TempDir dir;
  write_mesh(dir.file("p.obj"), grid_to_plain_mesh(g, false, false));
  EXPECT_EQ(read_text(dir.file("p.obj")).find('#'), std::string::npos);
  const Surface s = load_mesh_surface(dir.file("p.obj"), MeshDefaults{2, 2, std::nullopt});
  EXPECT_EQ(s.points.coords, g.coords);
}

TEST(KnotCodec, GridComment_RoundTripsThroughAPlainMesh) {
  const Surface s = random_surface(2, 3, 6, 5, false, true, true, 26);
  const Mesh m = surface_to_mesh(s);
  const std::optional<std::string> text = encode_knot_comment(m);
  ASSERT_TRUE(text);
  EXPECT_EQ(text->find('\n'), std::string::npos);
  EXPECT_EQ(text->find(' '), std::string::npos);
  Mesh plain = grid_to_plain_mesh(s.points, false, true);
  EXPECT_EQ(knot_kind(plain), KnotKind::none);
  EXPECT_FALSE(encode_knot_comment(plain));
  EXPECT_TRUE(same_surface(grid_comment_surface(plain, *text), s));
  EXPECT_FALSE(has_knot_data(plain));  // grid_comment_surface sets nothing
  decode_knot_comment(plain, *text);
  EXPECT_EQ(knot_kind(plain), KnotKind::grid);
  EXPECT_TRUE(same_surface(mesh_to_surface(plain), s));
  EXPECT_EQ(stored_orientation(plain), (GridOrientation{0, 5}));
  EXPECT_EQ(encode_knot_comment(plain), text);
}

TEST(KnotCodec, GridComment_TheGridRecoveredOnceIsPassedOn) {
  const Surface s = random_surface(3, 2, 6, 5, true, false, true, 28);
  const std::string text = *encode_knot_comment(surface_to_mesh(s));
  Mesh plain = grid_to_plain_mesh(s.points, true, false);
  GridTopology g;
  decode_knot_comment(plain, text, LinkCheck::full, &g);
  const GridTopology again = recover_grid(plain, stored_orientation(plain));
  EXPECT_EQ(g.nu, again.nu);
  EXPECT_EQ(g.nv, again.nv);
  for (Index i = 0; i < g.nu; ++i)
    for (Index j = 0; j < g.nv; ++j) EXPECT_EQ(g.node(i, j), again.node(i, j));
  EXPECT_EQ(encode_knot_comment(plain, &g), text);
  // The writers take it too, and write what they write without it.
  TempDir dir;
  for (const MeshFormat f : {MeshFormat::obj, MeshFormat::off, MeshFormat::ply}) {
    std::string bytes[2];
    for (int k = 0; k < 2; ++k) {
      const std::string path = dir.file("w" + std::to_string(k));
      std::FILE* out = std::fopen(path.c_str(), "wb");
      ASSERT_TRUE(out);
      write_mesh(out, f, plain, k ? &g : nullptr);
      std::fclose(out);
      bytes[k] = read_text(path);
    }
    EXPECT_EQ(bytes[0], bytes[1]);
    EXPECT_NE(bytes[0].find("nurbsub-knots"), std::string::npos);
  }
}

TEST(KnotCodec, GridComment_DirectionsReadAsTheJsonModelReadsThem) {
  const Surface s = random_surface(3, 3, 5, 4, false, false, false, 27);
  const std::string text = *encode_knot_comment(surface_to_mesh(s));
  Mesh plain = grid_to_plain_mesh(s.points, false, false);
  auto error = [&](const std::string& from, const std::string& to) {
    std::string t = text;
    const std::size_t at = t.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    t.replace(at, from.size(), to);
    try {
      decode_knot_comment(plain, t);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(error("\"degree\":3", "\"degree\":2.5"), "knot comment: u.degree: expected an integer, got 2.5");
  EXPECT_EQ(error("\"periodic\":false", "\"periodic\":0"),
            "knot comment: u.periodic: expected true or false, got the number 0");
  EXPECT_EQ(error("\"intervals\":[", "\"intervals\":[-1,"),
            "knot comment: u.intervals[0]: interval -1 is negative");
  EXPECT_EQ(error("\"version\":1", "\"version\":2"), "knot comment: version: 2 is not a version this reader knows (1)");
}

}  // namespace
}  // namespace nurbsub::test
