// Reading OBJ and OFF files: the file itself (mapped, or read where it cannot be mapped), the
// number scanning of the parsers, the line table, the arrays reserved ahead for OBJ.
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <thread>

#include "nurbsub/formats/mesh_files.hpp"
#include "formats/mesh_text.hpp"
#include "../mesh/support.hpp"

namespace nurbsub::test {
namespace {

constexpr const char* kTriangles = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0.5\nf 1 2 3\nf 2 4 3";

void expect_triangles(const Mesh& m) {
  ASSERT_EQ(m.n_vertices(), 4u);
  ASSERT_EQ(m.n_faces(), 2u);
  EXPECT_EQ(m.point(Mesh::VertexHandle(3)), Mesh::Point(1, 1, 0.5));
}

TEST(TextRead, EmptyFiles) {
  TempDir dir;
  for (const char* name : {"e.obj", "e.off", "e.ply"}) write_text(dir.file(name), "");
  const Mesh m = read_mesh(dir.file("e.obj"));
  EXPECT_EQ(m.n_vertices(), 0u);
  EXPECT_EQ(m.n_faces(), 0u);
  EXPECT_EQ(input_error([&] { read_mesh(dir.file("e.off")); }),
            dir.file("e.off") + ":1: empty file: no OFF header");
  EXPECT_EQ(input_error([&] { read_mesh(dir.file("e.ply")); }),
            dir.file("e.ply") + ":1: not a PLY file: it does not start with 'ply'");
}

// Files that end in the middle of a number, exactly at the end of a memory page: whatever
// reads the mapped file must stop at its end.
TEST(TextRead, NoTrailingNewline_FileEndsAtAPageBoundary) {
  TempDir dir;
  auto page_sized = [](std::string head, const std::string& tail) {
    head += "# ";
    head.append(4096 - head.size() - tail.size() - 1, 'x');
    return head + "\n" + tail;
  };
  const std::string obj = page_sized("v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0.5\nf 1 2 3\n", "f 2 4 3");
  const std::string off = page_sized("OFF\n4 2 0\n0 0 0\n1 0 0\n0 1 0\n1 1 0.5\n3 0 1 2\n",
                                     "3 1 3 2");
  ASSERT_EQ(obj.size(), 4096u);
  ASSERT_EQ(off.size(), 4096u);
  write_text(dir.file("p.obj"), obj);
  write_text(dir.file("p.off"), off);
  write_text(dir.file("short.obj"), kTriangles);
  for (const char* name : {"p.obj", "p.off", "short.obj"}) {
    SCOPED_TRACE(name);
    expect_triangles(read_mesh(dir.file(name)));
  }
  // A number cut by the end of the file is read as it stands.
  write_text(dir.file("cut.obj"), "v 0 0 0\nv 1 0 0\nv 0 1 1.2");
  EXPECT_EQ(read_mesh(dir.file("cut.obj")).point(Mesh::VertexHandle(2)), Mesh::Point(0, 1, 1.2));
}

TEST(TextRead, MissingFileDirectoryAndUnreadableFile_Messages) {
  TempDir dir;
  const std::string missing = dir.file("missing.obj");
  EXPECT_EQ(io_error([&] { read_mesh(missing); }),
            "cannot open " + missing + ": No such file or directory");
  EXPECT_EQ(io_error([&] { load_mesh_surface(missing, {}); }),
            "cannot open " + missing + ": No such file or directory");
  const std::string folder = dir.file("folder.off");
  ASSERT_EQ(::mkdir(folder.c_str(), 0755), 0);
  EXPECT_EQ(io_error([&] { read_mesh(folder); }), "cannot read " + folder + ": Is a directory");
  if (::geteuid() != 0) {  // (root reads it anyway)
    const std::string locked = dir.file("locked.obj");
    write_text(locked, kTriangles);
    ASSERT_EQ(::chmod(locked.c_str(), 0), 0);
    EXPECT_EQ(io_error([&] { read_mesh(locked); }),
              "cannot open " + locked + ": Permission denied");
  }
}

// A pipe cannot be mapped: it is read, to the same mesh.
TEST(TextRead, Fifo_ReadAsAStream) {
  TempDir dir;
  const std::string fifo = dir.file("pipe.obj");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0) << std::strerror(errno);
  std::thread writer([&] {
    std::ofstream out(fifo, std::ios::binary);
    out << kTriangles;
  });
  const Mesh m = read_mesh(fifo);
  writer.join();
  expect_triangles(m);
}

// The parsers read a number alone in one pass and leave anything else to the general path:
// both must give what the general path always gave.
TEST(TextRead, NumberTokens_PlainAndOtherwise) {
  const MeshText obj = parse_obj(
      "v +1 -2.5e-3 1e5\n"
      "v 1\t2\v3\f\r\n"
      "v 4 5 6#comment\n"
      "v 7 8 9 1 # weight and a comment\n"
      "f 0000000000000000000001 2 3\n"
      "f 1/1/1 2//2 3/3 4\n"
      "f -4 -3 -1\n",
      "t.obj");
  ASSERT_EQ(obj.vertex_count(), 4);
  EXPECT_EQ(obj.points[0], Mesh::Point(1, -2.5e-3, 1e5));
  EXPECT_EQ(obj.points[1], Mesh::Point(1, 2, 3));
  EXPECT_EQ(obj.points[2], Mesh::Point(4, 5, 6));
  EXPECT_EQ(obj.corners, (std::vector<int>{0, 1, 2, 0, 1, 2, 3, 0, 1, 3}));
  const MeshText off = parse_off("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n+3 0 +1 2 0.5 1 inf\n", "t.off");
  EXPECT_EQ(off.corners, (std::vector<int>{0, 1, 2}));

  auto obj_error = [](const std::string& text) {
    return input_error([&] { parse_obj(text, "t.obj"); });
  };
  auto off_error = [](const std::string& text) {
    return input_error([&] { parse_off(text, "t.off"); });
  };
  EXPECT_EQ(obj_error("v 1.5abc 0 0\n"), "t.obj:1: '1.5abc' is not a number");
  EXPECT_EQ(obj_error("v 0 0 1e999\n"), "t.obj:1: number '1e999' is out of range for a double");
  EXPECT_EQ(obj_error("v 0 -inf 0\n"), "t.obj:1: coordinate '-inf' is not finite");
  EXPECT_EQ(obj_error("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3x\n"),
            "t.obj:4: '3x' is not a vertex index");
  EXPECT_EQ(obj_error("v 0 0 0\nf 1 -0 1\n"), "t.obj:2: vertex index 0: OBJ indices start at 1");
  EXPECT_EQ(obj_error("v 0 0 0\nf 1 1234567890123456789 1\n"),
            "t.obj:2: vertex index 1234567890123456789 is out of range");
  EXPECT_EQ(obj_error("v 0 0 0\nf 1 1/2/3/4 1\n"), "t.obj:2: '1/2/3/4' is not a vertex index");
  EXPECT_EQ(off_error("OFF\n3 1\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2 x\n"),
            "t.off:6: 'x' after the face's vertex indices is not a number");
  EXPECT_EQ(off_error("OFF\n3 1\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2e0\n"),
            "t.off:6: '2e0' is not a vertex index");
  EXPECT_EQ(off_error("OFF\n3 1\n0 0 0\n1 0 0\n0 1 0\n-3 0 1 2\n"),
            "t.off:6: '-3' is not a vertex count");
}

TEST(TextRead, LineTable_RunsOfLinesAndBinaryZeros) {
  LineTable t;
  for (int line : {3, 4, 5, 9, 10, 20, 0, 0, 7}) t.push_back(line);
  ASSERT_EQ(t.size(), 9u);
  const int expected[] = {3, 4, 5, 9, 10, 20, 0, 0, 7};
  for (std::size_t k = 0; k < t.size(); ++k) EXPECT_EQ(t[k], expected[k]) << k;
  // As the parsers fill it: elements between comments and blank lines.
  const MeshText m = parse_obj("v 0 0 0\n# c\n\nv 1 0 0\nv 0 1 0\nf 1 2 3\n\nf 1 2 3\n", "t.obj");
  EXPECT_EQ(m.vertex_lines[0], 1);
  EXPECT_EQ(m.vertex_lines[1], 4);
  EXPECT_EQ(m.vertex_lines[2], 5);
  EXPECT_EQ(m.face_lines[0], 6);
  EXPECT_EQ(m.face_lines[1], 8);
}

// OBJ arrays are reserved from the first thousand lines of each kind: files whose later lines
// are shorter (more elements than estimated) or longer read the same.
TEST(TextRead, ObjReservedAhead_EstimateTooSmallOrTooLarge) {
  for (bool shorter_later : {true, false}) {
    SCOPED_TRACE(shorter_later ? "shorter later" : "longer later");
    const int n = 2500;
    std::string text;
    for (int k = 0; k < n; ++k) {
      const bool padded = (k < 1000) == shorter_later;
      text += "v " + std::to_string(k) + (padded ? ".000000000000000000000000000000 " : " ") +
              "1 2\n";
    }
    for (int k = 0; k + 2 < n; ++k) {
      const bool padded = (k < 1000) == shorter_later;
      text += "f " + std::to_string(k + 1) + (padded ? "                         " : " ") +
              std::to_string(k + 2) + " " + std::to_string(k + 3) + "\n";
    }
    const MeshText t = parse_obj(text, "t.obj");
    ASSERT_EQ(t.vertex_count(), n);
    ASSERT_EQ(t.face_count(), n - 2);
    for (int k = 0; k < n; ++k) ASSERT_EQ(t.points[std::size_t(k)], Mesh::Point(k, 1, 2)) << k;
    for (int k = 0; k + 2 < n; ++k) {
      ASSERT_EQ(t.face_starts[std::size_t(k)], 3 * k);
      ASSERT_EQ(t.corners[std::size_t(3 * k + 2)], k + 2);
    }
    EXPECT_EQ(t.vertex_lines[std::size_t(n - 1)], n);
    EXPECT_EQ(t.face_lines[std::size_t(n - 3)], 2 * n - 2);
  }
}

}  // namespace
}  // namespace nurbsub::test
