// Our .om reader and writer against OpenMesh's own: the writer must give OpenMesh's bytes, the
// reader OpenMesh's mesh; damaged files must give input errors, never crashes or hangs.
// OpenMesh's colour properties default-construct Vec3uc without initializing it, which GCC
// reports where it inlines their push_back (here, by requesting colours).
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <OpenMesh/Core/IO/MeshIO.hh>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <cstring>
#include <memory>
#include <nlohmann/json.hpp>
#include <set>
#include <random>
#include <sstream>

#include "nurbsub/formats/atomic_file.hpp"
#include "nurbsub/formats/knot_codec.hpp"
#include "nurbsub/formats/mesh_files.hpp"
#include "../mesh/support.hpp"

namespace nurbsub::test {
namespace {

using VH = Mesh::VertexHandle;
using FH = Mesh::FaceHandle;
using HH = Mesh::HalfedgeHandle;

// What OpenMesh's writer makes of a mesh (default options, as ours claims to match).
template <class M>
std::string openmesh_bytes(const M& m, OpenMesh::IO::Options opt = OpenMesh::IO::Options::Default) {
  std::ostringstream os(std::ios::out | std::ios::binary);
  omlog().disable();
  const bool ok = OpenMesh::IO::write_mesh(m, os, ".om", opt);
  omlog().enable();
  EXPECT_TRUE(ok);
  return std::move(os).str();
}

std::string our_bytes(const Mesh& m) {
  std::FILE* f = std::tmpfile();
  write_mesh_om(f, m);
  std::string bytes(std::size_t(std::ftell(f)), '\0');
  std::rewind(f);
  EXPECT_EQ(std::fread(bytes.data(), 1, bytes.size(), f), bytes.size());
  std::fclose(f);
  return bytes;
}

Mesh openmesh_read(const std::string& path) {
  Mesh m;
  OpenMesh::IO::Options opt;
  EXPECT_TRUE(OpenMesh::IO::read_mesh(m, path, opt)) << path;
  return m;
}

template <class Prop, class Handle>
::testing::AssertionResult same_property(const Mesh& a, const Mesh& b, const char* name,
                                         std::size_t n) {
  Prop pa, pb;
  const bool ha = a.get_property_handle(pa, name), hb = b.get_property_handle(pb, name);
  if (ha != hb) return ::testing::AssertionFailure() << "property " << name << " on one side only";
  if (!ha) return ::testing::AssertionSuccess();
  for (std::size_t k = 0; k < n; ++k) {
    const auto& x = a.property(pa, Handle(int(k)));
    const auto& y = b.property(pb, Handle(int(k)));
    if (std::memcmp(&x, &y, sizeof x) != 0)
      return ::testing::AssertionFailure() << "property " << name << " differs at " << k;
  }
  return ::testing::AssertionSuccess();
}

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  // (memcmp must not see the null data() of an empty vector)
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0);
}
bool same_header(const DirectionHeader& a, const DirectionHeader& b) {
  return a.degree == b.degree && a.periodic == b.periodic &&
         std::memcmp(&a.origin, &b.origin, sizeof(double)) == 0 && same_bits(a.before, b.before) &&
         same_bits(a.after, b.after);
}
bool same_header(const GridKnotHeader& a, const GridKnotHeader& b) {
  return a.nu == b.nu && a.nv == b.nv && a.corner == b.corner && same_header(a.u, b.u) &&
         same_header(a.v, b.v);
}

// Element for element: counts, every link, points bit for bit, the nurbsub properties.
::testing::AssertionResult same_mesh(const Mesh& a, const Mesh& b) {
  if (a.n_vertices() != b.n_vertices() || a.n_edges() != b.n_edges() ||
      a.n_faces() != b.n_faces())
    return ::testing::AssertionFailure() << "counts differ";
  for (std::size_t k = 0; k < a.n_halfedges(); ++k) {
    const HH h{int(k)};
    if (a.next_halfedge_handle(h) != b.next_halfedge_handle(h) ||
        a.prev_halfedge_handle(h) != b.prev_halfedge_handle(h) ||
        a.to_vertex_handle(h) != b.to_vertex_handle(h) || a.face_handle(h) != b.face_handle(h))
      return ::testing::AssertionFailure() << "halfedge " << k << " differs";
  }
  for (std::size_t k = 0; k < a.n_vertices(); ++k) {
    const VH v{int(k)};
    if (a.halfedge_handle(v) != b.halfedge_handle(v))
      return ::testing::AssertionFailure() << "vertex " << k << "'s halfedge differs";
    if (std::memcmp(&a.point(v), &b.point(v), sizeof(Mesh::Point)) != 0)
      return ::testing::AssertionFailure() << "vertex " << k << "'s point differs";
  }
  for (std::size_t k = 0; k < a.n_faces(); ++k)
    if (a.halfedge_handle(FH(int(k))) != b.halfedge_handle(FH(int(k))))
      return ::testing::AssertionFailure() << "face " << k << "'s halfedge differs";
  using EP = OpenMesh::EPropHandleT<double>;
  using VP = OpenMesh::VPropHandleT<double>;
  for (auto r : {same_property<EP, Mesh::EdgeHandle>(a, b, kEdgeIntervalProperty, a.n_edges()),
                 same_property<VP, VH>(a, b, kUIntervalProperty, a.n_vertices()),
                 same_property<VP, VH>(a, b, kVIntervalProperty, a.n_vertices()),
                 same_property<VP, VH>(a, b, kWeightProperty, a.n_vertices())})
    if (!r) return r;
  const std::optional<GridKnotHeader> ka = grid_knot_header(a), kb = grid_knot_header(b);
  if (ka.has_value() != kb.has_value())
    return ::testing::AssertionFailure() << "knot data on one side only";
  if (ka && !same_header(*ka, *kb)) return ::testing::AssertionFailure() << "knot data differ";
  return ::testing::AssertionSuccess();
}

// Surfaces of every kind, and sizes on both sides of the 8/16/32-bit index thresholds
// (OpenMesh picks the size from 4 * edges: up to 256, up to 65536, beyond).
std::vector<std::unique_ptr<Mesh>> sample_meshes() {
  std::vector<std::unique_ptr<Mesh>> out;
  const struct {
    int du, dv;
    Index nu, nv;
    bool pu, pv, rational;
  } cases[] = {{3, 3, 4, 4, false, false, false},  {2, 3, 5, 6, false, false, true},
               {3, 2, 6, 5, true, false, false},   {2, 2, 6, 6, true, true, false},
               {3, 3, 6, 7, false, false, false},  {1, 4, 9, 9, false, false, false},
               {3, 3, 90, 91, false, false, false}, {3, 3, 92, 92, false, false, true},
               {2, 3, 130, 129, false, true, false}};
  unsigned seed = 300;
  for (const auto& c : cases)
    out.push_back(std::make_unique<Mesh>(surface_to_mesh(
        random_surface(c.du, c.dv, c.nu, c.nv, c.pu, c.pv, c.rational, seed++))));
  return out;
}

TEST(OmWriter, SameBytesAsOpenMesh) {
  std::set<std::size_t> sizes;
  for (const auto& m : sample_meshes()) {
    const std::string ours = our_bytes(*m), theirs = openmesh_bytes(*m);
    EXPECT_EQ(ours.size(), theirs.size()) << m->n_edges() << " edges";
    EXPECT_TRUE(ours == theirs) << m->n_edges() << " edges";
    sizes.insert(4 * m->n_edges() <= 256 ? 1 : 4 * m->n_edges() <= 65536 ? 2 : 4);
  }
  EXPECT_EQ(sizes.size(), 3u) << "the cases must cover 8-, 16- and 32-bit indices";
}

TEST(OmWriter, SameBytesAsOpenMesh_ForeignAndHiddenProperties) {
  Mesh m = surface_to_mesh(random_surface(3, 3, 5, 5, false, false, false, 311));
  OpenMesh::FPropHandleT<int> kept;
  m.add_property(kept, "user:label");
  m.property(kept).set_persistent(true);
  for (auto f : m.faces()) m.property(kept, f) = f.idx() * 7 - 3;
  OpenMesh::HPropHandleT<float> hidden;  // not persistent: not written
  m.add_property(hidden, "user:scratch");
  OpenMesh::VPropHandleT<double> own;  // OpenMesh's own naming ("x:..."): not written
  m.add_property(own, "v:own");
  m.property(own).set_persistent(true);
  OpenMesh::MPropHandleT<std::string> note;
  m.add_property(note, "user:note");
  m.mproperty(note).set_persistent(true);
  m.property(note) = "a note";
  EXPECT_TRUE(our_bytes(m) == openmesh_bytes(m));
}

TEST(OmWriter, SameBytesAsOpenMesh_EmptyAndBoundaryCases) {
  Mesh empty;
  EXPECT_TRUE(our_bytes(empty) == openmesh_bytes(empty));
  Mesh lonely;  // a face and an isolated vertex (no halfedge)
  const VH a = lonely.add_vertex({0, 0, 0}), b = lonely.add_vertex({1, 0, 0}),
           c = lonely.add_vertex({1, 1, 0});
  lonely.add_vertex({5, 5, 5});
  lonely.add_face(a, b, c);
  EXPECT_TRUE(our_bytes(lonely) == openmesh_bytes(lonely));
}

class OmReader : public ::testing::Test {
 protected:
  TempDir dir_;
  std::string path_ = dir_.file("m.om");

  void write_openmesh(const Mesh& m, OpenMesh::IO::Options opt = OpenMesh::IO::Options::Default) {
    write_text(path_, openmesh_bytes(m, opt));
  }
  std::string error_of(const std::string& bytes) {
    write_text(path_, bytes);
    try {
      const Mesh m = read_mesh(path_);
      // What reads must also survive recovery (which checks the links).
      (void)mesh_to_surface(m);
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  }
};

TEST_F(OmReader, SameMeshAsOpenMesh) {
  for (const auto& m : sample_meshes()) {
    write_openmesh(*m);
    const Mesh ours = read_mesh(path_);
    const Mesh theirs = openmesh_read(path_);
    EXPECT_TRUE(same_mesh(ours, theirs)) << m->n_edges() << " edges";
    EXPECT_TRUE(same_mesh(ours, *m));
    // The knot data stay persistent: writing again gives the same bytes.
    EXPECT_TRUE(our_bytes(ours) == read_text(path_));
  }
}

TEST_F(OmReader, ForeignPropertiesAsOpenMeshCreatesThem) {
  Mesh m = surface_to_mesh(random_surface(2, 3, 5, 6, false, false, false, 312));
  OpenMesh::FPropHandleT<int> label;
  m.add_property(label, "user:label");
  m.property(label).set_persistent(true);
  for (auto f : m.faces()) m.property(label, f) = 1000 - f.idx();
  OpenMesh::MPropHandleT<std::string> note;
  m.add_property(note, "user:note");
  m.mproperty(note).set_persistent(true);
  m.property(note) = "kept";
  write_openmesh(m);
  const Mesh ours = read_mesh(path_), theirs = openmesh_read(path_);
  EXPECT_TRUE(same_mesh(ours, theirs));
  OpenMesh::FPropHandleT<int> a, b;
  ASSERT_TRUE(ours.get_property_handle(a, "user:label"));
  ASSERT_TRUE(theirs.get_property_handle(b, "user:label"));
  for (auto f : ours.faces()) EXPECT_EQ(ours.property(a, f), theirs.property(b, f));
  EXPECT_EQ(ours.property(a).persistent(), theirs.property(b).persistent());
  OpenMesh::MPropHandleT<std::string> na, nb;
  ASSERT_TRUE(ours.get_property_handle(na, "user:note"));
  ASSERT_TRUE(theirs.get_property_handle(nb, "user:note"));
  EXPECT_EQ(ours.property(na), "kept");
  EXPECT_EQ(theirs.property(nb), "kept");
}

TEST_F(OmReader, SinglePrecisionPoints) {
  OpenMesh::PolyMesh_ArrayKernelT<> f;  // OpenMesh's default traits: float points
  std::vector<OpenMesh::PolyMesh_ArrayKernelT<>::VertexHandle> v;
  for (int k = 0; k < 9; ++k) v.push_back(f.add_vertex({0.1f * float(k), 0.3f * float(k % 3), 1.0f / float(k + 1)}));
  for (int r = 0; r < 2; ++r)
    for (int c = 0; c < 2; ++c)
      f.add_face({v[3 * r + c], v[3 * r + c + 1], v[3 * r + c + 4], v[3 * r + c + 3]});
  write_text(path_, openmesh_bytes(f));
  EXPECT_TRUE(same_mesh(read_mesh(path_), openmesh_read(path_)));
}

TEST_F(OmReader, AttributesPassedOverAsOpenMeshDoes) {
  using Opt = OpenMesh::IO::Options;
  Mesh m = surface_to_mesh(random_surface(3, 3, 5, 5, false, false, false, 313));
  m.request_vertex_normals();
  m.request_face_normals();
  m.update_normals();
  m.request_vertex_colors();
  m.request_face_colors();
  m.request_vertex_texcoords2D();
  m.request_vertex_status();
  m.request_edge_status();
  m.request_halfedge_status();
  m.request_face_status();
  for (auto v : m.vertices()) m.set_texcoord2D(v, {float(v.idx()), 0.5f});
  const Opt::value_type all = Opt::VertexNormal | Opt::FaceNormal | Opt::VertexColor |
                              Opt::FaceColor | Opt::VertexTexCoord | Opt::Status;
  const std::vector<Opt::value_type> flag_sets = {
      Opt::VertexNormal, Opt::FaceNormal, Opt::VertexColor, Opt::FaceColor,
      Opt::VertexTexCoord, Opt::Status, all};
  for (const Opt::value_type flags : flag_sets) {
    write_openmesh(m, Opt(flags));
    ASSERT_GT(read_text(path_).size(), our_bytes(m).size()) << "the attributes were written";
    EXPECT_TRUE(same_mesh(read_mesh(path_), openmesh_read(path_))) << flags;
  }
}

TEST_F(OmReader, OlderVersionsGoToOpenMesh) {
  // Version 2.1 (no type names in property chunks): a mesh without properties reads the same.
  Mesh plain = surface_to_mesh(random_surface(3, 3, 5, 5, false, false, false, 314));
  remove_knot_data(plain);
  std::string bytes = openmesh_bytes(plain);
  bytes[3] = char((2 << 5) | 1);
  write_text(path_, bytes);
  EXPECT_TRUE(same_mesh(read_mesh(path_), plain));
}

// The copy an older file is converted into (in the temporary directory) is one of the
// temporaries a signal removes: here SIGTERM arrives while the reader waits for its child (the
// child's exit raises it), and nothing of the copy is left.
extern "C" void terminate_on_child_exit(int) { std::raise(SIGTERM); }

TEST_F(OmReader, OlderVersionCopy_RemovedByASignal) {
  Mesh plain = surface_to_mesh(random_surface(3, 3, 5, 5, false, false, false, 322));
  remove_knot_data(plain);
  std::string bytes = openmesh_bytes(plain);
  bytes[3] = char((2 << 5) | 1);  // version 2.1: read by OpenMesh's reader in a child
  write_text(path_, bytes);
  const TempDir tmp;
  EXPECT_EXIT(
      {
        ::setenv("TMPDIR", tmp.path().c_str(), 1);
        remove_temporaries_on_signals();
        std::signal(SIGCHLD, terminate_on_child_exit);
        (void)read_mesh(path_);
        std::fprintf(stderr, "read_mesh returned\n");
        _exit(0);
      },
      ::testing::KilledBySignal(SIGTERM), "");
  std::vector<std::string> left;
  for (const auto& e : std::filesystem::directory_iterator(tmp.path())) left.push_back(e.path().filename());
  EXPECT_TRUE(left.empty()) << left.front();
}

TEST_F(OmReader, Errors_NameTheFileAndTheCause) {
  const Mesh m = surface_to_mesh(random_surface(3, 3, 5, 5, false, false, false, 315));
  const std::string good = openmesh_bytes(m);
  EXPECT_NE(error_of("this is not an OpenMesh file\n").find(path_ + ": not a .om file"),
            std::string::npos);
  std::string newer = good;
  newer[3] = char((2 << 5) | 3);
  EXPECT_NE(error_of(newer).find("uses .om version 2.3"), std::string::npos);
  std::string huge = good;
  const std::uint32_t many = 2000000000u;
  std::memcpy(&huge[4], &many, 4);
  EXPECT_NE(error_of(huge).find("need at least"), std::string::npos);
  // Halfedge 0's next halfedge (the chunk's first entry, 8-bit for 40 edges) out of range.
  ASSERT_LE(4 * m.n_edges(), 256u);
  std::string wild = good;
  wild[16 + 2 + 24 * m.n_vertices() + 2] = '\x7f';
  EXPECT_EQ(error_of(wild), path_ + ": halfedge 0: its next halfedge 127 is out of range (the "
                                    "file has " + std::to_string(m.n_halfedges()) + ")");
  EXPECT_NE(error_of(good.substr(0, good.size() - 2)).find("before its end marker"),
            std::string::npos);
}

// The links as stored, checked before anything follows them (OpenMesh's circulators loop for
// ever on some): a next link that makes two halfedges share a successor.
TEST_F(OmReader, InconsistentLinks_AreAnInputErrorNamingTheFile) {
  Mesh m = surface_to_mesh(random_surface(3, 3, 5, 5, true, true, false, 319));
  const HH h = m.halfedge_handle(FH(0));
  m.set_next_halfedge_handle(h, m.next_halfedge_handle(m.next_halfedge_handle(h)));
  const std::string msg = error_of(openmesh_bytes(m));
  EXPECT_EQ(msg.rfind(path_ + ": the mesh's connectivity is inconsistent", 0), 0u) << msg;
}

// Coordinates that are not finite, as the text readers refuse them; and weights.
TEST_F(OmReader, NonFiniteCoordinatesAndWeights_AreAnInputError) {
  Mesh m = surface_to_mesh(random_surface(3, 3, 5, 5, false, false, false, 320));
  m.point(VH(7))[1] = std::nan("");
  EXPECT_EQ(error_of(openmesh_bytes(m)),
            path_ + ": vertex 7 has a coordinate that is not finite (nan)");
  m.point(VH(7))[1] = -HUGE_VAL;
  EXPECT_EQ(error_of(openmesh_bytes(m)),
            path_ + ": vertex 7 has a coordinate that is not finite (-inf)");
  Mesh q = surface_to_mesh(random_surface(3, 3, 5, 5, false, false, true, 321));
  OpenMesh::VPropHandleT<double> w;
  ASSERT_TRUE(q.get_property_handle(w, kWeightProperty));
  q.property(w, VH(2)) = std::nan("");
  EXPECT_EQ(error_of(openmesh_bytes(q)), path_ + ": property '" + std::string(kWeightProperty) +
                                             "' of vertex 2 is not finite");
}

TEST_F(OmReader, EveryTruncationIsAnInputError) {
  const Mesh m = surface_to_mesh(random_surface(2, 3, 4, 5, false, false, false, 316));
  const std::string good = openmesh_bytes(m);
  for (std::size_t n = 0; n < good.size(); ++n)
    EXPECT_NE(error_of(good.substr(0, n)), "") << "prefix of " << n << " bytes";
  EXPECT_EQ(error_of(good), "");
}

// Random damage: every outcome must be a mesh or an InputError (the sanitizer build would
// catch any out-of-bounds access, and ctest's timeout any endless walk).
TEST_F(OmReader, RandomDamage_ErrorsOrMeshesNeverCrashes) {
  const Mesh m = surface_to_mesh(random_surface(3, 2, 5, 5, false, false, true, 317));
  const std::string good = openmesh_bytes(m);
  std::mt19937 rng(318);
  int errors = 0, meshes = 0;
  for (int trial = 0; trial < 1500; ++trial) {
    std::string bad = good;
    const int flips = 1 + int(rng() % 4);
    for (int k = 0; k < flips; ++k) bad[rng() % bad.size()] = char(rng());
    (error_of(bad).empty() ? meshes : errors)++;
  }
  EXPECT_GT(errors, 100);
  EXPECT_GT(meshes, 10);  // damaged coordinates or intervals still make a mesh
}

// A file of the legacy layout: the mesh-level knot data in one JSON string, which the test
// reads itself (OpenMesh's reader gives the string as it is).
GridKnotHeader legacy_header(const Mesh& openmesh_read) {
  OpenMesh::MPropHandleT<std::string> h;
  EXPECT_TRUE(openmesh_read.get_property_handle(h, kLegacyKnotsProperty));
  const nlohmann::json j = nlohmann::json::parse(openmesh_read.property(h));
  GridKnotHeader k;
  k.nu = j["points"][0].get<Index>();
  k.nv = j["points"][1].get<Index>();
  k.corner = {j["corner"][0].get<int>(), j["corner"][1].get<int>()};
  for (const char* key : {"u", "v"}) {
    DirectionHeader& d = key[0] == 'u' ? k.u : k.v;
    const nlohmann::json& jd = j[key];
    d.degree = jd["degree"].get<int>();
    d.periodic = jd["periodic"].get<bool>();
    d.origin = jd["origin"].get<double>();
    d.before = jd["before"].get<std::vector<double>>();
    d.after = jd["after"].get<std::vector<double>>();
  }
  return k;
}

TEST(OmLegacy, KnotString_ReadIntoTheTypedLayout_WrittenInIt) {
  TempDir dir;
  for (const char* name : {"nurbs-cylinder", "grid-crease", "tube"}) {
    SCOPED_TRACE(name);
    const std::string old_file = std::string(NURBSUB_LEGACY_DIR) + "/" + name + ".om";
    const Mesh theirs = openmesh_read(old_file);
    EXPECT_FALSE(has_knot_data(theirs));
    const GridKnotHeader expected = legacy_header(theirs);
    const Mesh ours = read_mesh(old_file);
    OpenMesh::MPropHandleT<std::string> legacy;
    EXPECT_FALSE(ours.get_property_handle(legacy, kLegacyKnotsProperty));
    const std::optional<GridKnotHeader> got = grid_knot_header(ours);
    ASSERT_TRUE(got);
    EXPECT_TRUE(same_header(*got, expected));
    // The surface is the one the same sample carries in its OBJ knot comment.
    const Surface s = mesh_to_surface(ours);
    EXPECT_TRUE(same_surface(s, load_mesh_surface(std::string(NURBSUB_DATA_DIR) + "/" + name + ".obj")));
    // Written again: the typed layout, which OpenMesh's reader reads as well.
    const std::string new_file = dir.file(std::string(name) + ".om");
    write_mesh(new_file, ours);
    const Mesh again = read_mesh(new_file);
    EXPECT_TRUE(same_mesh(again, ours));
    EXPECT_TRUE(same_surface(mesh_to_surface(again), s));
    const Mesh openmesh_again = openmesh_read(new_file);
    EXPECT_FALSE(openmesh_again.get_property_handle(legacy, kLegacyKnotsProperty));
    const std::optional<GridKnotHeader> seen = grid_knot_header(openmesh_again);
    ASSERT_TRUE(seen);
    EXPECT_TRUE(same_header(*seen, expected));
    EXPECT_TRUE(same_surface(mesh_to_surface(openmesh_again), s));
  }
}

TEST(OmLegacy, MalformedKnotString_NamesTheFileAndTheProperty) {
  Mesh m = surface_to_mesh(random_surface(3, 3, 5, 4, false, false, false, 331));
  OpenMesh::MPropHandleT<int> degree;
  ASSERT_TRUE(m.get_property_handle(degree, kUDegreeProperty));
  m.remove_property(degree);  // no typed knot data: the string alone says the mesh has some
  OpenMesh::MPropHandleT<std::string> legacy;
  m.add_property(legacy, kLegacyKnotsProperty);
  m.mproperty(legacy).set_persistent(true);
  m.property(legacy) = R"({"version":1,"points":[5,4],"corner":[0,4],"u":{"degree":3,"periodic":false,"origin":0,"before":[0,0],"after":[0]},"v":{"degree":"three"}})";
  TempDir dir;
  const std::string path = dir.file("bad.om");
  write_text(path, openmesh_bytes(m));
  std::string msg;
  try {
    read_mesh(path);
  } catch (const InputError& e) {
    msg = e.what();
  }
  EXPECT_EQ(msg, path + ": knot data (mesh property nurbsub:knots): v.degree: expected an integer, "
                        "got the string \"three\"");
}

TEST_F(OmReader, TypedKnotProperty_OfAnotherType_IsAnInputError) {
  Mesh m = surface_to_mesh(random_surface(3, 3, 5, 4, false, false, false, 332));
  OpenMesh::MPropHandleT<double> origin;
  ASSERT_TRUE(m.get_property_handle(origin, kVOriginProperty));
  m.remove_property(origin);
  OpenMesh::MPropHandleT<float> wrong;
  m.add_property(wrong, kVOriginProperty);
  m.mproperty(wrong).set_persistent(true);
  m.property(wrong) = 2.5f;
  EXPECT_EQ(error_of(openmesh_bytes(m)),
            path_ + ": property 'nurbsub:v_origin' has type float, not the double it needs");
}

}  // namespace
}  // namespace nurbsub::test
