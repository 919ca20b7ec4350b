// The job as a library caller runs it: which path a mesh takes, the resource estimate counted
// from closed forms (faces and Euler characteristic), validation against the input's topology,
// and the refusals of the quad-mesh path.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>

#include "nurbsub/formats/documents.hpp"
#include "nurbsub/formats/knot_codec.hpp"
#include "nurbsub/kernel/errors.hpp"
#include "nurbsub/mesh/sharp_features.hpp"
#include "nurbsub/pipeline/job.hpp"
#include "nurbsub/quad/quad_mesh.hpp"
// After the mesh type: CatmullClarkT needs OpenMesh's core headers first.
#include <OpenMesh/Tools/Subdivider/Uniform/CatmullClarkT.hh>

namespace nurbsub {
namespace {

std::string data(const std::string& name) { return std::string(NURBSUB_DATA_DIR) + "/" + name; }

Document open_cube() {
  std::vector<std::array<double, 3>> p;
  for (int i = 0; i < 8; ++i) p.push_back({double(i & 1), double((i >> 1) & 1), double((i >> 2) & 1)});
  const std::vector<std::vector<int>> faces = {{0, 2, 3, 1}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  return Document{Format::om, MeshPtr(new Mesh(mesh_from_polygons(p, faces))), "open-cube"};
}

MeshDefaults clamped_defaults() {
  MeshDefaults d;
  d.boundary = BoundaryRule::clamped;
  return d;
}

TEST(Job, MeshPath_GridsKeepTheGridPath) {
  const MeshDefaults clamped = clamped_defaults();
  EXPECT_EQ(mesh_path(read_document(data("torus.off")).mesh(), clamped), MeshPath::grid);
  EXPECT_EQ(mesh_path(read_document(data("plain-grid.obj")).mesh(), clamped), MeshPath::grid);
  EXPECT_EQ(mesh_path(read_document(data("grid-crease.obj")).mesh(), clamped), MeshPath::grid);
  EXPECT_EQ(mesh_path(read_document(data("cube.obj")).mesh(), clamped), MeshPath::quad);
  EXPECT_EQ(mesh_path(read_document(data("icosahedron.obj")).mesh(), clamped), MeshPath::quad);
  EXPECT_EQ(mesh_path(read_document(data("cube-strip.obj")).mesh(), clamped), MeshPath::quad);
}

// The boundary rule decides the path of a grid without knot data: an open one takes the grid
// path under clamped only (the default at odd degrees is edge-only; at even ones clamped), a closed
// one under any rule; a grid with knot data keeps its path; sharp features take the quad path.
TEST(Job, MeshPath_FollowsTheBoundaryRule) {
  const Mesh plain = read_document(data("plain-grid.obj")).mesh();
  EXPECT_EQ(mesh_path(plain, MeshDefaults{}), MeshPath::quad);
  MeshDefaults d5;
  d5.degree_u = d5.degree_v = 5;
  EXPECT_EQ(mesh_path(plain, d5), MeshPath::quad);
  MeshDefaults d4;
  d4.degree_u = d4.degree_v = 4;
  EXPECT_EQ(mesh_path(plain, d4), MeshPath::grid);
  d4.boundary = BoundaryRule::edge_and_corner;
  EXPECT_EQ(mesh_path(plain, d4), MeshPath::quad);
  MeshDefaults mixed;
  mixed.degree_v = 5;  // 3 x 5: clamped unless asked
  EXPECT_EQ(mesh_path(plain, mixed), MeshPath::grid);
  for (BoundaryRule r : {BoundaryRule::clamped, BoundaryRule::edge_only, BoundaryRule::edge_and_corner}) {
    MeshDefaults d;
    d.boundary = r;
    EXPECT_EQ(mesh_path(read_document(data("torus.off")).mesh(), d), MeshPath::grid);
    EXPECT_EQ(mesh_path(read_document(data("grid-crease.obj")).mesh(), d), MeshPath::grid);
  }
  Mesh creased = plain;
  SharpFeatures f;
  f.edge.assign(creased.n_edges(), 0.0f);
  f.edge[7] = 2.0f;
  write_sharp_features(creased, f);
  EXPECT_EQ(mesh_path(creased, clamped_defaults()), MeshPath::quad);
  // A mesh that stores its rule: the stored one, unless asked otherwise.
  Mesh stored = plain;
  SharpFeatures g;
  g.boundary = BoundaryRule::clamped;
  write_sharp_features(stored, g);
  EXPECT_EQ(mesh_path(stored, MeshDefaults{}), MeshPath::grid);
  MeshDefaults edge;
  edge.boundary = BoundaryRule::edge_only;
  EXPECT_EQ(mesh_path(stored, edge), MeshPath::quad);
}

// A grid with a grid surface's knot data cannot be asked for another rule than clamped.
TEST(Job, GridKnotData_RefusesOtherBoundaryRules) {
  JobOptions opt;
  opt.validate = false;
  opt.defaults.boundary = BoundaryRule::edge_only;
  EXPECT_THROW((void)run_job(read_document(data("grid-crease.obj")), opt), UsageError);
  opt.defaults.boundary = BoundaryRule::clamped;
  EXPECT_NO_THROW((void)run_job(read_document(data("grid-crease.obj")), opt));
}

// A mesh without knot data found to be a grid keeps the grid it was recovered as, for the job.
TEST(Job, MeshPath_KeepsTheGridItRecovers) {
  Document doc = read_document(data("plain-grid.obj"));
  ASSERT_FALSE(doc.grid);
  EXPECT_EQ(mesh_path(doc, clamped_defaults()), MeshPath::grid);
  ASSERT_TRUE(doc.grid);
  const GridTopology g = recover_grid(doc.mesh());
  EXPECT_EQ(doc.grid->nodes, g.nodes);
  EXPECT_EQ(doc.grid->u_edges, g.u_edges);
  EXPECT_EQ(doc.grid->v_edges, g.v_edges);
  JobOptions opt;
  opt.defaults = clamped_defaults();
  const JobResult with = run_job(doc, opt);
  doc.grid.reset();
  const JobResult without = run_job(doc, opt);
  ASSERT_EQ(with.result.mesh().n_vertices(), without.result.mesh().n_vertices());
  for (auto v : with.result.mesh().vertices())
    EXPECT_EQ(with.result.mesh().point(v), without.result.mesh().point(v));
  Document cube = read_document(data("cube.obj"));
  EXPECT_EQ(mesh_path(cube, MeshDefaults{}), MeshPath::quad);
  EXPECT_FALSE(cube.grid);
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
  // clamped strip along the boundary unsplit, below the estimate (clamped asked for: the default
  // at odd degrees is edge-only). Validation holds either way.
  for (int d : {1, 3})
    for (int levels : {1, 2}) {
      JobOptions opt;
      opt.levels = levels;
      opt.defaults = {d, d, BoundaryRule::clamped};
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
  opt.defaults.boundary = BoundaryRule::clamped;  // the refusal near the boundary is clamped's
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

// A closed mesh of valence 4 that is not one grid: a torus whose rows are shifted by two
// columns where they close (helical). recover_grid refuses it, so it takes the quad-mesh path,
// whose result equals Catmull-Clark (OpenMesh's CatmullClarkT as the oracle, as point sets).
TEST(Job, MeshPath_HelicalTorusTakesTheQuadPath) {
  const int nu = 8, nv = 6, shift = 2;
  std::vector<std::array<double, 3>> p;
  for (int j = 0; j < nv; ++j)
    for (int i = 0; i < nu; ++i) {
      const double a = 2 * M_PI * (i + double(shift) * j / nv) / nu, b = 2 * M_PI * j / nv;
      p.push_back({(3 + std::cos(b)) * std::cos(a), (3 + std::cos(b)) * std::sin(a), std::sin(b)});
    }
  auto at = [&](int i, int j) {
    if (j == nv) i += shift, j = 0;
    return ((i % nu) + nu) % nu + nu * j;
  };
  std::vector<std::vector<int>> faces;
  for (int j = 0; j < nv; ++j)
    for (int i = 0; i < nu; ++i) faces.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)});
  const auto mesh = std::make_shared<Mesh>(mesh_from_polygons(p, faces));
  EXPECT_THROW((void)recover_grid(*mesh), InputError);
  EXPECT_EQ(mesh_path(*mesh, MeshDefaults{}), MeshPath::quad);
  const JobResult r = run_job(Document{Format::obj_mesh, mesh, "helical"}, JobOptions{});
  ASSERT_TRUE(r.report);
  EXPECT_TRUE(r.report->ok()) << r.report->summary();
  Mesh cc = *mesh;
  OpenMesh::Subdivider::Uniform::CatmullClarkT<Mesh> sub;
  sub.attach(cc);
  sub(1);
  sub.detach();
  const Mesh& ours = r.result.mesh();
  ASSERT_EQ(ours.n_vertices(), cc.n_vertices());
  ASSERT_EQ(ours.n_faces(), 4 * faces.size());
  double worst = 0;
  for (auto v : ours.vertices()) {
    double nearest = 1e300;
    for (auto w : cc.vertices()) nearest = std::min(nearest, (ours.point(v) - cc.point(w)).norm());
    worst = std::max(worst, nearest);
  }
  EXPECT_LT(worst, 1e-14);
}

// Validation beside the caller's work gives the report the job gives when it validates itself,
// and its failures on wait().
TEST(Job, ValidateBeside_SameReportAndFailuresOnWait) {
  for (const char* name : {"torus.off", "plain-grid.obj", "cube.obj", "icosahedron.obj", "surface-small.json"}) {
    JobOptions now;
    now.levels = 2;
    now.result_as_mesh = true;
    JobOptions beside = now;
    beside.validate_beside = true;
    const JobResult a = run_job(read_document(data(name)), now);
    JobResult b = run_job(read_document(data(name)), beside);
    ASSERT_TRUE(a.report) << name;
    EXPECT_FALSE(a.pending) << name;
    EXPECT_FALSE(b.report) << name;
    ASSERT_TRUE(b.pending) << name;
    EXPECT_EQ(b.pending->wait().summary(), a.report->summary()) << name;
    EXPECT_GE(b.pending->seconds(), 0.0);
  }
  // Every point at one place: the result's faces have zero area.
  auto points = std::make_shared<Mesh>(read_document(data("plain-grid.obj")).mesh());
  for (auto v : points->vertices()) points->set_point(v, Mesh::Point(0, 0, 0));
  const Document flat{Format::obj_mesh, points, "flat"};
  JobOptions opt;
  EXPECT_THROW(run_job(flat, opt), ValidationError);
  opt.validate_beside = true;
  JobResult r = run_job(flat, opt);
  ASSERT_TRUE(r.pending);
  try {
    r.pending->wait();
    FAIL() << "no error";
  } catch (const ValidationError& e) {
    EXPECT_NE(std::string(e.what()).find("zero-area"), std::string::npos) << e.what();
  }
  // A mesh that is not a valid polygon mesh is checked again on wait(), which names the defect.
  auto bad = std::make_shared<Mesh>(read_document(data("plain-grid.obj")).mesh());
  bad->add_vertex(Mesh::Point(9, 9, 9));
  PendingValidation p(bad, {}, true, "bad");
  try {
    p.wait();
    FAIL() << "no error";
  } catch (const ValidationError& e) {
    EXPECT_NE(std::string(e.what()).find("isolated vertex"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace nurbsub
