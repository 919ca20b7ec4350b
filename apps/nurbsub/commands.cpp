#include "commands.hpp"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <sstream>

#include "nurbsub/formats/atomic_file.hpp"
#include "nurbsub/kernel/errors.hpp"
#include "nurbsub/kernel/evaluate.hpp"
#include "nurbsub/mesh/grid_mesh.hpp"
#include "nurbsub/mesh/knot_properties.hpp"
#include "nurbsub/formats/mesh_files.hpp"
#include "nurbsub/mesh/sample.hpp"
#include "nurbsub/validate/validate_mesh.hpp"

namespace nurbsub::cli {

namespace {

using Clock = std::chrono::steady_clock;

struct Phases {
  std::vector<std::pair<std::string, double>> times;
  Clock::time_point start = Clock::now();
  void mark(const std::string& name) {
    auto now = Clock::now();
    times.emplace_back(name, std::chrono::duration<double>(now - start).count());
    start = now;
  }
  void print() const {
    double total = 0;
    for (auto& [n, t] : times) {
      std::fprintf(stderr, "%-10s %9.3f s\n", n.c_str(), t);
      total += t;
    }
    std::fprintf(stderr, "%-10s %9.3f s\n", "total", total);
  }
};

bool stderr_is_terminal() { return isatty(STDERR_FILENO) == 1; }

void refuse_overwriting_input(const std::string& in, const std::string& out, bool force) {
  std::error_code ec;
  if (!force && std::filesystem::exists(out, ec) && std::filesystem::equivalent(in, out, ec))
    throw UsageError(out + ": the output would overwrite the input; pass --force to allow it");
}

// What the grid topology of a surface promises its mesh: rectangle, tube or torus.
ValidationOptions expectations(const Surface& s) {
  ValidationOptions v;
  const int periodic = int(s.u.periodic) + int(s.v.periodic);
  v.expect_closed = periodic == 2;
  v.expect_euler = periodic == 0 ? 1 : 0;
  v.expect_boundary_loops = periodic == 0 ? 1 : periodic == 1 ? 2 : 0;
  return v;
}

double available_memory_bytes() {
  long pages = sysconf(_SC_AVPHYS_PAGES), page = sysconf(_SC_PAGESIZE);
  return pages > 0 && page > 0 ? double(pages) * double(page) : 8e9;
}

// Refuses, before allocating, a job whose output would not fit.
void check_resources(const Model& m, int levels, std::optional<double> max_points) {
  double points = 0, dim = 0;
  if (is_curve(m)) {
    const Curve& c = std::get<Curve>(m);
    points = double(c.points.count + c.knots.degree) * std::ldexp(1.0, levels);
    dim = c.points.dim + 1;
  } else {
    const Surface& s = std::get<Surface>(m);
    points = double(s.points.nu + s.u.degree) * double(s.points.nv + s.v.degree) * std::ldexp(1.0, 2 * levels);
    dim = s.points.dim + 1;
  }
  // Working set per output point: the grid, its homogeneous copy and the half-way grid, plus
  // the output mesh (OpenMesh stores about 200 bytes per vertex with its quads).
  const double bytes_per_point = 8 * dim * 3 + 200;
  const double memory = available_memory_bytes();
  const double limit = max_points ? *max_points : memory / bytes_per_point;
  if (points > limit) {
    std::ostringstream msg;
    msg.precision(3);
    msg << levels << " level" << (levels == 1 ? "" : "s") << " would make about " << points
        << " control points (about " << points * bytes_per_point / 1e9 << " GB), above the limit of "
        << limit << " points";
    if (!max_points) msg << " set from the available memory (" << memory / 1e9 << " GB)";
    msg << "; use --max-points to change it";
    throw ResourceError(msg.str());
  }
}

Mesh validated_mesh(const Surface& s, const SubdivideArgs& a, const std::string& what) {
  Mesh mesh = surface_to_mesh(s);
  ValidationOptions v = expectations(s);
  v.check_self_intersections = a.check_self_intersections;
  // grow and filter repeat control points on purpose, which makes zero-area faces.
  v.allow_zero_area = a.level.multiplicity != Multiplicity::preserve;
  ValidationReport r = validate_mesh(mesh, v);
  for (auto& n : r.notes) std::fprintf(stderr, "nurbsub: note: %s: %s\n", what.c_str(), n.message.c_str());
  if (!r.ok()) throw ValidationError(what + ": the subdivided mesh failed validation:\n" + r.summary());
  return mesh;
}

std::string ends(const Direction& d) {
  if (d.periodic) return "periodic";
  auto clamped = [&](bool start) {
    for (int k = 0; k < d.degree; ++k) {
      std::size_t i = start ? std::size_t(k) : d.intervals.size() - 1 - std::size_t(k);
      if (d.intervals[i] != 0) return false;
    }
    return true;
  };
  bool a = clamped(true), b = clamped(false);
  if (a && b) return "open, clamped";
  if (!a && !b) return "open, unclamped";
  return a ? "open, clamped at the start only" : "open, clamped at the end only";
}

void print_direction(const char* name, const Direction& d) {
  double lo = INFINITY, hi = 0;
  Index zeros = 0;
  for (double h : d.intervals) {
    if (h == 0) {
      ++zeros;
      continue;
    }
    lo = std::min(lo, h);
    hi = std::max(hi, h);
  }
  auto [a, b] = domain(d);
  std::printf("%s: degree %d, %s, %ld points, %zu intervals (%ld zero-length; nonzero from %.17g to %.17g)\n",
              name, d.degree, ends(d).c_str(), long(d.point_count()), d.intervals.size(), long(zeros), lo, hi);
  std::printf("%*s  domain [%.17g, %.17g], largest interior multiplicity %d\n", int(std::strlen(name)), "", a, b,
              max_interior_multiplicity(d));
}

void print_bounds(const std::vector<double>& coords, int dim) {
  std::vector<double> lo(std::size_t(dim), INFINITY), hi(std::size_t(dim), -INFINITY);
  for (std::size_t i = 0; i < coords.size(); ++i) {
    lo[i % std::size_t(dim)] = std::min(lo[i % std::size_t(dim)], coords[i]);
    hi[i % std::size_t(dim)] = std::max(hi[i % std::size_t(dim)], coords[i]);
  }
  std::printf("bounds:");
  for (int k = 0; k < dim; ++k) std::printf(" [%.17g, %.17g]", lo[std::size_t(k)], hi[std::size_t(k)]);
  std::printf("\n");
}

}  // namespace

int run_subdivide(const SubdivideArgs& a) {
  Phases ph;
  refuse_overwriting_input(a.input, a.output, a.force);
  if (a.levels < 0) throw UsageError("--levels must be 0 or more");
  Document doc = read_document(a.input, a.read);
  const Format out_format = format_for_output(a.output, doc.format, a.freeform);
  ph.mark("read");
  check_resources(doc.model, a.levels, a.max_points);
  SubdivideOptions opt;
  opt.level = a.level;
  opt.levels = 1;
  opt.threads = a.threads;
  const bool progress = stderr_is_terminal() && a.levels > 1;
  Model result = std::move(doc.model);  // the input is not needed again: no copy
  std::vector<Curve> levels;
  if (is_curve(result)) {
    Curve c = std::move(std::get<Curve>(result));
    validate(c, a.input, a.level.multiplicity != Multiplicity::grow);
    levels.push_back(c);
    for (int l = 0; l < a.levels; ++l) {
      c = subdivide(c, opt);
      opt.level.ratios.clear();
      levels.push_back(c);
    }
    result = std::move(c);
  } else {
    Surface s = std::move(std::get<Surface>(result));
    validate(s, a.input, a.level.multiplicity != Multiplicity::grow);
    for (int l = 0; l < a.levels; ++l) {
      if (progress) std::fprintf(stderr, "\rlevel %d/%d: %ld x %ld points", l + 1, a.levels, long(s.points.nu), long(s.points.nv));
      s = subdivide(s, opt);
    }
    if (progress) std::fprintf(stderr, "\r%60s\r", "");
    result = std::move(s);
  }
  ph.mark("subdivide");
  // The validated mesh is the very mesh a mesh format writes (surface_to_mesh of the result):
  // it is written as it is rather than made a second time. (A unique_ptr: OpenMesh meshes
  // have no move, and the mesh is constructed in place.)
  std::unique_ptr<Mesh> checked;
  if (a.validate && is_surface(result)) {
    checked.reset(new Mesh(validated_mesh(std::get<Surface>(result), a, a.output)));
    ph.mark("validate");
  }
  if (checked && is_mesh_format(out_format))
    write_mesh(a.output, *checked);
  else
    write_document(a.output, out_format, result, levels);
  ph.mark("write");
  if (a.timings) ph.print();
  return 0;
}

int run_convert(const std::string& in, const std::string& out, const ReadOptions& r, bool force, bool freeform) {
  refuse_overwriting_input(in, out, force);
  Document doc = read_document(in, r);
  write_document(out, format_for_output(out, doc.format, freeform), doc.model);
  return 0;
}

int run_info(const std::string& in, const ReadOptions& r) {
  Document doc = read_document(in, r);
  std::printf("file: %s (%s)\n", in.c_str(), to_string(doc.format));
  if (is_curve(doc.model)) {
    const Curve& c = std::get<Curve>(doc.model);
    std::printf("type: curve%s, %ld points, %dD\n", c.rational() ? ", rational" : "", long(c.points.count), c.points.dim);
    print_direction("knots", c.knots);
    print_bounds(c.points.coords, c.points.dim);
  } else {
    const Surface& s = std::get<Surface>(doc.model);
    std::printf("type: surface%s, grid %ld x %ld points (u x v), %dD\n", s.rational() ? ", rational" : "",
                long(s.points.nu), long(s.points.nv), s.points.dim);
    print_direction("u", s.u);
    print_direction("v", s.v);
    print_bounds(s.points.coords, s.points.dim);
  }
  return 0;
}

int run_validate(const std::string& in, const ReadOptions& r, bool self_intersections) {
  Document doc = read_document(in, r);  // reading checks the knots and points
  if (is_curve(doc.model)) {
    std::printf("ok   %s: %s\n", in.c_str(), describe(doc.model).c_str());
    return 0;
  }
  const Surface& s = std::get<Surface>(doc.model);
  ValidationOptions v = expectations(s);
  v.check_self_intersections = self_intersections;
  ValidationReport rep = validate_mesh(surface_to_mesh(s), v);
  std::printf("%s", rep.summary().c_str());
  if (!rep.ok()) throw ValidationError(in + ": the mesh failed validation");
  return 0;
}

int run_evaluate(const std::string& in, const std::string& out, Index su, Index sv, const ReadOptions& r,
                 bool force) {
  refuse_overwriting_input(in, out, force);
  if (su < 2 || sv < 2) throw UsageError("--samples needs at least 2 samples in each direction");
  Document doc = read_document(in, r);
  if (is_curve(doc.model)) {
    // A curve is sampled as an OBJ polyline.
    const Curve& c = std::get<Curve>(doc.model);
    auto [a, b] = domain(c.knots);
    std::string text;
    char buf[64];
    const Index n = c.knots.periodic ? su : su + 1;
    for (Index i = 0; i < n; ++i) {
      double t = a + (b - a) * double(i) / double(su);
      auto p = evaluate(c, std::min(t, b));
      text += "v";
      for (int k = 0; k < 3; ++k) {
        std::snprintf(buf, sizeof buf, " %.17g", k < int(p.size()) ? p[std::size_t(k)] : 0.0);
        text += buf;
      }
      text += "\n";
    }
    text += "l";
    for (Index i = 1; i <= n; ++i) {
      text += ' ';
      text += std::to_string(i);
    }
    if (c.knots.periodic) text += " 1";
    text += "\n";
    write_file_atomic(out, text);
    return 0;
  }
  const Surface& s = std::get<Surface>(doc.model);
  Grid g = sample_surface(s, su, sv);
  write_mesh(out, grid_to_plain_mesh(g, s.u.periodic, s.v.periodic));
  return 0;
}

}  // namespace nurbsub::cli
