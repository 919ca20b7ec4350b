#include "commands.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>

#include "nurbsub/formats/atomic_file.hpp"
#include "nurbsub/formats/cad.hpp"
#include "nurbsub/formats/knot_codec.hpp"
#include "nurbsub/formats/mesh_files.hpp"
#include "nurbsub/kernel/errors.hpp"
#include "nurbsub/kernel/evaluate.hpp"
#include "nurbsub/kernel/numbers.hpp"
#include "nurbsub/mesh/grid_mesh.hpp"
#include "nurbsub/mesh/knot_properties.hpp"
#include "nurbsub/mesh/sample.hpp"
#include "nurbsub/pipeline/job.hpp"
#include "nurbsub/quad/ev_rule.hpp"
#include "nurbsub/quad/quad_level.hpp"
#include "nurbsub/quad/quad_mesh.hpp"
#include "nurbsub/quad/topology.hpp"
#include "nurbsub/validate/validate_mesh.hpp"
#include "messages.hpp"

namespace nurbsub::cli {

namespace {

using Clock = std::chrono::steady_clock;

// Phase times for --timings ("read", "subdivide", "validate", "write": nurbsub-bench reads these
// names) and, on a terminal, a progress line over every phase.
class Phases {
 public:
  explicit Phases(bool progress) : progress_(progress) {}
  ~Phases() { end_progress(); }
  void begin(const std::string& what) {
    if (progress_) show_progress(what);
  }
  void end(const std::string& name) {
    const auto now = Clock::now();
    add(name, std::chrono::duration<double>(now - start_).count());
    start_ = now;
  }
  // A phase that ran beside the others (on a thread of its own): its time, not a step of the
  // sequence.
  void add(const std::string& name, double seconds) {
    times_[name] += seconds;
    order_.push_back(name);
  }
  // Each phase, then the wall time since the program started them (phases that ran beside
  // others are not summed twice).
  void print() {
    std::vector<std::string> seen;
    char line[160];
    for (const auto& n : order_) {
      if (std::find(seen.begin(), seen.end(), n) != seen.end()) continue;
      seen.push_back(n);
      std::snprintf(line, sizeof line, "%-10s %9.3f s", n.c_str(), times_[n]);
      print_line(line);
    }
    std::snprintf(line, sizeof line, "%-10s %9.3f s", "total", std::chrono::duration<double>(Clock::now() - first_).count());
    print_line(line);
    // The resident-set high-water mark of this process image (VmHWM: unlike ru_maxrss, it does
    // not include the memory of the parent that started the program).
    if (std::FILE* f = std::fopen("/proc/self/status", "r")) {
      char text[256];
      long kb = -1;
      while (std::fgets(text, sizeof text, f))
        if (std::sscanf(text, "VmHWM: %ld kB", &kb) == 1) break;
      std::fclose(f);
      if (kb >= 0) {
        std::snprintf(line, sizeof line, "%-10s %9.1f MB", "peak", double(kb) * 1024 / 1e6);
        print_line(line);
      }
    }
  }

 private:
  bool progress_;
  Clock::time_point first_ = Clock::now(), start_ = first_;
  std::map<std::string, double> times_;
  std::vector<std::string> order_;
};

void refuse_overwriting_input(const Files& f) {
  std::error_code ec;
  if (!f.force && f.input != "-" && f.output != "-" && std::filesystem::exists(f.output, ec) &&
      std::filesystem::equivalent(f.input, f.output, ec))
    throw UsageError(f.output + ": the output would overwrite the input; pass --force to allow it");
}

Document read_input(const Files& f) {
  ReadOptions r;
  r.format = f.input_format ? f.input_format : (f.input == "-" ? f.format : std::nullopt);
  r.entity = f.entity;
  return read_document(f.input, r);
}

WriteOptions write_options(const Files& f) {
  WriteOptions w;
  w.format = f.format;
  w.freeform = f.freeform;
  w.polygon_mesh = f.polygon_mesh;
  w.ply_ascii = f.ply_ascii;
  w.picture = f.picture;
  w.png_width = f.png_width;
  return w;
}

// What the default knots do at the sides of a grid mesh without knot data: its periodic
// directions have none, its open ones are clamped. Empty if the mesh is not a grid.
std::string default_sides(const Document& doc) {
  GridTopology g;
  if (doc.grid) {
    g = *doc.grid;
  } else {
    try {
      g = recover_grid(doc.mesh(), stored_orientation(doc.mesh()));
    } catch (const InputError&) {
      return {};
    }
  }
  if (g.periodic_u && g.periodic_v) return "periodic in u and v (a closed grid: no open sides)";
  if (g.periodic_u || g.periodic_v)
    return std::string("periodic in ") + (g.periodic_u ? "u" : "v") + ", clamped open sides in " +
           (g.periodic_u ? "v" : "u");
  return "clamped open sides";
}

// The sharp edges and corners of a mesh, in words ("3 sharp edges (1 infinitely sharp) and 1
// sharp corner"); empty when it has none.
std::string sharp_counts(const Mesh& mesh) {
  const SharpFeatures f = read_sharp_features(mesh);
  long edges = 0, infinite_edges = 0, corners = 0, infinite_corners = 0;
  for (float x : f.edge) {
    edges += x > 0 ? 1 : 0;
    infinite_edges += x >= kInfiniteSharpness ? 1 : 0;
  }
  for (float x : f.vertex) {
    corners += x > 0 ? 1 : 0;
    infinite_corners += x >= kInfiniteSharpness ? 1 : 0;
  }
  auto count = [](long n, long infinite, const char* what) {
    std::string t = std::to_string(n) + " sharp " + what + (n == 1 ? "" : "s");
    if (infinite != n) t += " (" + std::to_string(infinite) + " infinitely sharp)";
    return t;
  };
  std::string out;
  if (edges > 0) out = count(edges, infinite_edges, "edge");
  if (corners > 0) out += (out.empty() ? "" : " and ") + count(corners, infinite_corners, "corner");
  return out;
}

bool has_boundary(const Mesh& mesh) {
  for (auto e : mesh.edges())
    if (mesh.is_boundary(e)) return true;
  return false;
}

// Where the boundary rule of a job on the mesh comes from.
std::string boundary_source(const Mesh& mesh, const MeshDefaults& m) {
  return m.boundary ? "--boundary" : read_sharp_features(mesh).boundary ? "from the file" : "the default; --boundary to change";
}

// The boundary rule a job on the mesh uses (default_boundary_rule: boundary_rule_of, the one
// place that decides it) in words, with what it does and where it comes from:
// "edge-only (boundary edges infinitely sharp; the default, --boundary to change)".
std::string boundary_words(const Mesh& mesh, const MeshDefaults& m) {
  const BoundaryRule rule = default_boundary_rule(mesh, m);
  std::string what;
  switch (rule) {
    case BoundaryRule::clamped: {
      // The intervals a mesh without knot data gets (default_edge_intervals): the (d - 1) / 2
      // strips nearest the boundary are 0, which makes full-multiplicity end knots.
      const int degree = m.degree_u == m.degree_v || stored_degree(mesh) ? quad_degree(mesh, m) : 0;
      if (knot_kind(mesh) == KnotKind::none && degree % 2 == 1 && degree > 1) {
        const int n = (degree - 1) / 2;
        what = n == 1 ? "B-spline ends: interval 0 on the strip nearest the boundary"
                      : "B-spline ends: interval 0 on the " + std::to_string(n) + " strips nearest the boundary";
      } else {
        what = "B-spline ends";
      }
      break;
    }
    case BoundaryRule::edge_only:
      what = "boundary edges infinitely sharp";
      break;
    case BoundaryRule::edge_and_corner:
      what = "boundary edges infinitely sharp, boundary vertices of two edges corners";
      break;
  }
  return to_string(rule) + " (" + what + "; " + boundary_source(mesh, m) + ")";
}

// The defaults the options ask for, before they are checked against the input.
MeshDefaults asked_defaults(const DegreeArgs& d) {
  MeshDefaults m;
  if (d.u) m.degree_u = *d.u;
  if (d.v) m.degree_v = *d.v;
  m.boundary = d.boundary;
  return m;
}

// The degrees for a mesh without knot data. --degree for an input that carries its own knots is
// an error: the file's degrees are the ones used, and silently ignoring the option would mislead.
// `path`: the mesh's path when the caller has it (mesh_path scans the mesh).
MeshDefaults mesh_defaults(const Document& doc, const DegreeArgs& d, bool announce,
                           std::optional<MeshPath> path = std::nullopt) {
  const MeshDefaults m = asked_defaults(d);
  const bool given = d.u || d.v;
  const bool own_knots = !doc.is_mesh() || knot_kind(doc.mesh()) != KnotKind::none;
  if (d.boundary && !doc.is_mesh())
    throw UsageError(doc.source + " holds a " + content_name(doc) + " model, whose knots say what its ends "
                     "are: --boundary is for meshes");
  if (d.boundary && *d.boundary != BoundaryRule::clamped && knot_kind(doc.mesh()) == KnotKind::grid &&
      has_boundary(doc.mesh()))
    throw UsageError(doc.source + " carries a grid surface's knot data, whose open sides are clamped: "
                     "--boundary " + to_string(*d.boundary) + " is for meshes without knot data or with "
                     "quad-mesh knot data");
  if (doc.is_mesh() && (path ? *path : mesh_path(doc.mesh(), m)) == MeshPath::quad) {
    if (given && own_knots)
      throw UsageError(doc.source + " carries its own knot data (degree included): --degree is for meshes "
                       "without knot data");
    if (announce && !own_knots) {
      const Mesh& mesh = doc.mesh();
      const int degree = quad_degree(mesh, m);
      const std::string sharp = sharp_counts(mesh);
      bool grid = false;
      try {
        (void)recover_grid(mesh);
        grid = true;
      } catch (const InputError&) {
      }
      // Why the quad-mesh path: not a grid, or a grid the grid path cannot take (its open
      // sides are clamped, and it has no creases).
      const std::string why = !grid ? "not a grid"
                              : !sharp.empty() ? "a grid with sharp features"
                                               : "a grid, but the grid path's open sides are clamped";
      note(doc.source + " has no knot data: uniform intervals, degree " + std::to_string(degree) +
           (given ? "" : " (the default; --degree to change)") +
           (has_boundary(mesh) ? ", boundary " + boundary_words(mesh, m) : std::string(", closed")) +
           (sharp.empty() ? "" : ", " + sharp) + ", through the quad-mesh path (" + why + ")");
    }
    return m;
  }
  if (given && own_knots)
    throw UsageError(doc.source + " carries its own knot data (" +
                     (doc.is_mesh() ? std::string("degrees included") : std::string("a ") + content_name(doc) + " model") +
                     "): --degree, --degree-u and --degree-v are for meshes without knot data");
  if (announce && !own_knots) {
    const std::string sides = default_sides(doc);
    note(doc.source + " has no knot data: uniform intervals, degree " + std::to_string(m.degree_u) +
         (m.degree_u == m.degree_v ? "" : " x " + std::to_string(m.degree_v)) +
         (given ? "" : " (the default; --degree to change)") + (sides.empty() ? "" : ", " + sides) +
         (doc.is_mesh() && has_boundary(doc.mesh())
              ? " (the boundary rule " + to_string(default_boundary_rule(doc.mesh(), m)) + ": " +
                    boundary_source(doc.mesh(), m) + ")"
              : std::string()));
  }
  return m;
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
  std::printf("%s: degree %d, %s, %ld points, %zu intervals (%ld zero-length; nonzero from %s to %s)\n", name,
              d.degree, ends(d).c_str(), long(d.point_count()), d.intervals.size(), long(zeros),
              shortest(lo).c_str(), shortest(hi).c_str());
  std::printf("%*s  domain [%s, %s], largest interior multiplicity %d\n", int(std::strlen(name)), "",
              shortest(a).c_str(), shortest(b).c_str(), max_interior_multiplicity(d));
}

void print_bounds(const double* coords, std::size_t count, int dim) {
  std::vector<double> lo(std::size_t(dim), INFINITY), hi(std::size_t(dim), -INFINITY);
  for (std::size_t i = 0; i < count; ++i) {
    lo[i % std::size_t(dim)] = std::min(lo[i % std::size_t(dim)], coords[i]);
    hi[i % std::size_t(dim)] = std::max(hi[i % std::size_t(dim)], coords[i]);
  }
  std::printf("bounds:");
  for (int k = 0; k < dim; ++k)
    std::printf(" [%s, %s]", shortest(lo[std::size_t(k)]).c_str(), shortest(hi[std::size_t(k)]).c_str());
  std::printf("\n");
}

void print_surface(const Surface& s) {
  std::printf("type: surface%s, grid %ld x %ld points (u x v), %dD\n", s.rational() ? ", rational" : "",
              long(s.points.nu), long(s.points.nv), s.points.dim);
  print_direction("u", s.u);
  print_direction("v", s.v);
  print_bounds(s.points.coords.data(), s.points.coords.size(), s.points.dim);
}

// Vertices, faces by size, valences, boundary loops and Euler characteristic of any mesh.
void print_mesh_topology(const Mesh& m) {
  std::map<std::size_t, long> sides, valences;
  for (auto f : m.faces()) ++sides[m.valence(f)];
  for (auto v : m.vertices()) ++valences[m.valence(v)];
  std::printf("mesh: %zu vertices, %zu edges, %zu faces (", m.n_vertices(), m.n_edges(), m.n_faces());
  bool first = true;
  for (auto [n, c] : sides) {
    std::printf("%s%ld with %zu sides", first ? "" : ", ", c, n);
    first = false;
  }
  std::printf("), %d boundary loops, Euler characteristic %d\n", boundary_loop_count(m), euler_characteristic(m));
  std::printf("valences:");
  for (auto [n, c] : valences) std::printf(" %zu: %ld", n, c);
  std::printf("\n");
}

// The strips of a quad mesh that carry a new-knot ratio of their own (stored on a halfedge: the
// mesh's knot data, or the --ratio of the run that wrote the file, kept with its direction).
// `hr`: its halfedge_ratios.
long strips_with_own_ratio(const Mesh& mesh, const Strips& s, const std::vector<double>& hr) {
  if (hr.empty()) return 0;
  std::vector<char> seen(std::size_t(s.count), 0);
  long with = 0;
  for (auto e : mesh.edges()) {
    const Index k = s.of_edge[std::size_t(e.idx())];
    if (seen[std::size_t(k)]) continue;
    if (!std::isnan(hr[std::size_t(2 * e.idx())]) || !std::isnan(hr[std::size_t(2 * e.idx() + 1)])) {
      seen[std::size_t(k)] = 1;
      ++with;
    }
  }
  return with;
}

// Strips with a ratio of their own keep it: a file's knot data win over the command line, as
// its degree does. Said, so that a --ratio that some strips do not take is not silent.
void note_own_ratios(const Document& doc, double ratio) {
  const Mesh& mesh = doc.mesh();
  const std::vector<double> hr = halfedge_ratios(mesh);
  if (hr.empty()) return;
  PolyTopology t;
  try {
    t = topology_from_mesh(mesh);
  } catch (const InputError&) {
    return;  // the job names the defect
  }
  const Strips s = find_strips(t);
  const long with = strips_with_own_ratio(mesh, s, hr);
  if (with == 0) return;
  note(doc.source + ": " + std::to_string(with) + " of " + std::to_string(s.count) +
       " strips carry a new-knot ratio of their own (knot data, or the --ratio of the run that wrote "
       "the file) and keep it; " +
       (with == long(s.count) ? std::string("--ratio does not apply to them")
                              : "the other strips split at " + shortest(ratio)));
}

// The knot data of a mesh for the quad-mesh path: degree, rule, strips and their intervals.
void print_quad_knots(const Document& doc, const MeshDefaults& defaults) {
  const Mesh& mesh = doc.mesh();
  const bool own = knot_kind(mesh) == KnotKind::quad;
  const int degree = quad_degree(mesh, defaults);
  const bool clamped = default_boundary_rule(mesh, defaults) == BoundaryRule::clamped;
  if (own)
    std::printf("knots: from the file (quad-mesh knot data, per strip)\n");
  else if (clamped && has_boundary(mesh) && degree % 2 == 1 && degree > 1)
    std::printf("knots: none in the file; defaults: uniform intervals, %s 0 (clamped boundary), degree %d\n",
                degree > 3 ? ("the " + std::to_string((degree - 1) / 2) + " strips nearest the boundary").c_str()
                           : "the strip nearest the boundary",
                degree);
  else
    std::printf("knots: none in the file; defaults: uniform intervals, degree %d\n", degree);
  std::printf("degree: %d%s; rule at extraordinary vertices by default: %s\n", degree,
              stored_degree(mesh) ? " (from the file)" : "", default_ev_rule(degree)->name().c_str());
  PolyTopology t;
  try {
    t = topology_from_mesh(mesh);
  } catch (const InputError& e) {
    std::printf("strips: none (%s)\n", located(doc, e).what());
    return;
  }
  const Strips s = find_strips(t);
  // Without knot data: 1 everywhere, but under clamped the strips along the boundary
  // (default_edge_intervals).
  const std::vector<double> iv = own       ? edge_intervals(mesh)
                                 : clamped ? default_edge_intervals(t, degree)
                                           : std::vector<double>(std::size_t(t.edge_count), 1.0);
  std::map<double, long> by_interval;
  for (Index k = 0; k < s.count; ++k) ++by_interval[iv[std::size_t(s.first_edge[std::size_t(k)])]];
  std::printf("strips: %ld; intervals:", long(s.count));
  bool first = true;
  for (auto [h, n] : by_interval) {
    std::printf("%s %s (%ld strip%s)", first ? "" : ",", shortest(h).c_str(), n, n == 1 ? "" : "s");
    first = false;
  }
  std::printf("\n");
  if (const long with = strips_with_own_ratio(mesh, s, halfedge_ratios(mesh)); with > 0)
    std::printf("ratios: %ld strip%s with a new knot of its own, the others at the midpoint\n", with,
                with == 1 ? "" : "s");
  std::printf("weights: %s\n", vertex_weights(mesh).empty() ? "none (polynomial)" : "per vertex (rational)");
  try {
    (void)read_edge_knots(mesh, t);
  } catch (const InputError& e) {
    std::printf("knot data: not usable for subdivision (%s)\n", located(doc, e).what());
  }
}

// The halfedge from vertex I to vertex J named by --set-interval I J H, and its name for
// messages ("edge I-J"); UsageError for indices out of range or vertices that share no edge.
Mesh::HalfedgeHandle named_edge(const Mesh& mesh, double fi, double fj, std::string& edge) {
  const long vi = std::lround(fi), vj = std::lround(fj);
  const auto n = long(mesh.n_vertices());
  edge = "edge " + std::to_string(vi) + "-" + std::to_string(vj);
  if (vi < 0 || vj < 0 || vi >= n || vj >= n || double(vi) != fi || double(vj) != fj)
    throw UsageError("--set-interval: " + edge + ": vertices are numbered 0 to " + std::to_string(n - 1));
  const auto he = mesh.find_halfedge(Mesh::VertexHandle(int(vi)), Mesh::VertexHandle(int(vj)));
  if (!he.is_valid()) throw UsageError("--set-interval: " + edge + " is not an edge of the mesh");
  return he;
}

// Refuses, as a usage error, a format or command that needs a grid surface for a mesh that takes
// the quad-mesh path (extraordinary vertices, faces that are not quads, quad knot data, sharp
// features, or an open grid whose boundary rule is not clamped).
void refuse_non_grid(const Document& doc, const std::string& what, const MeshDefaults& defaults) {
  if (!doc.is_mesh() || mesh_path(doc.mesh(), defaults) != MeshPath::quad) return;
  const Mesh& mesh = doc.mesh();
  if (knot_kind(mesh) == KnotKind::none && !read_sharp_features(mesh).any_sharp() &&
      mesh_path(mesh, MeshDefaults{defaults.degree_u, defaults.degree_v, BoundaryRule::clamped}) == MeshPath::grid)
    throw UsageError(doc.source + " is a grid mesh without knot data whose boundary rule is " +
                     boundary_words(mesh, defaults) + ": " + what + " needs a grid surface, whose open sides "
                     "are clamped; pass --boundary clamped for that surface (or write the mesh as .obj, .off, "
                     ".om, .ply or .json)");
  throw UsageError(doc.source + " is a mesh that is not a grid (extraordinary vertices, faces that are not quads, "
                   "per-strip knot data or sharp features): " + what + " needs a grid surface; it can be "
                   "subdivided and written as .obj, .off, .om, .ply or .json");
}

// Sample counts as points along each direction: one number for a curve, one or two for a surface.
std::pair<Index, Index> sample_counts(const std::vector<Index>& s, bool curve) {
  if (s.empty()) return {33, 33};
  if (curve && s.size() != 1) throw UsageError("--samples takes one number for a curve (its points)");
  if (s.size() > 2) throw UsageError("--samples takes one or two numbers (points along u and v)");
  return {s[0], s.size() == 2 ? s[1] : s[0]};
}

}  // namespace

int run_subdivide(const SubdivideArgs& a) {
  const bool terminal = stderr_is_terminal();
  Phases ph(terminal);
  refuse_overwriting_input(a.files);
  ph.begin("reading " + a.files.input);
  Document doc = read_input(a.files);
  ph.end("read");
  const WriteOptions w = write_options(a.files);
  const Format out_format = output_format(a.files.output, doc, w);  // refuse before the work

  JobOptions job;
  job.levels = a.levels;
  job.level = a.level;
  job.threads = a.threads;
  const MeshDefaults asked = asked_defaults(a.degree);
  const bool quad_path = doc.is_mesh() && mesh_path(doc, asked) == MeshPath::quad;
  if (quad_path && !is_mesh_format(out_format) && out_format != Format::json)
    refuse_non_grid(doc, std::string(to_string(out_format)) + " output", asked);
  job.defaults = mesh_defaults(doc, a.degree, true, quad_path ? MeshPath::quad : MeshPath::grid);
  if (quad_path) note_own_ratios(doc, a.level.ratio);
  job.validate = a.validate;
  job.check_self_intersections = a.check_self_intersections;
  job.max_points = a.max_points;
  if (a.ev_rule) {
    job.ev_rule = ev_rule_from_string(*a.ev_rule);
    if (!quad_path)
      note(a.files.input + " has no extraordinary vertices (a model or a grid mesh): --ev-rule has no effect");
  }
  job.result_as_mesh = is_mesh_format(out_format);
  // Pictures of a surface or mesh show every level side by side.
  job.keep_surface_levels = out_format == Format::svg || out_format == Format::png;
  job.progress = [&](const char* phase, int level, int levels) {
    if (std::strcmp(phase, "validate") == 0) {
      ph.end("subdivide");
      ph.begin("validating");
    } else {
      ph.begin("subdividing: level " + std::to_string(level + 1) + " of " + std::to_string(levels));
    }
  };
  // A mesh result is validated on a second thread while it is written, and the output replaces
  // the file only once it passed (a failure leaves no file behind, as before).
  job.validate_beside = a.validate;
  JobResult r = run_job(std::move(doc), job);
  ph.end(r.report ? "validate" : "subdivide");
  auto show_notes = [&](const ValidationReport& rep) {
    for (const auto& n : rep.notes)
      if (n.check != kCheckClosed && n.check != kCheckEuler && n.check != kCheckBoundaryLoops)
        note(a.files.output + ": " + n.message);
  };
  if (r.report) show_notes(*r.report);

  WriteOptions wo = w;
  wo.levels = std::move(r.curve_levels);
  wo.surface_levels = std::move(r.surface_levels);
  if (r.pending) {
    ph.begin("validating while writing " + a.files.output);
    wo.before_commit = [&] {
      const ValidationReport& rep = r.pending->wait();
      ph.add("validate", r.pending->seconds());
      show_notes(rep);
    };
  } else {
    ph.begin("writing " + a.files.output);
  }
  write_document(a.files.output, r.result, wo);
  ph.end("write");
  if (a.timings) ph.print();
  return 0;
}

int run_convert(const Files& f, const DegreeArgs& d) {
  refuse_overwriting_input(f);
  Document doc = read_input(f);
  const WriteOptions w = write_options(f);
  const Format out = output_format(f.output, doc, w);
  // A mesh that is not a grid to JSON: the JSON mesh model, knot data as they are.
  const MeshDefaults asked = asked_defaults(d);
  const bool quad_json = doc.is_mesh() && out == Format::json && mesh_path(doc.mesh(), asked) == MeshPath::quad;
  if (doc.is_mesh() && !is_mesh_format(out) && !quad_json) {
    refuse_non_grid(doc, std::string(to_string(out)) + " output", asked);
    // A grid mesh to a model format: its surface, with defaults if it has no knot data.
    const MeshDefaults defaults = mesh_defaults(doc, d, true);
    Document model{doc.format, document_surface(doc, defaults), doc.source};
    write_document(f.output, model, w);
    return 0;
  }
  mesh_defaults(doc, d, false);
  write_document(f.output, doc, w);
  return 0;
}

namespace {

// A STEP or IGES input's entities, one line each, for `info`. Returns false when no entity is to
// be described further: none was chosen with --entity and the file has no single one to read.
bool print_cad_entities(const Files& f, CadFormat format) {
  const std::vector<CadEntity> list = list_cad_entities(f.input, format);
  std::printf("file: %s (%s), %zu curve and surface entities\n", f.input.c_str(),
              format == CadFormat::step ? "STEP" : "IGES", list.size());
  for (const CadEntity& e : list)
    std::printf("entity %d: %s %s: %s%s\n", e.index, e.label.c_str(), e.type.c_str(), e.supported ? "" : "refused: ",
                e.detail.c_str());
  if (f.entity != 0) return true;
  try {
    (void)read_cad_model(f.input, 0, format);
    return true;
  } catch (const InputError& e) {
    std::printf("not described further: %s\n", e.what());
    return false;
  }
}

}  // namespace

int run_info(const Files& f, const DegreeArgs& d) {
  // A STEP or IGES input, by --input-format or by extension: its entities first.
  std::optional<CadFormat> cad = f.input_format ? cad_format_of("x." + *f.input_format) : cad_format_of(f.input);
  if (cad && f.input != "-" && !print_cad_entities(f, *cad)) return 0;
  Document doc = read_input(f);
  std::printf("file: %s (%s)\n", doc.source.c_str(), to_string(doc.format));
  if (doc.is_curve()) {
    const Curve& c = std::get<Curve>(doc.content);
    std::printf("type: curve%s, %ld points, %dD\n", c.rational() ? ", rational" : "", long(c.points.count), c.points.dim);
    print_direction("knots", c.knots);
    print_bounds(c.points.coords.data(), c.points.coords.size(), c.points.dim);
    return 0;
  }
  if (doc.is_surface()) {
    print_surface(std::get<Surface>(doc.content));
    return 0;
  }
  const Mesh& mesh = doc.mesh();
  print_mesh_topology(mesh);
  const MeshDefaults defaults = mesh_defaults(doc, d, false);
  const MeshPath path = mesh_path(mesh, defaults);
  std::printf("boundary rule: %s\n", has_boundary(mesh) ? boundary_words(mesh, defaults).c_str() : "none needed (closed)");
  const std::string sharp = sharp_counts(mesh);
  const SharpFeatures features = read_sharp_features(mesh);
  std::printf("sharp features: %s\n", sharp.empty() ? "none"
                                                    : (sharp + ", creases " + to_string(features.crease_method)).c_str());
  std::printf("path: %s\n", path == MeshPath::quad ? "quad-mesh" : "grid");
  if (path == MeshPath::quad) {
    print_quad_knots(doc, defaults);
    return 0;
  }
  const bool own = has_knot_data(mesh);
  if (own)
    std::printf("knots: from the file\n");
  else {
    const std::string sides = default_sides(doc);
    std::printf("knots: none in the file; defaults: uniform intervals, degree %d x %d%s\n", defaults.degree_u,
                defaults.degree_v, sides.empty() ? "" : (", " + sides).c_str());
  }
  GridTopology g;
  try {
    g = recover_grid(mesh, stored_orientation(mesh));
  } catch (const InputError& e) {
    std::printf("grid: not a structured grid (%s)\n", located(doc, e).what());
    return 0;
  }
  const int origin = g.node(0, 0).idx(), u1 = g.node(1, 0).idx(), v1 = g.node(0, 1).idx();
  std::printf("grid: node (0,0) is vertex %d; u runs from it to vertex %d (node (1,0)), v to vertex %d "
              "(node (0,1))%s\n",
              origin, u1, v1, g.faces_follow_uv ? "; face normals along du x dv" : "; face normals along dv x du");
  print_surface(document_surface(doc, defaults));
  return 0;
}

int run_validate(const Files& f, const DegreeArgs& d, bool self_intersections) {
  Document doc = read_input(f);  // reading checks the knots and points
  if (doc.is_curve()) {
    std::printf("ok   %s: %s\n", doc.source.c_str(), describe(Model(std::get<Curve>(doc.content))).c_str());
    return 0;
  }
  if (doc.is_mesh() && mesh_path(doc.mesh(), asked_defaults(d)) == MeshPath::quad) {
    // A mesh for the quad-mesh path: what subdividing it would check (boundary, strips, knot
    // data, the default rule's valences), then the mesh itself against its own topology.
    const Mesh& mesh = doc.mesh();
    const MeshDefaults defaults = mesh_defaults(doc, d, false, MeshPath::quad);
    check_quad_input(doc, defaults);
    QuadOptions q;
    q.degree = quad_degree(mesh, defaults);
    q.boundary = defaults.boundary;
    // A mesh whose level has walls (a boundary under edge-only or edge-and-corner, sharp
    // features) is planned by subdivide_quad_mesh only (plan_quad_level plans the clamped and
    // closed levels): one level of it checks what subdividing checks.
    const bool walls = (has_boundary(mesh) && default_boundary_rule(mesh, defaults) != BoundaryRule::clamped) ||
                       read_sharp_features(mesh).any_sharp();
    try {
      if (walls) {
        q.levels = 1;
        (void)subdivide_quad_mesh(mesh, q);
      } else {
        (void)plan_quad_level(mesh, q);
      }
    } catch (const InputError& e) {
      throw located(doc, e);
    }
    ValidationOptions v = topology_expectations(mesh);
    v.check_self_intersections = self_intersections;
    bool quads = true;
    for (auto fh : mesh.faces()) quads = quads && mesh.valence(fh) == 4;
    const ValidationReport rep = validate_mesh_faces(mesh, v, quads);
    std::printf("%s", rep.summary().c_str());
    if (!rep.ok()) throw ValidationError(doc.source + ": the mesh failed validation");
    return 0;
  }
  // A mesh file's own knot data (or the defaults) must describe it, and the mesh must be a valid
  // quad mesh whose topology is that of its grid.
  const Surface s = document_surface(doc, mesh_defaults(doc, d, false));
  ValidationOptions v = grid_expectations(s);
  v.check_self_intersections = self_intersections;
  const ValidationReport rep = doc.is_surface() ? validate_mesh(surface_to_mesh(s), v) : validate_mesh(doc.mesh(), v);
  std::printf("%s", rep.summary().c_str());
  if (!rep.ok()) throw ValidationError(doc.source + ": the mesh failed validation");
  return 0;
}

int run_evaluate(const EvaluateArgs& a) {
  refuse_overwriting_input(a.files);
  Document doc = read_input(a.files);
  const std::string out = a.files.output;
  if (doc.is_curve()) {
    const Curve& c = std::get<Curve>(doc.content);
    const auto [n, unused] = sample_counts(a.samples, true);
    (void)unused;
    const std::string ext = a.files.format ? "." + *a.files.format
                                           : out == "-" ? std::string() : std::filesystem::path(out).extension().string();
    if (ext != ".obj" && ext != ".OBJ")
      throw UsageError(out + ": the samples of a curve are written as an OBJ polyline (.obj)");
    if (n < 2) throw UsageError("--samples needs at least 2 points for a curve");
    // n points: over [a, b] inclusive for an open curve, over one period for a periodic one.
    auto [lo, hi] = domain(c.knots);
    const Index steps = c.knots.periodic ? n : n - 1;
    std::string text;
    for (Index i = 0; i < n; ++i) {
      const double t = lo + (hi - lo) * double(i) / double(steps);
      auto p = evaluate(c, std::min(t, hi));
      text += "v";
      for (int k = 0; k < 3; ++k) {
        text += ' ';
        text += shortest(k < int(p.size()) ? p[std::size_t(k)] : 0.0);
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
    write_output(out, text);
    return 0;
  }
  refuse_non_grid(doc, "evaluate (the exact limit surface)", asked_defaults(a.degree));
  const Surface s = document_surface(doc, mesh_defaults(doc, a.degree, true));
  const auto [su, sv] = sample_counts(a.samples, false);
  if (su < 2 || sv < 2) throw UsageError("--samples needs at least 2 points in each direction");
  Document samples{Format::ply, MeshPtr(new Mesh(grid_to_plain_mesh(sample_surface(s, su, sv), s.u.periodic, s.v.periodic))),
                   doc.source};
  WriteOptions w = write_options(a.files);
  if (!is_mesh_format(output_format(out, samples, w)))
    throw UsageError(out + ": the samples of a surface are a mesh: write them as .obj, .off, .om or .ply");
  write_document(out, samples, w);
  return 0;
}

int run_knots(const KnotsArgs& a) {
  refuse_overwriting_input(a.files);
  Document doc = read_input(a.files);
  if (!doc.is_mesh()) throw UsageError(doc.source + ": `knots` works on mesh files (.obj, .off, .om, .ply)");
  Mesh& mesh = *std::get<MeshPtr>(doc.content);
  if (a.from) {
    // The knot data of ORIGINAL on the points of the input: the same vertices, faces that are
    // ORIGINAL's or a triangulation of them (MeshLab triangulates quads on import).
    ReadOptions r;
    Document orig = read_document(*a.from, r);
    if (!orig.is_mesh()) throw UsageError(orig.source + ": --from takes a mesh file");
    Mesh& knots = *std::get<MeshPtr>(orig.content);
    if (knots.n_vertices() != mesh.n_vertices())
      throw InputError(doc.source + ": " + std::to_string(mesh.n_vertices()) + " vertices, " + orig.source +
                       " has " + std::to_string(knots.n_vertices()) + ": not the same mesh");
    for (auto f : mesh.faces()) {
      std::vector<Mesh::VertexHandle> vs(mesh.fv_begin(f), mesh.fv_end(f));
      // Some face of ORIGINAL around the first vertex must hold all of this face's vertices.
      bool inside = false;
      for (auto g : knots.vf_range(vs[0])) {
        std::vector<Mesh::VertexHandle> gs(knots.fv_begin(g), knots.fv_end(g));
        inside = std::all_of(vs.begin(), vs.end(),
                             [&](auto v) { return std::find(gs.begin(), gs.end(), v) != gs.end(); });
        if (inside) break;
      }
      if (!inside)
        throw InputError(located(doc, MeshElementError(MeshElementError::Element::face, f.idx(),
                                                       "face " + std::to_string(f.idx()) + " is not a face of " +
                                                           orig.source + " (nor part of one)")).what());
    }
    for (auto v : knots.vertices()) knots.set_point(v, mesh.point(v));
    if (knot_kind(knots) == KnotKind::none) note(orig.source + " has no knot data: only the points were carried over");
    Document result{orig.format, std::get<MeshPtr>(orig.content), doc.source};
    doc = std::move(result);
  }
  Mesh& target = *std::get<MeshPtr>(doc.content);
  if (!a.set_intervals.empty() && mesh_path(target, asked_defaults(a.degree)) == MeshPath::quad) {
    // A mesh that is not a grid: the strip through each named edge, as quad knot data.
    const MeshDefaults defaults = mesh_defaults(doc, a.degree, true, MeshPath::quad);
    // Knot data make a mesh without a boundary rule of its own clamped (boundary_rule_of): the
    // rule in use now is stored with them, so that the file is subdivided as before.
    SharpFeatures features = read_sharp_features(target);
    if (has_boundary(target) && (!features.boundary || defaults.boundary)) {
      features.boundary = default_boundary_rule(target, defaults);
      write_sharp_features(target, features);
    }
    if (!stored_degree(target)) set_degree(target, quad_degree(target, defaults));
    for (const auto& [fi, fj, h] : a.set_intervals) {
      std::string edge;
      const auto he = named_edge(target, fi, fj, edge);
      if (!std::isfinite(h) || h < 0)
        throw UsageError("--set-interval: " + edge + ": the interval of a strip of a mesh that is not a grid must "
                         "be finite and not negative (0 makes a multiple knot, refused within reach of an "
                         "extraordinary vertex)");
      set_strip_interval(target, target.edge_handle(he), h);
    }
  } else if (!a.set_intervals.empty()) {
    const MeshDefaults defaults = mesh_defaults(doc, a.degree, true);
    Surface s = document_surface(doc, defaults);
    const GridTopology g = recover_grid(target, stored_orientation(target));
    std::vector<std::pair<Index, Index>> node_of(target.n_vertices(), {-1, -1});
    for (Index i = 0; i < g.nu; ++i)
      for (Index j = 0; j < g.nv; ++j) node_of[std::size_t(g.node(i, j).idx())] = {i, j};
    for (const auto& [fi, fj, h] : a.set_intervals) {
      std::string edge;
      (void)named_edge(target, fi, fj, edge);
      if (!std::isfinite(h) || h < 0) throw UsageError("--set-interval: " + edge + ": the interval must be 0 or more");
      const long vi = std::lround(fi), vj = std::lround(fj);
      const auto [ai, aj] = node_of[std::size_t(vi)];
      const auto [bi, bj] = node_of[std::size_t(vj)];
      const bool along_u = aj == bj;
      Direction& d = along_u ? s.u : s.v;
      if (d.degree % 2 == 0)
        throw UsageError("--set-interval: " + edge + " runs along " + (along_u ? "u" : "v") + ", of even degree " +
                         std::to_string(d.degree) + ": its intervals belong to the points, not the edges");
      const Index count = along_u ? g.nu : g.nv;
      const Index a0 = along_u ? ai : aj, b0 = along_u ? bi : bj;
      // The edge from point k to k + 1 (cyclically when periodic).
      const Index k = ((b0 - a0 + count) % count == 1) ? a0 : b0;
      const Index c = d.periodic ? k : k + (d.degree - 1) / 2 + 1;
      d.intervals[std::size_t(c)] = h;
    }
    validate(s, doc.source, true);
    set_knot_data(target, g, s.u, s.v, s.weights);
  }
  write_document(a.files.output, doc, write_options(a.files));
  return 0;
}

}  // namespace nurbsub::cli
