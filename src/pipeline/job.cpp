#include "nurbsub/pipeline/job.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <memory>
#include <sstream>
#include <system_error>

#include "nurbsub/formats/knot_codec.hpp"
#include "nurbsub/kernel/errors.hpp"
#include "nurbsub/quad/quad_level.hpp"

namespace nurbsub {

namespace {

double available_memory_bytes() {
  const long pages = sysconf(_SC_AVPHYS_PAGES), page = sysconf(_SC_PAGESIZE);
  return pages > 0 && page > 0 ? double(pages) * double(page) : 8e9;
}

// OpenMesh holds about 200 bytes per vertex of a quad mesh (points, connectivity, status and the
// knot properties); the kernels keep about three arrays of homogeneous points besides.
constexpr double kMeshBytesPerVertex = 200;

// The quad-mesh path's scratch besides the meshes, per output point: a closed mesh's planned
// levels keep two stage buffers of homogeneous points and the level's flat 32-bit topology
// (about 100 bytes); a level with boundary or zero intervals (the charted level) plans whole
// rows (a bound: the 400,000-point cup of docs/quad-meshes.md peaks at 216 MB in all).
constexpr double kQuadBytesPerPoint = 100;
constexpr double kChartedBytesPerPoint = 600;

ValidationError failed_validation(const std::string& source, const ValidationReport& r) {
  return ValidationError("the subdivided mesh of " + source + " failed validation:\n" + r.summary());
}

// With `quads` false, "all quads" failures become notes.
void allow_non_quads(ValidationReport& r, bool quads) {
  if (quads) return;
  for (auto it = r.failures.begin(); it != r.failures.end();)
    if (it->check == kCheckAllQuads) {
      it->message += " (as expected here)";
      r.notes.push_back(std::move(*it));
      it = r.failures.erase(it);
    } else {
      ++it;
    }
}

// Validates the result's mesh now, or starts its validation beside (opt.validate_beside).
// `quads`: whether every face of the result must be a quad (not for even degree around
// extraordinary vertices, whose dual mesh has an n-gon there, nor for a polygon mesh taken
// through zero levels); when not, a face that is not a quad is a note.
void validate_result(JobResult& r, const MeshPtr& mesh, ValidationOptions v, const JobOptions& opt,
                     const std::string& source, bool quads = true) {
  if (!opt.validate) return;
  v.check_self_intersections = opt.check_self_intersections;
  // grow and filter repeat control points on purpose, which makes zero-area faces.
  v.allow_zero_area = may_repeat_points(opt.level.multiplicity);
  if (opt.validate_beside) {
    v.threads = 1;  // the caller's work (the writing) takes the other core
    r.pending = std::make_shared<PendingValidation>(mesh, v, quads, source);
    return;
  }
  if (opt.progress) opt.progress("validate", opt.levels, opt.levels);
  ValidationReport rep = validate_mesh_faces(*mesh, v, quads);
  if (!rep.ok()) throw failed_validation(source, rep);
  r.report = std::move(rep);
}

SubdivideOptions level_options(const JobOptions& opt, int level) {
  SubdivideOptions s;
  s.levels = 1;
  s.level = level == 0 ? opt.level : later_level_options(opt.level);
  s.threads = opt.threads;
  return s;
}

JobResult curve_job(Document in, const JobOptions& opt) {
  JobResult r;
  Curve c = std::move(std::get<Curve>(in.content));
  validate(c, in.source, checks_multiplicity(opt.level.multiplicity));
  r.curve_levels.push_back(c);
  for (int l = 0; l < opt.levels; ++l) {
    if (opt.progress) opt.progress("subdivide", l, opt.levels);
    c = subdivide(c, level_options(opt, l));
    r.curve_levels.push_back(c);
  }
  r.result = Document{in.format, std::move(c), in.source};
  return r;
}

JobResult surface_job(Document in, const JobOptions& opt) {
  JobResult r;
  Surface s = std::move(std::get<Surface>(in.content));
  validate(s, in.source, checks_multiplicity(opt.level.multiplicity));
  const ValidationOptions expect = grid_expectations(s);
  if (opt.keep_surface_levels) r.surface_levels.push_back(s);
  for (int l = 0; l < opt.levels; ++l) {
    if (opt.progress) opt.progress("subdivide", l, opt.levels);
    s = subdivide(s, level_options(opt, l));
    if (opt.keep_surface_levels) r.surface_levels.push_back(s);
  }
  if (!opt.validate && !opt.result_as_mesh) {
    r.result = Document{in.format, std::move(s), in.source};
    return r;
  }
  MeshPtr mesh(new Mesh(surface_to_mesh(s)));
  validate_result(r, mesh, expect, opt, in.source);
  if (opt.result_as_mesh)
    r.result = Document{Format::om, std::move(mesh), in.source};
  else
    r.result = Document{in.format, std::move(s), in.source};
  return r;
}

JobResult quad_job(Document in, const JobOptions& opt) {
  JobResult r;
  const Mesh& mesh = in.mesh();
  if (opt.keep_surface_levels)
    throw UsageError(in.source + ": pictures (.svg, .png) show grid surfaces; a mesh that is not a grid "
                     "is written as .obj, .off, .om, .ply or .json");
  if (opt.level.variant != Variant::three_point || opt.level.multiplicity != Multiplicity::preserve ||
      !opt.level.ratios.empty())
    throw UsageError(in.source + ": --variant, --multiplicity and per-interval ratios apply to grids and "
                     "models; the quad-mesh path (for meshes that are not grids) has one scheme");
  check_quad_input(in);
  const ValidationOptions expect = topology_expectations(mesh);
  QuadOptions q;
  q.levels = opt.levels;
  q.degree = quad_degree(mesh, opt.defaults);
  q.ev_rule = opt.ev_rule;
  q.ratio = opt.level.ratio;
  q.threads = opt.threads;
  bool all_quads = true;
  for (auto f : mesh.faces()) all_quads = all_quads && mesh.valence(f) == 4;
  // The levels run as one call (each level's tables are planned from the last one's topology).
  if (opt.progress) opt.progress("subdivide", 0, opt.levels);
  MeshPtr out;
  try {
    // Built in place: make_shared would copy the result (OpenMesh meshes have no move
    // constructor).
    out.reset(new Mesh(subdivide_quad_mesh(mesh, q)));
  } catch (const InputError& e) {
    throw located(in, e);
  }
  bool evs = false;
  for (auto v : mesh.vertices()) evs = evs || mesh.valence(v) != 4;
  const bool quads = opt.levels == 0 ? all_quads : q.degree % 2 == 1 || (!evs && all_quads);
  validate_result(r, out, expect, opt, in.source, quads);
  r.result = Document{in.format, std::move(out), in.source};
  return r;
}

JobResult mesh_job(Document in, const JobOptions& opt, MeshPath path) {
  if (path == MeshPath::quad) return quad_job(std::move(in), opt);
  JobResult r;
  const ValidationOptions expect = topology_expectations(in.mesh());
  MeshPtr cur = std::get<MeshPtr>(in.content);
  if (opt.keep_surface_levels) r.surface_levels.push_back(document_surface(in, opt.defaults));
  // The grid as reading found it, then as each level made it: recovered at most once.
  std::shared_ptr<const GridTopology> grid = in.grid;
  for (int l = 0; l < opt.levels; ++l) {
    if (opt.progress) opt.progress("subdivide", l, opt.levels);
    try {
      auto next = std::make_shared<GridTopology>();
      cur.reset(new Mesh(subdivide_mesh(*cur, level_options(opt, l), opt.defaults, grid.get(), next.get())));
      grid = std::move(next);
    } catch (const InputError& e) {
      if (l == 0) throw located(in, e);  // the input's own elements: name the file and line
      throw;
    }
    if (opt.keep_surface_levels) r.surface_levels.push_back(mesh_to_surface(*cur, opt.defaults));
  }
  if (opt.levels == 0) {
    // The input as the grid surface it describes: checked as a level would check it.
    (void)document_surface(in, opt.defaults);
  }
  validate_result(r, cur, expect, opt, in.source);
  r.result = Document{in.format, std::move(cur), in.source};
  r.result.grid = std::move(grid);
  return r;
}

// `degree`: of the quad-mesh path (odd: F + chi points, even: the dual's F); 0 when unknown
// (then the larger).
ResourceEstimate estimate(const Document& input, int levels, std::optional<MeshPath> path, int degree) {
  ResourceEstimate e;
  const double growth = std::ldexp(1.0, levels);
  if (input.is_curve()) {
    const Curve& c = std::get<Curve>(input.content);
    e.points = double(c.points.count + c.knots.degree) * growth;
    e.bytes = e.points * 8 * (c.points.dim + 1) * 3;
  } else if (input.is_surface()) {
    const Surface& s = std::get<Surface>(input.content);
    e.points = double(s.points.nu + s.u.degree) * double(s.points.nv + s.v.degree) * growth * growth;
    e.bytes = e.points * (8 * (s.points.dim + 1) * 3 + kMeshBytesPerVertex);
  } else if ((path ? *path : mesh_path(input.mesh())) == MeshPath::quad) {
    // The first level makes a quad of every corner of every face (as many as the halfedges
    // with a face), each later one four of every quad; a closed quad mesh has F + chi vertices
    // (V - E + F = chi and E = 2 F); the even-degree dual mesh has one per quad of the last
    // refinement, as many as the odd degree's faces.
    // With a boundary of B edges a quad mesh has F + chi + B / 2 vertices (4 F = 2 E - B), B
    // doubling each level: an upper bound there, as strips of interval 0 are not split.
    const Mesh& m = input.mesh();
    double corners = 0, boundary = 0;
    for (auto f : m.faces()) corners += double(m.valence(f));
    for (auto edge : m.edges()) boundary += m.is_boundary(edge) ? 1.0 : 0.0;
    const double chi = double(euler_characteristic(m));
    const double faces = levels == 0 ? double(m.n_faces()) : corners * std::ldexp(1.0, 2 * (levels - 1));
    const double odd = faces + chi + boundary * std::ldexp(1.0, levels) / 2, even = faces;
    e.points = levels == 0 ? double(m.n_vertices())
               : degree == 0 ? std::max(odd, even)
                             : degree % 2 == 1 ? odd : even;
    const std::vector<double> intervals = edge_intervals(m);
    const bool charted = boundary > 0 || std::find(intervals.begin(), intervals.end(), 0.0) != intervals.end();
    e.bytes = e.points * (8 * 3 + kMeshBytesPerVertex + (charted ? kChartedBytesPerPoint : kQuadBytesPerPoint)) +
              double(m.n_vertices()) * kMeshBytesPerVertex;
  } else {
    // Each level splits every quad into four: about four times the vertices.
    const Mesh& m = input.mesh();
    e.points = double(m.n_vertices() + m.n_faces() + m.n_edges()) * growth * growth / 4 +
               double(m.n_vertices());
    e.bytes = e.points * (8 * 3 + kMeshBytesPerVertex) + double(m.n_vertices()) * kMeshBytesPerVertex;
  }
  return e;
}

void check(const Document& input, const JobOptions& opt, std::optional<MeshPath> path) {
  if (opt.levels < 0) throw UsageError("the number of levels must be 0 or more");
  const int degree =
      path == MeshPath::quad ? quad_degree(input.mesh(), opt.defaults) : 0;
  const ResourceEstimate e = estimate(input, opt.levels, path, degree);
  const double memory = available_memory_bytes();
  const double bytes_per_point = e.points > 0 ? e.bytes / e.points : 1;
  const double limit = opt.max_points ? *opt.max_points : memory / bytes_per_point;
  if (e.points <= limit) return;
  std::ostringstream msg;
  msg.precision(3);
  msg << opt.levels << " level" << (opt.levels == 1 ? "" : "s") << " would make about " << e.points
      << " control points (about " << e.bytes / 1e9 << " GB), above the limit of " << limit << " points";
  if (!opt.max_points) msg << " set from the available memory (" << memory / 1e9 << " GB)";
  msg << "; use --max-points to change it";
  throw ResourceError(msg.str());
}

}  // namespace

ValidationOptions grid_expectations(const Surface& s) {
  ValidationOptions v;
  const int periodic = int(s.u.periodic) + int(s.v.periodic);
  v.expect_closed = periodic == 2;
  v.expect_euler = periodic == 0 ? 1 : 0;
  v.expect_boundary_loops = periodic == 0 ? 1 : periodic == 1 ? 2 : 0;
  return v;
}

ValidationOptions topology_expectations(const Mesh& input) {
  ValidationOptions v;
  const int loops = boundary_loop_count(input);
  v.expect_closed = loops == 0;
  v.expect_euler = euler_characteristic(input);
  v.expect_boundary_loops = loops;
  return v;
}

ValidationReport validate_mesh_faces(const Mesh& mesh, const ValidationOptions& v, bool quads) {
  ValidationReport r = validate_mesh(mesh, v);
  allow_non_quads(r, quads);
  return r;
}

PendingValidation::PendingValidation(std::shared_ptr<const Mesh> mesh, const ValidationOptions& v,
                                     bool quads, std::string source)
    : mesh_(std::move(mesh)), options_(v), quads_(quads), source_(std::move(source)) {
  try {
    thread_ = std::thread([this] { run(); });
  } catch (const std::system_error&) {
    run();  // no thread to be had (a process at its thread limit): check here, now
  }
}

PendingValidation::~PendingValidation() {
  if (thread_.joinable()) thread_.join();
}

void PendingValidation::run() noexcept {
  const auto t0 = std::chrono::steady_clock::now();
  try {
    report_ = validate_mesh_read_only(*mesh_, options_);
  } catch (...) {
    error_ = std::current_exception();
  }
  seconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

const ValidationReport& PendingValidation::wait() {
  if (thread_.joinable()) thread_.join();
  if (error_) std::rethrow_exception(error_);
  // Not a valid polygon mesh: the element-by-element path names the defects (nothing else reads
  // the mesh now).
  if (!report_) report_ = validate_mesh(*mesh_, options_);
  allow_non_quads(*report_, quads_);
  quads_ = true;  // done once
  if (!report_->ok()) throw failed_validation(source_, *report_);
  return *report_;
}

namespace {

// mesh_path; `grid`, when given, receives the grid of a mesh without knot data that is one.
MeshPath path_of(const Mesh& m, std::shared_ptr<const GridTopology>* grid) {
  switch (knot_kind(m)) {
    case KnotKind::grid:
      return MeshPath::grid;
    case KnotKind::quad:
      return MeshPath::quad;
    case KnotKind::none:
      break;
  }
  // Without knot data: a grid has quads only, valence 4 inside and at most 3 on the boundary
  // (one pass through the halfedge arrays, in memory order), and is one structured grid, which
  // recover_grid decides (a closed mesh of valence 4 can be a torus whose rows do not close).
  std::vector<std::uint8_t> sides(m.n_faces(), 0), edges(m.n_vertices(), 0), open(m.n_vertices(), 0);
  for (std::size_t h = 0; h < m.n_halfedges(); ++h) {
    const Mesh::HalfedgeHandle hh{int(h)};
    const auto f = m.face_handle(hh);
    const auto v = std::size_t(m.to_vertex_handle(hh).idx());
    if (f.is_valid()) {
      auto& n = sides[std::size_t(f.idx())];
      if (++n > 4) return MeshPath::quad;
    } else {
      open[v] = 1;
    }
    if (++edges[v] > 4) return MeshPath::quad;  // (each edge counts once at each end)
  }
  for (std::uint8_t n : sides)
    if (n != 4) return MeshPath::quad;
  for (std::size_t v = 0; v < edges.size(); ++v)
    if (open[v] ? edges[v] > 3 : edges[v] != 4) return MeshPath::quad;
  try {
    GridTopology g = recover_grid(m);
    if (grid) *grid = std::make_shared<const GridTopology>(std::move(g));
  } catch (const InputError&) {
    return MeshPath::quad;
  }
  return MeshPath::grid;
}

}  // namespace

MeshPath mesh_path(const Mesh& m) { return path_of(m, nullptr); }

MeshPath mesh_path(Document& doc) {
  if (doc.grid) return MeshPath::grid;
  return path_of(doc.mesh(), &doc.grid);
}

void check_quad_input(const Document& input) {
  const Mesh& m = input.mesh();
  // An extraordinary vertex on the boundary (a boundary vertex of a quad mesh is regular with
  // 3 edges, or 2 at a corner): named before any work. Extraordinary vertices near the
  // boundary are refused by the level itself, which knows how far its stencils reach.
  for (auto v : m.vertices())
    if (m.is_boundary(v) && m.valence(v) > 3) {
      std::ostringstream msg;
      msg << input.source << ": vertex " << v.idx() << " is extraordinary (" << m.valence(v)
          << " edges) and on the boundary: extraordinary vertices on a boundary are not "
             "covered by the published rules (see docs/quad-meshes.md)";
      if (knot_kind(m) == KnotKind::none) {
        try {
          (void)recover_grid(m);
        } catch (const InputError& g) {
          msg << "; nor is the mesh a structured grid (" << located(input, g).what() << ")";
        }
      }
      throw InputError(msg.str());
    }
}

int quad_degree(const Mesh& mesh, const MeshDefaults& defaults) {
  if (const std::optional<int> d = stored_degree(mesh)) return *d;
  if (defaults.degree_u != defaults.degree_v)
    throw UsageError("a mesh that is not a grid has one degree, not " + std::to_string(defaults.degree_u) +
                     " x " + std::to_string(defaults.degree_v) + " (use --degree)");
  return defaults.degree_u;
}

ResourceEstimate estimate_resources(const Document& input, int levels) {
  // A mesh for the quad-mesh path: its own degree, else the default 3.
  const bool quad = input.is_mesh() && mesh_path(input.mesh()) == MeshPath::quad;
  return estimate(input, levels, std::nullopt, quad ? quad_degree(input.mesh(), MeshDefaults{}) : 0);
}

void check_resources(const Document& input, const JobOptions& opt) {
  check(input, opt, input.is_mesh() ? std::optional<MeshPath>(mesh_path(input.mesh())) : std::nullopt);
}

JobResult run_job(Document input, const JobOptions& opt) {
  const std::optional<MeshPath> path =
      input.is_mesh() ? std::optional<MeshPath>(mesh_path(input)) : std::nullopt;
  check(input, opt, path);
  if (input.is_curve()) return curve_job(std::move(input), opt);
  if (input.is_surface()) return surface_job(std::move(input), opt);
  return mesh_job(std::move(input), opt, *path);
}

}  // namespace nurbsub
