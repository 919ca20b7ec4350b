// OpenMesh's CatmullClarkT, and our own mesh-to-mesh path, on the same torus mesh.
// (The mesh headers first: CatmullClarkT.hh relies on them.)
#include "nurbsub/mesh/knot_properties.hpp"
// clang-format off
#include <cstddef>
#include <OpenMesh/Core/System/config.h>
#include <OpenMesh/Tools/Subdivider/Uniform/CatmullClarkT.hh>
// clang-format on

#include <cstdio>
#include <memory>

#include "bench.hpp"
#include "nurbsub/validate/validate_mesh.hpp"
#include "validate/plain_checks.hpp"
#include "cc_match.hpp"

namespace bench {

using namespace nurbsub;

std::string openmesh_version() {
  return "OpenMesh " + std::to_string(OM_GET_VER) + "." + std::to_string(OM_GET_MAJ);
}

// The torus as a mesh: vertex i * n + j, faces (i,j), (i+1,j), (i+1,j+1), (i,j+1) by i then j,
// with the knot properties (uniform, degree 3, periodic both ways).
Mesh torus_mesh(Index n) { return surface_to_mesh(uniform_torus(n)); }

namespace {

Record mesh_record(const char* impl, Index n) {
  Record r;
  r.case_name = "mesh";
  r.impl = impl;
  r.degree = 3;
  r.grid = n;
  r.in_bytes = n * n * 24;
  r.out_points = 4 * n * n;
  r.out_bytes = r.out_points * 24;
  return r;
}

int mesh_trials(Index n) { return n >= 1024 ? 3 : 5; }

}  // namespace

void job_openmesh(Runner& r, Index n) {
  r.mark_baseline();
  const Mesh base = torus_mesh(n);
  Mesh work;
  Record rec = mesh_record("openmesh-cc", n);
  rec.note = "OpenMesh::Subdivider::Uniform::CatmullClarkT<Mesh>: attach, (1), detach";
  r.time(
      rec, mesh_trials(n),
      [&] {
        OpenMesh::Subdivider::Uniform::CatmullClarkT<Mesh> cc;
        cc.attach(work);
        cc(1);
        cc.detach();
      },
      [&] {
        work = Mesh();
        work = base;
      });
  if (!r.checking()) return;
  const Surface s = uniform_torus(n);
  Grid ours = apply_tensor(compile_stencil(plan_level(s.u)), compile_stencil(plan_level(s.v)), s.points);
  bool ok = false;
  r.check("openmesh-cc", "", match_cc(n, ours, cc_mesh_of(work), ok));
  if (!ok) r.fail("OpenMesh CatmullClarkT and nurbsub differ on the torus");
}

// Ours: OpenMesh mesh in, grid recovered with its knot properties, one level, OpenMesh mesh
// out with knot properties (subdivide_mesh). The three steps of the general path
// (mesh_to_surface, subdivide, surface_to_mesh) are also timed alone (variants).
void job_mesh_ours(Runner& r, Index n) {
  r.mark_baseline();
  const Mesh base = torus_mesh(n);
  // OpenMesh meshes have no move assignment (a virtual destructor suppresses it): assigning a
  // returned mesh would copy it. The result is constructed in place instead.
  std::unique_ptr<Mesh> out;
  Record rec = mesh_record("nurbsub", n);
  rec.note = "subdivide_mesh (recover grid + knot properties, one level straight into a new mesh)";
  // The previous result is freed outside the timing, as the peers' are.
  r.time(
      rec, mesh_trials(n),
      [&] { out.reset(new Mesh(subdivide_mesh(base))); },
      [&] { out.reset(); });
  if (r.checking()) {
    const Surface s = uniform_torus(n);
    Grid ours = apply_tensor(compile_stencil(plan_level(s.u)), compile_stencil(plan_level(s.v)), s.points);
    // Our mesh is the grid itself (vertex i * nv + j); compare directly, and the knot data.
    Surface back = mesh_to_surface(*out);
    double d = relative_difference(ours.coords, back.points.coords);
    const bool knots = back.u.intervals == std::vector<double>(std::size_t(2 * n), 0.5) &&
                       back.v.intervals == back.u.intervals && back.u.periodic && back.v.periodic &&
                       back.u.degree == 3;
    r.check("nurbsub", "", format_difference(d) + ", knot properties " + (knots ? "ok" : "WRONG"));
    if (!(d <= 1e-12) || !knots) r.fail("our mesh path: wrong output");
  }
  out.reset();
  // The floor of any mesh-to-mesh path with an OpenMesh result: a mesh of the output's size
  // (4 n^2 vertices, 8 n^2 edges, 4 n^2 faces), its arrays allocated and initialised by one
  // resize and every point written once, with no connectivity computed and no knot property.
  Record fl = rec;
  fl.variant = "floor: output mesh";
  fl.note = "";
  const std::size_t nv = std::size_t(4 * n * n);
  r.time(
      fl, mesh_trials(n),
      [&] {
        out.reset(new Mesh());
        out->resize(nv, 2 * nv, nv);
        for (std::size_t i = 0; i < nv; ++i) out->set_point(Mesh::VertexHandle(int(i)), Mesh::Point(double(i), 0, 0));
      },
      [&] { out.reset(); }, 0, true);
  out.reset();
  // Phases.
  Surface s, t;
  Record a = rec;
  a.variant = "phase: mesh_to_surface";
  a.note = "";
  r.time(a, mesh_trials(n), [&] { s = mesh_to_surface(base); }, {}, 1, true);
  Record b = rec;
  b.variant = "phase: subdivide";
  b.note = "";
  r.time(
      b, mesh_trials(n),
      [&] {
        t = Surface();
        t = subdivide(s);
      },
      {}, 1, true);
  Record c = rec;
  c.variant = "phase: surface_to_mesh";
  c.note = "";
  r.time(c, mesh_trials(n), [&] { out.reset(new Mesh(surface_to_mesh(t))); },
         [&] { out.reset(); }, 0, true);
  // Validating the output mesh: validate_mesh (the plain scan) and the element-by-element path
  // with CGAL's checks that it replaces for valid meshes; both must give the same report.
  ValidationOptions expect;
  expect.expect_closed = true;
  expect.expect_euler = 0;
  expect.expect_boundary_loops = 0;
  ValidationReport plain, cgal;
  Record va = rec;
  va.variant = "validate: validate_mesh";
  va.note = "";
  r.time(va, mesh_trials(n), [&] { plain = validate_mesh(*out, expect); }, {}, 1, true);
  Record vb = rec;
  vb.variant = "validate: CGAL path";
  vb.note = "";
  r.time(vb, mesh_trials(n), [&] { cgal = validate_detail::validate_mesh_reference(*out, expect); }, {}, 1, true);
  if (r.checking()) {
    const bool same = plain.summary() == cgal.summary() && plain.ok();
    r.check("nurbsub", "validate: validate_mesh", same ? "same report as the CGAL path, all checks pass" : "REPORTS DIFFER");
    if (!same) r.fail("validate_mesh and the CGAL path disagree on our output mesh");
  }
}

}  // namespace bench
