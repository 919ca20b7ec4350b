// The job as a library caller runs it: which path a mesh takes, the resource estimate counted
// from closed forms (faces and Euler characteristic), validation against the input's topology,
// and the refusals of the quad-mesh path.
#include <gtest/gtest.h>

#include <string>

#include "nurbsub/formats/documents.hpp"
#include "nurbsub/formats/knot_codec.hpp"
#include "nurbsub/kernel/errors.hpp"
#include "nurbsub/pipeline/job.hpp"
#include "nurbsub/quad/quad_mesh.hpp"

namespace nurbsub {
namespace {

std::string data(const std::string& name) { return std::string(NURBSUB_DATA_DIR) + "/" + name; }

Document open_cube() {
  std::vector<std::array<double, 3>> p;
  for (int i = 0; i < 8; ++i) p.push_back({double(i & 1), double((i >> 1) & 1), double((i >> 2) & 1)});
  const std::vector<std::vector<int>> faces = {{0, 2, 3, 1}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  return Document{Format::om, MeshPtr(new Mesh(mesh_from_polygons(p, faces))), "open-cube"};
}

TEST(Job, MeshPath_GridsKeepTheGridPath) {
  EXPECT_EQ(mesh_path(read_document(data("torus.off")).mesh()), MeshPath::grid);
  EXPECT_EQ(mesh_path(read_document(data("plain-grid.obj")).mesh()), MeshPath::grid);
  EXPECT_EQ(mesh_path(read_document(data("grid-crease.obj")).mesh()), MeshPath::grid);
  EXPECT_EQ(mesh_path(read_document(data("cube.obj")).mesh()), MeshPath::quad);
  EXPECT_EQ(mesh_path(read_document(data("icosahedron.obj")).mesh()), MeshPath::quad);
  EXPECT_EQ(mesh_path(read_document(data("cube-strip.obj")).mesh()), MeshPath::quad);
}

TEST(Job, QuadPath_CountsValidationAndKnotData) {
  for (int levels : {0, 1, 3}) {
    JobOptions opt;
    opt.levels = levels;
    const JobResult r = run_job(read_document(data("top-6.obj")), opt);
    const Mesh& m = r.result.mesh();
    // 36 quads: the first level makes one per corner (144), each later one four of each; genus 0.
    const std::size_t faces = levels == 0 ? 36 : std::size_t(144) << (2 * (levels - 1));
    EXPECT_EQ(m.n_faces(), faces);
    EXPECT_EQ(int(m.n_vertices()) - int(m.n_edges()) + int(m.n_faces()), 2);
    ASSERT_TRUE(r.report);
    EXPECT_TRUE(r.report->ok()) << r.report->summary();
    EXPECT_EQ(estimate_resources(read_document(data("top-6.obj")), levels).points, double(m.n_vertices()));
    if (levels > 0) {
      EXPECT_EQ(knot_kind(m), KnotKind::quad);
      EXPECT_EQ(stored_degree(m), 3);
    }
  }
}

TEST(Job, QuadPath_MeshWithBoundary) {
  // data/cup-5.obj: one boundary loop of 10 edges, EVs inside. Degree 1 splits every quad
  // (nothing is clamped), so the estimate F + chi + B / 2 is the count; degree 3 leaves the
  // clamped strip along the boundary unsplit, below the estimate. Validation holds either way.
  for (int d : {1, 3})
    for (int levels : {1, 2}) {
      JobOptions opt;
      opt.levels = levels;
      opt.defaults = {d, d};
      const JobResult r = run_job(read_document(data("cup-5.obj")), opt);
      const Mesh& m = r.result.mesh();
      ASSERT_TRUE(r.report);
      EXPECT_TRUE(r.report->ok()) << r.report->summary();
      EXPECT_EQ(int(m.n_vertices()) - int(m.n_edges()) + int(m.n_faces()), 1);
      const double est = estimate_resources(read_document(data("cup-5.obj")), levels).points;
      if (d == 1)
        EXPECT_EQ(est, double(m.n_vertices()));
      else
        EXPECT_GT(est, double(m.n_vertices()));
    }
}

TEST(Job, QuadPath_PolygonMeshEstimateAndEvenDegree) {
  // The icosahedron: one level makes 3 quads of each of the 20 triangles; F + 2 vertices.
  EXPECT_EQ(estimate_resources(read_document(data("icosahedron.obj")), 1).points, 62.0);
  EXPECT_EQ(estimate_resources(read_document(data("icosahedron.obj")), 2).points, 242.0);
  JobOptions opt;
  opt.levels = 2;
  opt.defaults = {4, 4};
  const JobResult r = run_job(read_document(data("cube.obj")), opt);
  // Degree 4: one point per quad of the last refinement (96), an n-gon at each EV.
  EXPECT_EQ(r.result.mesh().n_vertices(), 96u);
  ASSERT_TRUE(r.report);
  EXPECT_TRUE(r.report->ok()) << r.report->summary();
  bool noted = false;
  for (const auto& n : r.report->notes) noted = noted || n.check == kCheckAllQuads;
  EXPECT_TRUE(noted);
  opt.max_points = 95;
  EXPECT_THROW(run_job(read_document(data("cube.obj")), opt), ResourceError);
}

TEST(Job, QuadPath_Refusals) {
  JobOptions opt;
  try {
    run_job(open_cube(), opt);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("open-cube: "), std::string::npos) << what;
    EXPECT_NE(what.find("too close to the boundary"), std::string::npos) << what;
    EXPECT_NE(what.find("extraordinary vertex "), std::string::npos) << what;
  }
  opt.keep_surface_levels = true;  // pictures are of grid surfaces
  EXPECT_THROW(run_job(read_document(data("cube.obj")), opt), UsageError);
  opt.keep_surface_levels = false;
  opt.defaults = {3, 5};
  EXPECT_THROW(run_job(read_document(data("cube.obj")), opt), UsageError);
  opt.defaults = {};
  opt.level.variant = Variant::two_point;
  EXPECT_THROW(run_job(read_document(data("cube.obj")), opt), UsageError);
}

}  // namespace
}  // namespace nurbsub
