// The sample meshes in data/: each loads with the expected structure, OpenMesh reads them, and
// they still are what the generator makes.
#include <OpenMesh/Core/IO/MeshIO.hh>

#include "nurbsub/formats/mesh_files.hpp"
#include "nurbsub/mesh/sample.hpp"
#include "sample_meshes.hpp"
#include "support.hpp"

namespace nurbsub::test {
namespace {

// Same structure and knots bit for bit; coordinates to rounding (libm may differ elsewhere).
void expect_like(const Surface& got, const Surface& want) {
  EXPECT_TRUE(same_direction(got.u, want.u, "u"));
  EXPECT_TRUE(same_direction(got.v, want.v, "v"));
  ASSERT_EQ(got.points.coords.size(), want.points.coords.size());
  for (std::size_t k = 0; k < got.points.coords.size(); ++k)
    EXPECT_NEAR(got.points.coords[k], want.points.coords[k], 1e-13);
  ASSERT_EQ(got.weights.size(), want.weights.size());
  for (std::size_t k = 0; k < got.weights.size(); ++k)
    EXPECT_NEAR(got.weights[k], want.weights[k], 1e-15);
}

TEST(SampleData, GridCrease) {
  const Surface s = load_mesh_surface(data_path("grid-crease.obj"));
  EXPECT_EQ(s.points.nu, 8);
  EXPECT_EQ(s.points.nv, 7);
  EXPECT_EQ(max_interior_multiplicity(s.u), 2);
  expect_like(s, samples::crease_grid());
}

TEST(SampleData, Tube) {
  const Surface s = load_mesh_surface(data_path("tube.obj"));
  EXPECT_TRUE(s.u.periodic);
  EXPECT_FALSE(s.v.periodic);
  EXPECT_EQ(s.points.nu, 12);
  EXPECT_EQ(s.points.nv, 6);
  expect_like(s, samples::tube());
}

TEST(SampleData, Torus) {
  const Surface s = load_mesh_surface(data_path("torus.off"));
  EXPECT_TRUE(s.u.periodic && s.v.periodic);
  EXPECT_EQ(s.points.nu, 16);
  EXPECT_EQ(s.points.nv, 8);
  expect_like(s, samples::torus());
}

TEST(SampleData, PlainGrid_DefaultsApply) {
  const Surface s = load_mesh_surface(data_path("plain-grid.obj"));
  EXPECT_TRUE(same_direction(s.u, Direction::uniform(3, 10, false), "u"));
  EXPECT_TRUE(same_direction(s.v, Direction::uniform(3, 6, false), "v"));
  const Grid g = samples::plain_grid();
  for (std::size_t k = 0; k < g.coords.size(); ++k) EXPECT_NEAR(s.points.coords[k], g.coords[k], 1e-13);
  // Clamped defaults: the limit surface interpolates the corners.
  const Grid corners = sample_surface(s, 2, 2);
  for (Index i : {0, 1})
    for (Index j : {0, 1})
      for (int c = 0; c < 3; ++c)
        EXPECT_NEAR(corners.point(i, j)[c], s.points.point(i * 9, j * 5)[c], 1e-14);
}

TEST(SampleData, NurbsCylinder) {
  const Surface s = load_mesh_surface(data_path("nurbs-cylinder.obj"));
  EXPECT_TRUE(s.rational());
  EXPECT_EQ(s.u.degree, 2);
  EXPECT_EQ(s.v.degree, 3);
  EXPECT_FALSE(s.u.periodic);
  expect_like(s, samples::nurbs_cylinder());
}

TEST(SampleData, OpenMeshReadsEveryFile) {
  const struct {
    const char* file;
    unsigned vertices, faces;
  } files[] = {{"grid-crease.obj", 56, 42}, {"tube.obj", 72, 60}, {"torus.off", 128, 128},
               {"plain-grid.obj", 60, 45}, {"nurbs-cylinder.obj", 36, 24}};
  for (const auto& f : files) {
    Mesh m;
    OpenMesh::IO::Options opt;
    ASSERT_TRUE(OpenMesh::IO::read_mesh(m, data_path(f.file), opt)) << f.file;
    EXPECT_EQ(m.n_vertices(), f.vertices) << f.file;
    EXPECT_EQ(m.n_faces(), f.faces) << f.file;
  }
}

TEST(SampleData, GeneratorMakesTheSameFiles) {
  TempDir dir;
  samples::write_sample_meshes(dir.path());
  for (const char* f : {"grid-crease.obj", "tube.obj", "torus.off", "plain-grid.obj",
                        "nurbs-cylinder.obj"}) {
    const Mesh made = read_mesh(dir.file(f)), stored = read_mesh(data_path(f));
    ASSERT_EQ(made.n_vertices(), stored.n_vertices()) << f;
    ASSERT_EQ(made.n_faces(), stored.n_faces()) << f;
    for (auto v : made.vertices())
      for (int c = 0; c < 3; ++c)
        EXPECT_NEAR(made.point(v)[c], stored.point(v)[c], 1e-13) << f;
  }
}

}  // namespace
}  // namespace nurbsub::test
