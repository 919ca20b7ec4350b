#include "nurbsub/pipeline/job.hpp"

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
  check_quad_input(in, opt.defaults);
  const ValidationOptions expect = topology_expectations(mesh);
  QuadOptions q;
  q.levels = opt.levels;
  q.degree = quad_degree(mesh, opt.defaults);
  q.boundary = opt.defaults.boundary;  // nullopt: boundary_rule_of the mesh, in the level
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
  // The grid path clamps its open sides: a mesh whose knot data make it a grid surface cannot
  // be asked for another rule (a mesh without knot data under another rule took the quad path).
  if (opt.defaults.boundary && *opt.defaults.boundary != BoundaryRule::clamped && has_knot_data(in.mesh()) &&
      boundary_loop_count(in.mesh()) > 0)
    throw UsageError(in.source + " carries a grid surface's knot data, whose open sides are clamped: the "
                     "boundary rule " + to_string(*opt.defaults.boundary) + " is for meshes without knot "
                     "data or with quad-mesh knot data");
  if (read_sharp_features(in.mesh()).any_sharp())
    throw InputError(in.source + " carries a grid surface's knot data and sharp edges or corners: the "
                     "grid path (tensor-product B-splines) has no creases; give sharp lines as multiple "
                     "knots (zero intervals), or remove the knot data so that the quad-mesh path takes it");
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

void check_resources(const Document& input, const JobOptions& opt) {
  check_resources(input, opt.levels, opt.max_points, opt.defaults);
}

JobResult run_job(Document input, const JobOptions& opt) {
  const std::optional<MeshPath> path =
      input.is_mesh() ? std::optional<MeshPath>(mesh_path(input, opt.defaults)) : std::nullopt;
  check_resources(input, opt.levels, opt.max_points, opt.defaults, path);
  if (input.is_curve()) return curve_job(std::move(input), opt);
  if (input.is_surface()) return surface_job(std::move(input), opt);
  return mesh_job(std::move(input), opt, *path);
}

}  // namespace nurbsub
