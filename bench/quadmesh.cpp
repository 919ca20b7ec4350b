// The quadmesh case: a closed quad mesh with extraordinary vertices (a cube refined linearly,
// its 8 corners of valence 3), one level through the quad path (src/quad), OpenMesh mesh in
// and out, against OpenMesh's CatmullClarkT, CGAL's CatmullClark_subdivision and OpenSubdiv
// (refine + interpolate) at degree 3 with the catmull-clark rule; degrees 5 and 7 per output
// point; and a torus grid through the quad path against the grid path (subdivide_mesh). Every
// peer's output is checked equal to ours as a point set.
#include "nurbsub/mesh/knot_properties.hpp"
#include "nurbsub/quad/quad_level.hpp"
// After the mesh type: CatmullClarkT's headers need OpenMesh's core headers included first.
#include <OpenMesh/Tools/Subdivider/Uniform/CatmullClarkT.hh>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <memory>
#include <ostream>
#include <unordered_map>

#include "bench.hpp"
#include "quadmesh.hpp"

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wall"
#pragma GCC diagnostic ignored "-Wextra"
#pragma GCC diagnostic ignored "-Wpedantic"
#pragma GCC diagnostic ignored "-Wshadow"
#pragma GCC diagnostic ignored "-Wconversion"
#pragma GCC diagnostic ignored "-Wsign-conversion"
#include <CGAL/Simple_cartesian.h>
#include <CGAL/Subdivision_method_3/subdivision_methods_3.h>
#include <CGAL/Surface_mesh.h>
#include <opensubdiv/far/primvarRefiner.h>
#include <opensubdiv/far/topologyDescriptor.h>
#include <opensubdiv/far/topologyRefinerFactory.h>
#pragma GCC diagnostic pop

namespace bench {

using namespace nurbsub;

namespace {

using P3 = std::array<double, 3>;

// A cube with 6 * 4^levels quads (linear subdivision, no knot data).
Mesh cube_mesh(int levels) {
  std::vector<P3> p;
  for (int i = 0; i < 8; ++i) p.push_back({double(i & 1), double((i >> 1) & 1), double((i >> 2) & 1)});
  const Mesh c = mesh_from_polygons(p, {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}});
  Mesh m = subdivide_quad_mesh(c, {.levels = levels, .degree = 1, .ev_rule = unmodified_rule()});
  remove_quad_knot_data(m);
  return m;
}

// The spinning top of data/make-quad-meshes.py: 2n vertices around, `rings` rings, a pole of
// valence n at each end (the cap rings alternate valence 3 and 4); without its bottom cap and
// pole (`open`), the cup: ring 0 is the boundary.
Mesh top_mesh(int n, int rings, bool open) {
  const int k = 2 * n;
  std::vector<P3> p;
  for (int r = 0; r < rings; ++r)
    for (int i = 0; i < k; ++i) {
      const double a = 2 * 3.141592653589793 * i / k;
      p.push_back({std::cos(a), std::sin(a), r - 0.5 * (rings - 1)});
    }
  auto id = [k](int r, int i) { return r * k + i % k; };
  std::vector<std::vector<int>> f;
  for (int r = 0; r + 1 < rings; ++r)
    for (int i = 0; i < k; ++i) f.push_back({id(r, i), id(r, i + 1), id(r + 1, i + 1), id(r + 1, i)});
  const int bottom = int(p.size());
  if (!open) p.push_back({0, 0, -0.5 * (rings - 1) - 0.8});
  const int top = int(p.size());
  p.push_back({0, 0, 0.5 * (rings - 1) + 0.8});
  for (int i = 0; i < n; ++i) {
    if (!open) f.push_back({bottom, id(0, 2 * i + 2), id(0, 2 * i + 1), id(0, 2 * i)});
    f.push_back({top, id(rings - 1, 2 * i), id(rings - 1, 2 * i + 1), id(rings - 1, 2 * i + 2)});
  }
  return mesh_from_polygons(p, f);
}

std::vector<P3> points_of(const Mesh& m) {
  std::vector<P3> out;
  out.reserve(m.n_vertices());
  for (auto v : m.vertices()) out.push_back({m.point(v)[0], m.point(v)[1], m.point(v)[2]});
  return out;
}

// The largest distance from a point of `a` to its match in `b`, relative to `size`; -1 when the
// sets differ in size or a point has no unique match within tol * size. `b` is hashed on cells
// 64 tolerances wide, so a match can only lie in a neighbouring cell along an axis where the
// point is within one tolerance of its cell's side: most points look in their own cell only.
double set_difference(const std::vector<P3>& a, const std::vector<P3>& b, double size, double tol) {
  if (a.size() != b.size()) return -1;
  const double reach = tol * size, cell = 64 * reach;
  auto key = [](const std::array<std::int64_t, 3>& c) {
    return (c[0] * 73856093) ^ (c[1] * 19349663) ^ (c[2] * 83492791);
  };
  auto cell_of = [&](const P3& p) {
    return std::array<std::int64_t, 3>{std::int64_t(std::floor(p[0] / cell)),
                                       std::int64_t(std::floor(p[1] / cell)),
                                       std::int64_t(std::floor(p[2] / cell))};
  };
  std::unordered_multimap<std::int64_t, std::size_t> grid;
  grid.reserve(b.size());
  for (std::size_t i = 0; i < b.size(); ++i) grid.emplace(key(cell_of(b[i])), i);
  std::vector<char> used(b.size(), 0);
  double worst = 0;
  for (const P3& p : a) {
    const auto c = cell_of(p);
    int lo[3], hi[3];  // the neighbouring cells worth looking in, per axis
    for (int k = 0; k < 3; ++k) {
      const double f = p[std::size_t(k)] - double(c[std::size_t(k)]) * cell;
      lo[k] = f < reach ? -1 : 0;
      hi[k] = f > cell - reach ? 1 : 0;
    }
    double best = 1e300;
    std::size_t bi = 0;
    for (int dx = lo[0]; dx <= hi[0]; ++dx)
      for (int dy = lo[1]; dy <= hi[1]; ++dy)
        for (int dz = lo[2]; dz <= hi[2]; ++dz) {
          auto [first, last] = grid.equal_range(key({c[0] + dx, c[1] + dy, c[2] + dz}));
          for (auto it = first; it != last; ++it) {
            const P3& q = b[it->second];
            const double d = std::sqrt((p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) + (p[2] - q[2]) * (p[2] - q[2]));
            if (d < best) best = d, bi = it->second;
          }
        }
    if (best > reach || used[bi]++) return -1;
    worst = std::max(worst, best / size);
  }
  return worst;
}

Record quad_record(const char* impl, int degree, const Mesh& in, std::size_t out_points) {
  Record r;
  r.case_name = "quadmesh";
  r.impl = impl;
  r.degree = degree;
  r.grid = Index(in.n_faces());
  r.in_bytes = std::int64_t(in.n_vertices() * 24);
  r.out_points = std::int64_t(out_points);
  r.out_bytes = r.out_points * 24;
  r.no_peak = true;  // no child-process peak for this case
  return r;
}

struct OsdVertex {
  double p[3];
  void Clear(void* = nullptr) { p[0] = p[1] = p[2] = 0; }
  void AddWithWeight(const OsdVertex& s, double w) {
    for (int k = 0; k < 3; ++k) p[k] += w * s.p[k];
  }
};

}  // namespace

void job_quadmesh(Runner& r, int cube_levels, Index torus_n, int threads) {
  const Mesh base = cube_mesh(cube_levels);
  // Five trials (and a warm-up) for every implementation: on a machine whose host takes freed
  // memory back, single trials of this size stall now and then on fresh huge pages, and with
  // two of five stalled the median is still one of the other three (docs/quad-meshes.md, "Speed").
  const int trials = 5;
  const std::size_t out_n = base.n_vertices() + base.n_edges() + base.n_faces();
  std::unique_ptr<Mesh> ours;
  std::vector<P3> ours3;
  for (int d : {3, 5, 7}) {
    Record rec = quad_record("nurbsub", d, base, out_n);
    rec.note = "subdivide_quad_mesh, rule " + std::string(d == 3 ? "catmull-clark" : "unmodified");
    r.time(rec, trials, [&] { ours.reset(new Mesh(subdivide_quad_mesh(base, {.levels = 1, .degree = d, .ev_rule = nullptr}))); },
           [&] { ours.reset(); });
    if (d == 3) ours3 = points_of(*ours);
  }
  if (threads > 1) {  // the same level with its rows split among threads
    Record rec = quad_record("nurbsub", 3, base, out_n);
    rec.variant = std::to_string(threads) + " threads";
    rec.threads = threads;
    rec.note = "subdivide_quad_mesh, rule catmull-clark, QuadOptions::threads = " + std::to_string(threads);
    r.time(rec, trials, [&] { ours.reset(new Mesh(subdivide_quad_mesh(base, {.levels = 1, .degree = 3, .ev_rule = nullptr, .ratio = 0.5, .threads = threads}))); },
           [&] { ours.reset(); });
    if (r.checking() && points_of(*ours) != ours3) r.fail("quadmesh: threads change the result");
  }
  ours.reset();
  {  // The floor of any path with an OpenMesh result: a mesh of the output's size, its arrays
     // allocated by one resize and every point written once (no connectivity, no knot data).
    Record rec = quad_record("floor", 3, base, out_n);
    rec.variant = "output mesh";
    rec.note = "Mesh::resize to the output's counts, every point written once";
    const std::size_t faces = 4 * base.n_faces(), edges = 2 * base.n_edges() + 4 * base.n_faces();
    r.time(rec, trials, [&] {
      ours.reset(new Mesh());
      ours->resize(out_n, edges, faces);
      for (std::size_t i = 0; i < out_n; ++i) ours->set_point(Mesh::VertexHandle(int(i)), Mesh::Point(double(i), 0, 0));
    }, [&] { ours.reset(); });
    ours.reset();
  }
  const double size = std::sqrt(3.0);
  auto check = [&](const char* impl, const std::vector<P3>& peer) {
    const double dev = set_difference(ours3, peer, size, 1e-9);
    r.check(impl, "", dev < 0 ? "DIFFERENT" : format_difference(dev));
    if (dev < 0 || dev > 1e-12) r.fail(std::string("quadmesh: ") + impl + " differs from ours");
  };
  {  // OpenMesh
    Mesh om;
    Record rec = quad_record("openmesh-cc", 3, base, out_n);
    rec.note = "OpenMesh::Subdivider::Uniform::CatmullClarkT, one step, in place";
    r.time(rec, trials, [&] {
      OpenMesh::Subdivider::Uniform::CatmullClarkT<Mesh> cc;
      cc.attach(om);
      cc(1);
      cc.detach();
    }, [&] { om = base; });
    if (r.checking()) check("openmesh-cc", points_of(om));
  }
  {  // CGAL
    using K = CGAL::Simple_cartesian<double>;
    using SM = CGAL::Surface_mesh<K::Point_3>;
    SM in, sm;
    for (auto v : base.vertices()) in.add_vertex(K::Point_3(base.point(v)[0], base.point(v)[1], base.point(v)[2]));
    for (auto f : base.faces()) {
      std::vector<SM::Vertex_index> fv;
      for (auto v : base.fv_range(f)) fv.push_back(SM::Vertex_index(std::uint32_t(v.idx())));
      in.add_face(fv);
    }
    Record rec = quad_record("cgal-cc", 3, base, out_n);
    rec.note = "CGAL::Subdivision_method_3::CatmullClark_subdivision, one iteration, Surface_mesh";
    r.time(rec, trials, [&] { CGAL::Subdivision_method_3::CatmullClark_subdivision(sm, CGAL::parameters::number_of_iterations(1)); },
           [&] { sm = in; });
    if (r.checking()) {
      std::vector<P3> pts;
      for (auto v : sm.vertices()) pts.push_back({sm.point(v).x(), sm.point(v).y(), sm.point(v).z()});
      check("cgal-cc", pts);
    }
  }
  {  // OpenSubdiv
    namespace Far = OpenSubdiv::Far;
    namespace Sdc = OpenSubdiv::Sdc;
    std::vector<int> counts, idx;
    for (auto f : base.faces()) {
      counts.push_back(int(base.valence(f)));
      for (auto v : base.fv_range(f)) idx.push_back(v.idx());
    }
    Far::TopologyDescriptor desc;
    desc.numVertices = int(base.n_vertices());
    desc.numFaces = int(base.n_faces());
    desc.numVertsPerFace = counts.data();
    desc.vertIndicesPerFace = idx.data();
    using Factory = Far::TopologyRefinerFactory<Far::TopologyDescriptor>;
    std::vector<OsdVertex> src(base.n_vertices()), dst;
    for (auto v : base.vertices())
      for (int k = 0; k < 3; ++k) src[std::size_t(v.idx())].p[k] = base.point(v)[k];
    std::unique_ptr<Far::TopologyRefiner> refiner;
    Record rec = quad_record("opensubdiv", 3, base, out_n);
    rec.note = "TopologyRefinerFactory::Create + RefineUniform(1) + PrimvarRefinerReal<double>::Interpolate";
    r.time(rec, trials, [&] {
      refiner.reset(Factory::Create(desc, Factory::Options(Sdc::SCHEME_CATMARK, Sdc::Options())));
      refiner->RefineUniform(Far::TopologyRefiner::UniformOptions(1));
      dst.resize(std::size_t(refiner->GetLevel(1).GetNumVertices()));
      OsdVertex* out = dst.data();
      Far::PrimvarRefinerReal<double>(*refiner).Interpolate(1, src.data(), out);
    }, [&] { refiner.reset(); dst = {}; });
    if (r.checking()) {
      std::vector<P3> pts;
      for (const auto& v : dst) pts.push_back({v.p[0], v.p[1], v.p[2]});
      check("opensubdiv", pts);
    }
  }
  {  // A mesh with boundary (the charted level) against a closed one of the same size (the
     // planned level), per output point: a cup and a spinning top.
    const int n = cube_levels <= 2 ? 10 : 100, rings = cube_levels <= 2 ? 30 : 500;
    const Mesh cup = top_mesh(n, rings, true), top = top_mesh(n, rings, false);
    std::unique_ptr<Mesh> a, b;
    Record rc = quad_record("nurbsub", 3, cup, 0);
    rc.variant = "charted (cup)";
    rc.note = "subdivide_quad_mesh on a cup of " + std::to_string(cup.n_faces()) + " quads (boundary, --boundary clamped), rule catmull-clark";
    const QuadOptions clamped{.levels = 1, .degree = 3, .ev_rule = nullptr, .ratio = 0.5, .threads = 1,
                              .boundary = BoundaryRule::clamped};
    Record& timed = r.time(rc, trials, [&] { a.reset(new Mesh(subdivide_quad_mesh(cup, clamped))); });
    if (a) {  // zero strips are not split: fewer output points than the closed mesh's formula
      timed.out_points = std::int64_t(a->n_vertices());
      timed.out_bytes = timed.out_points * 24;
    }
    rc = timed;
    Record rt = quad_record("nurbsub", 3, top, top.n_vertices() + top.n_edges() + top.n_faces());
    rt.variant = "planned (top)";
    rt.note = "subdivide_quad_mesh on a closed spinning top of " + std::to_string(top.n_faces()) + " quads";
    r.time(rt, trials, [&] { b.reset(new Mesh(subdivide_quad_mesh(top, {}))); }, [&] { b.reset(); });
    b.reset();
    if (threads > 1) {
      Record rp = rc;
      rp.variant = "charted (cup), " + std::to_string(threads) + " threads";
      rp.threads = threads;
      rp.note = "the same, QuadOptions::threads = " + std::to_string(threads);
      r.time(rp, trials, [&] { b.reset(new Mesh(subdivide_quad_mesh(cup, {.levels = 1, .degree = 0, .ev_rule = nullptr, .ratio = 0.5, .threads = threads, .boundary = BoundaryRule::clamped}))); });
      if (r.checking() && a && b && points_of(*b) != points_of(*a)) r.fail("quadmesh: threads change the charted level's result");
    }
  }
  {  // A grid through both paths.
    const Mesh g = surface_to_mesh(uniform_torus(torus_n));
    std::unique_ptr<Mesh> a, b;
    Record ra = quad_record("grid path", 3, g, std::size_t(4 * torus_n * torus_n));
    ra.variant = "torus";
    ra.note = "subdivide_mesh on a " + std::to_string(torus_n) + "^2 torus";
    r.time(ra, trials, [&] { a.reset(new Mesh(subdivide_mesh(g))); }, [&] { a.reset(); });
    Record rb = ra;
    rb.impl = "nurbsub";
    rb.note = "subdivide_quad_mesh on the same mesh";
    r.time(rb, trials, [&] { b.reset(new Mesh(subdivide_quad_mesh(g, {.levels = 1, .degree = 3, .ev_rule = nullptr}))); },
           [&] { b.reset(); });
    if (r.checking()) {
      const double dev = set_difference(points_of(*b), points_of(*a), 2.8, 1e-9);
      r.check("nurbsub", "torus", dev < 0 ? "DIFFERENT" : format_difference(dev));
      if (dev < 0 || dev > 1e-15) r.fail("quadmesh: the quad path differs from the grid path on a torus");
    }
  }
}

namespace {

// The quadmesh case's cube with one face removed (one boundary loop, under edge-only) and
// about 1 % of its edges sharp along whole edge loops, as a modeller's crease lines run: every
// other loop infinitely sharp (10), the others semi-sharp (2.5). Loops are walked straight on
// through vertices of valence 4 from edges drawn at random (fixed seed), each stopping at an
// extraordinary vertex, the boundary or an edge already sharp.
Mesh creased_mesh(const Mesh& closed) {
  std::vector<P3> pts = points_of(closed);
  std::vector<std::vector<int>> faces;
  for (auto f : closed.faces()) {
    if (f.idx() == 0) continue;
    std::vector<int> fv;
    for (auto v : closed.fv_range(f)) fv.push_back(v.idx());
    faces.push_back(fv);
  }
  Mesh m = mesh_from_polygons(pts, faces);
  SharpFeatures sf;
  sf.edge.assign(m.n_edges(), 0.0f);
  std::uint64_t seed = 12345;
  auto next = [&seed] { return (seed = seed * 6364136223846793005ull + 1442695040888963407ull) >> 33; };
  std::size_t count = 0;
  for (int loop = 0; count < m.n_edges() / 100; ++loop) {
    auto h = m.halfedge_handle(Mesh::EdgeHandle(int(next() % m.n_edges())), 0);
    const float s = loop % 2 == 0 ? kInfiniteSharpness : 2.5f;
    while (true) {
      float& e = sf.edge[std::size_t(m.edge_handle(h).idx())];
      if (e != 0 || m.is_boundary(m.edge_handle(h))) break;
      e = s;
      ++count;
      const auto b = m.to_vertex_handle(h);
      if (m.valence(b) != 4 || m.is_boundary(b)) break;
      h = m.next_halfedge_handle(m.opposite_halfedge_handle(m.next_halfedge_handle(h)));
    }
  }
  write_sharp_features(m, sf);
  return m;
}

}  // namespace

void job_creased(Runner& r, int cube_levels) {
  const Mesh closed = cube_mesh(cube_levels);
  const Mesh creased = creased_mesh(closed);
  const int trials = 5;
  std::unique_ptr<Mesh> ours, ref;
  const std::size_t out_n = creased.n_vertices() + creased.n_edges() + creased.n_faces();
  Record rec = quad_record("nurbsub", 3, creased, out_n);
  rec.case_name = "creased";
  rec.note = "subdivide_quad_mesh, edge-only boundary, 1 % of edges sharp along loops (half 10, half 2.5)";
  r.time(rec, trials, [&] { ours.reset(new Mesh(subdivide_quad_mesh(creased, {.levels = 1, .degree = 3}))); });
  {  // the closed quadmesh mesh, timed beside it, for the cost per output point
    Record rc = quad_record("nurbsub", 3, closed, closed.n_vertices() + closed.n_edges() + closed.n_faces());
    rc.case_name = "creased";
    rc.variant = "closed";
    rc.note = "subdivide_quad_mesh on the quadmesh case's closed cube";
    r.time(rc, trials, [&] { ref.reset(new Mesh(subdivide_quad_mesh(closed, {.levels = 1, .degree = 3}))); },
           [&] { ref.reset(); });
    ref.reset();
  }
  namespace Far = OpenSubdiv::Far;
  namespace Sdc = OpenSubdiv::Sdc;
  std::vector<int> counts, idx, crease_verts;
  std::vector<float> crease_weights;
  for (auto f : creased.faces()) {
    counts.push_back(int(creased.valence(f)));
    for (auto v : creased.fv_range(f)) idx.push_back(v.idx());
  }
  const SharpFeatures sf = read_sharp_features(creased);
  for (auto e : creased.edges())
    if (sf.edge[std::size_t(e.idx())] > 0) {
      const auto h = creased.halfedge_handle(e, 0);
      crease_verts.push_back(creased.from_vertex_handle(h).idx());
      crease_verts.push_back(creased.to_vertex_handle(h).idx());
      crease_weights.push_back(sf.edge[std::size_t(e.idx())]);
    }
  Far::TopologyDescriptor desc;
  desc.numVertices = int(creased.n_vertices());
  desc.numFaces = int(creased.n_faces());
  desc.numVertsPerFace = counts.data();
  desc.vertIndicesPerFace = idx.data();
  desc.numCreases = int(crease_weights.size());
  desc.creaseVertexIndexPairs = crease_verts.data();
  desc.creaseWeights = crease_weights.data();
  Sdc::Options options;
  options.SetVtxBoundaryInterpolation(Sdc::Options::VTX_BOUNDARY_EDGE_ONLY);
  using Factory = Far::TopologyRefinerFactory<Far::TopologyDescriptor>;
  std::vector<OsdVertex> src(creased.n_vertices()), dst;
  for (auto v : creased.vertices())
    for (int k = 0; k < 3; ++k) src[std::size_t(v.idx())].p[k] = creased.point(v)[k];
  std::unique_ptr<Far::TopologyRefiner> refiner;
  Record ro = quad_record("opensubdiv", 3, creased, out_n);
  ro.case_name = "creased";
  ro.note = "TopologyRefinerFactory::Create (creases, VTX_BOUNDARY_EDGE_ONLY) + RefineUniform(1) + PrimvarRefinerReal<double>::Interpolate";
  r.time(ro, trials, [&] {
    refiner.reset(Factory::Create(desc, Factory::Options(Sdc::SCHEME_CATMARK, options)));
    refiner->RefineUniform(Far::TopologyRefiner::UniformOptions(1));
    dst.resize(std::size_t(refiner->GetLevel(1).GetNumVertices()));
    OsdVertex* out = dst.data();
    Far::PrimvarRefinerReal<double>(*refiner).Interpolate(1, src.data(), out);
  }, [&] { refiner.reset(); });
  if (r.checking() && ours) {
    std::vector<P3> pts;
    for (const auto& v : dst) pts.push_back({v.p[0], v.p[1], v.p[2]});
    const double dev = set_difference(points_of(*ours), pts, std::sqrt(3.0), 1e-9);
    r.check("opensubdiv", "creased", dev < 0 ? "DIFFERENT" : format_difference(dev));
    if (dev < 0 || dev > 1e-12) r.fail("creased: opensubdiv differs from ours");
  }
  // OpenMesh's CatmullClarkT and CGAL's CatmullClark_subdivision have no creases: they do not
  // take this mesh.
}

void report_creased(std::ostream& o, const std::vector<Record>& rs) {
  auto get = [&](const std::string& impl, const std::string& variant) -> const Record* {
    for (const Record& x : rs)
      if (x.case_name == "creased" && x.impl == impl && x.variant == variant) return &x;
    return nullptr;
  };
  const Record* ours = get("nurbsub", "");
  const Record* closed = get("nurbsub", "closed");
  const Record* osd = get("opensubdiv", "");
  if (!ours) return;
  char buf[256];
  o << "\n### creased: the quadmesh cube with a boundary loop and 1 % of its edges sharp (" << ours->grid
    << " quads), one level, degree 3\n\n| impl | out pts | median | ns/pt | check |\n| --- | --- | --- | --- | --- |\n";
  for (const Record& x : rs) {
    if (x.case_name != "creased") continue;
    std::snprintf(buf, sizeof buf, "| %s%s | %lld | %.4g s | %.1f | %s |\n", x.impl.c_str(),
                  x.variant.empty() ? "" : (" (" + x.variant + ")").c_str(), static_cast<long long>(x.out_points),
                  x.median_s, x.median_s / double(x.out_points) * 1e9, x.check.c_str());
    o << buf;
  }
  o << "\nTargets (issue 22):\n";
  if (osd) {
    const double ratio = osd->median_s / ours->median_s;
    std::snprintf(buf, sizeof buf, "- at least 2x faster than opensubdiv: %.2fx (%s)\n", ratio, ratio >= 2 ? "met" : "missed");
    o << buf;
  }
  if (closed) {
    const double ratio = (ours->median_s / double(ours->out_points)) / (closed->median_s / double(closed->out_points));
    std::snprintf(buf, sizeof buf, "- at most 1.2x the closed mesh per output point: %.2fx (%s)\n", ratio, ratio <= 1.2 ? "met" : "missed");
    o << buf;
  }
}

void report_quadmesh(std::ostream& o, const std::vector<Record>& rs) {
  auto get = [&](const std::string& impl, const std::string& variant, int d) -> const Record* {
    for (const Record& x : rs)
      if (x.case_name == "quadmesh" && x.impl == impl && x.variant == variant && x.degree == d) return &x;
    return nullptr;
  };
  const Record* ours = get("nurbsub", "", 3);
  if (!ours) return;
  char buf[256];
  o << "\n### quadmesh: a cube refined linearly (" << ours->grid
    << " quads, 8 extraordinary vertices), one level, OpenMesh mesh in and out\n\n"
    << "| impl | d | out pts | median | ns/pt | peer/ours (d=3) | check |\n| --- | --- | --- | --- | --- | --- | --- |\n";
  for (const Record& x : rs) {
    if (x.case_name != "quadmesh") continue;
    const double ns = x.median_s / double(x.out_points) * 1e9;
    std::snprintf(buf, sizeof buf, "| %s%s | %d | %lld | %.4g s | %.1f | %s | %s |\n", x.impl.c_str(),
                  x.variant.empty() ? "" : (" (" + x.variant + ")").c_str(), x.degree,
                  static_cast<long long>(x.out_points), x.median_s, ns,
                  x.variant.empty() && x.impl != "nurbsub" ? std::to_string(x.median_s / ours->median_s).substr(0, 5).c_str() : "-",
                  x.check.c_str());
    o << buf;
  }
  o << "\nTargets (issue 11):\n";
  const Record* floor = get("floor", "output mesh", 3);
  for (const char* peer : {"openmesh-cc", "cgal-cc", "opensubdiv"})
    if (const Record* p = get(peer, "", 3)) {
      const double ratio = p->median_s / ours->median_s;
      std::snprintf(buf, sizeof buf, "- at least 2x faster than %s: %.2fx (%s)", peer, ratio, ratio >= 2 ? "met" : "missed");
      o << buf;
      if (floor) {
        std::snprintf(buf, sizeof buf, "; the floor of an OpenMesh result allows at most %.2fx", p->median_s / floor->median_s);
        o << buf;
      }
      o << "\n";
    }
  for (int d : {5, 7})
    if (const Record* x = get("nurbsub", "", d)) {
      const double ratio = (x->median_s / double(x->out_points)) / (ours->median_s / double(ours->out_points));
      std::snprintf(buf, sizeof buf, "- degree %d at most 2x degree 3 per output point: %.2fx (%s)\n", d, ratio, ratio <= 2 ? "met" : "missed");
      o << buf;
    }
  for (const Record& x : rs)
    if (x.case_name == "quadmesh" && x.impl == "nurbsub" && x.threads > 1 && x.variant.rfind("charted", 0) != 0)
      for (const char* peer : {"openmesh-cc", "cgal-cc", "opensubdiv"})
        if (const Record* p = get(peer, "", 3)) {
          std::snprintf(buf, sizeof buf, "- with %d threads, against %s (single-threaded): %.2fx\n", x.threads, peer, p->median_s / x.median_s);
          o << buf;
        }
  const Record* cc = get("nurbsub", "charted (cup)", 3);
  const Record* ct = get("nurbsub", "planned (top)", 3);
  if (cc && ct) {
    const double ratio = (cc->median_s / double(cc->out_points)) / (ct->median_s / double(ct->out_points));
    std::snprintf(buf, sizeof buf, "- a mesh with boundary (charted level) at most 3x a closed mesh per output point: %.2fx (%s)\n", ratio, ratio <= 3 ? "met" : "missed");
    o << buf;
    for (const Record& x : rs)
      if (x.case_name == "quadmesh" && x.threads > 1 && x.variant.rfind("charted", 0) == 0) {
        std::snprintf(buf, sizeof buf, "- the charted level with %d threads: %.2fx its single-threaded time\n", x.threads, cc->median_s / x.median_s);
        o << buf;
      }
  }
  const Record* gp = get("grid path", "torus", 3);
  const Record* qp = get("nurbsub", "torus", 3);
  if (gp && qp) {
    const double ratio = qp->median_s / gp->median_s;
    std::snprintf(buf, sizeof buf, "- a grid through the quad path at most 1.5x the grid path: %.2fx (%s)\n", ratio, ratio <= 1.5 ? "met" : "missed");
    o << buf;
  }
}

}  // namespace bench
