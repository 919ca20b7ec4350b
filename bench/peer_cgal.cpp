// CGAL's Catmull-Clark (Subdivision_method_3) on a Surface_mesh of the same torus.
#include <CGAL/Simple_cartesian.h>
#include <CGAL/Subdivision_method_3/subdivision_methods_3.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/version.h>

#include "bench.hpp"
#include "cc_match.hpp"

namespace bench {

using namespace nurbsub;
using Kernel = CGAL::Simple_cartesian<double>;
using SM = CGAL::Surface_mesh<Kernel::Point_3>;

std::string cgal_version() { return std::string("CGAL ") + CGAL_VERSION_STR; }

namespace {
SM torus_sm(Index n) {
  const Surface s = uniform_torus(n);
  SM m;
  m.reserve(SM::size_type(n * n), SM::size_type(2 * n * n), SM::size_type(n * n));
  std::vector<SM::Vertex_index> v;
  for (Index k = 0; k < n * n; ++k) {
    const double* p = s.points.coords.data() + 3 * k;
    v.push_back(m.add_vertex(Kernel::Point_3(p[0], p[1], p[2])));
  }
  auto at = [&](Index i, Index j) { return v[std::size_t(((i + n) % n) * n + (j + n) % n)]; };
  for (Index i = 0; i < n; ++i)
    for (Index j = 0; j < n; ++j) m.add_face(at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1));
  return m;
}
}  // namespace

void job_cgal(Runner& r, Index n) {
  r.mark_baseline();
  const SM base = torus_sm(n);
  SM work;
  Record rec;
  rec.case_name = "mesh";
  rec.impl = "cgal-cc";
  rec.degree = 3;
  rec.grid = n;
  rec.in_bytes = n * n * 24;
  rec.out_points = 4 * n * n;
  rec.out_bytes = rec.out_points * 24;
  rec.note = "CGAL::Subdivision_method_3::CatmullClark_subdivision(Surface_mesh, 1 iteration)";
  r.time(
      rec, n >= 1024 ? 3 : 5,
      [&] { CGAL::Subdivision_method_3::CatmullClark_subdivision(work, CGAL::parameters::number_of_iterations(1)); },
      [&] {
        work = SM();
        work = base;
      });
  if (!r.checking()) return;
  CcMesh c;
  for (auto vd : work.vertices()) {
    if (std::size_t(vd) != c.pos.size()) {
      r.fail("CGAL: vertex indices not dense");
      return;
    }
    const auto& p = work.point(vd);
    c.pos.push_back({p.x(), p.y(), p.z()});
    for (auto w : CGAL::vertices_around_target(work.halfedge(vd), work)) c.nbr.push_back(int(std::size_t(w)));
    c.nbr_start.push_back(int(c.nbr.size()));
  }
  const Surface s = uniform_torus(n);
  Grid ours = apply_tensor(compile_stencil(plan_level(s.u)), compile_stencil(plan_level(s.v)), s.points);
  bool ok = false;
  r.check("cgal-cc", "", match_cc(n, ours, c, ok));
  if (!ok) r.fail("CGAL CatmullClark_subdivision and nurbsub differ on the torus");
}

}  // namespace bench
