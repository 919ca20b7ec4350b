// nurbsub: non-uniform B-spline refine-and-smooth subdivision of curves, surfaces and quad-grid
// meshes. Exit codes: 0 success, 1 internal error, 2 usage, 3 bad input, 4 validation failed,
// 5 file I/O, 6 resource limit.
#include <CLI/CLI.hpp>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <memory>
#include <optional>
#include <new>
#include <string>
#include <utility>
#include <vector>

#include "commands.hpp"
#include "messages.hpp"
#include "nurbsub/formats/atomic_file.hpp"
#include "nurbsub/kernel/errors.hpp"
#include "nurbsub/kernel/memory.hpp"
#include "nurbsub/kernel/version.hpp"

using namespace nurbsub;
using namespace nurbsub::cli;

namespace {

// Validators that state the allowed values in words: CLI11's Range prints its bounds with "%f"
// (DBL_MAX as 310 digits, 0 as 0.000000). CLI11 puts the option's name in front of the message.
std::optional<double> parse_number(const std::string& text) {
  char* end = nullptr;
  errno = 0;
  const double x = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size() || errno == ERANGE || !std::isfinite(x)) return std::nullopt;
  return x;
}

// A whole number from lo to hi.
CLI::Validator whole_number(long lo, long hi) {
  const std::string range = std::to_string(lo) + " to " + std::to_string(hi);
  return CLI::Validator(
      [lo, hi, range](std::string& text) -> std::string {
        const std::optional<double> x = parse_number(text);
        if (x && *x == std::floor(*x) && *x >= double(lo) && *x <= double(hi)) return {};
        return "must be a whole number from " + range + ", got " + text;
      },
      "from " + range);
}

// A number greater than 0.
CLI::Validator positive_number() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        const std::optional<double> x = parse_number(text);
        if (x && *x > 0) return {};
        return "must be a number greater than 0, got " + text;
      },
      "greater than 0");
}

// A number strictly between 0 and 1.
CLI::Validator fraction() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        const std::optional<double> x = parse_number(text);
        if (x && *x > 0 && *x < 1) return {};
        return "must be a number between 0 and 1 (both excluded), got " + text;
      },
      "between 0 and 1");
}

void add_degree_options(CLI::App* cmd, DegreeArgs& d) {
  cmd->add_option_function<int>(
         "--degree", [&d](int x) { d.u = d.v = x; },
         "Degree in both directions, for meshes without knot data (default 3)")
      ->check(whole_number(1, kMaxDegree));
  cmd->add_option_function<int>("--degree-u", [&d](int x) { d.u = x; }, "Degree along u, for meshes without knot data")
      ->check(whole_number(1, kMaxDegree));
  cmd->add_option_function<int>("--degree-v", [&d](int x) { d.v = x; }, "Degree along v, for meshes without knot data")
      ->check(whole_number(1, kMaxDegree));
  cmd->add_option_function<std::string>(
         "--boundary", [&d](const std::string& x) { d.boundary = boundary_rule_from_string(x); },
         "Meshes: how an open boundary is subdivided, clamped (B-spline ends, as the grid path's tensor "
         "products), edge-only (boundary edges infinitely sharp, as OpenSubdiv, Blender and MeshLab) or "
         "edge-and-corner (and every boundary vertex of two edges a corner) (default: the mesh's own, else "
         "edge-only for a mesh without knot data at an odd degree, else clamped)")
      ->check(CLI::IsMember({"clamped", "edge-only", "edge-and-corner"}));
}

const char* kFormats = "json, obj, off, om, ply, svg, png, step or iges";

void add_format_options(CLI::App* cmd, Files& f, bool output) {
  if (output)
    cmd->add_option_function<std::string>("--format", [&f](const std::string& x) { f.format = x; },
                                          std::string("Output format (") + kFormats +
                                              "); needed for -o -, otherwise it overrides the extension");
  cmd->add_option_function<std::string>("--input-format", [&f](const std::string& x) { f.input_format = x; },
                                        "Input format (json, obj, off, om, ply, step, iges); needed for standard input (-) "
                                        "unless --format names it");
  if (output) cmd->add_flag("--force", f.force, "Allow the output to overwrite the input");
  cmd->add_option("--entity", f.entity,
                  "STEP or IGES input: the curve or surface entity to read, as `nurbsub info` numbers them "
                  "(default: the file's only B-spline surface, else its only B-spline curve)")
      ->check(whole_number(1, 1 << 30));
}

// Pictures (.svg, .png) of surfaces and meshes.
void add_picture_options(CLI::App* cmd, Files& f) {
  cmd->add_option("--isolines", f.picture.isolines,
                  "Picture of a surface or mesh: draw this many isolines of the exact surface per direction "
                  "over every level (default 0)")
      ->check(whole_number(0, 1000));
  cmd->add_flag("--plain-faces", [&f](std::int64_t) { f.picture.colour_by_interval = false; },
                "Picture of a surface or mesh: grey faces instead of colours by knot-interval area");
  cmd->add_option("--png-width", f.png_width, "Width of a .png picture in pixels (default 1600)")
      ->check(whole_number(16, 16384));
}

void add_obj_options(CLI::App* cmd, Files& f) {
  cmd->add_flag("--freeform", f.freeform, "A mesh to .obj: write its grid surface as OBJ free-form geometry");
  cmd->add_flag("--ply-ascii", f.ply_ascii, "A mesh to .ply: write ASCII instead of binary little-endian");
  cmd->add_flag("--polygon-mesh", f.polygon_mesh,
                "A surface model to .obj: write its control net as a polygon mesh (default: OBJ free-form)");
}

// A subcommand: its options (bound to arguments it owns) and what runs once they are parsed.
struct Command {
  CLI::App* app;
  std::function<int()> run;
};

Command add_subdivide(CLI::App& app) {
  auto a = std::make_shared<SubdivideArgs>();
  auto policy = std::make_shared<std::pair<std::string, std::string>>("preserve", "three-point");
  SubdivideArgs* p = a.get();
  auto* s = app.add_subcommand("subdivide", "Subdivide a curve, surface, grid mesh or quad/polygon mesh (closed or with boundary)");
  s->add_option("input", p->files.input, "Input file (.json, .obj, .off, .om, .ply, .step/.stp, .iges/.igs; - for standard input)")->required();
  s->add_option("-o,--output", p->files.output,
                "Output file; format by extension (.json, .obj, .off, .om, .ply, .svg, .png, .step/.stp, .iges/.igs; - for standard output)")
      ->required();
  s->add_option("-l,--levels", p->levels, "Number of levels (default 1)")->check(whole_number(0, 30));
  s->add_option("-r,--ratio", p->level.ratio, "Where the new knot sits in each interval, in (0, 1) (default 0.5)")
      ->check(fraction());
  s->add_option("-m,--multiplicity", policy->first, "Multiple knots: preserve (default), grow or filter")
      ->check(CLI::IsMember({"preserve", "grow", "filter"}));
  s->add_option("--variant", policy->second, "Algorithm variant: three-point (default), two-point, in-place, two-stage")
      ->check(CLI::IsMember({"three-point", "two-point", "in-place", "two-stage"}));
  s->add_flag("--no-validate", [p](std::int64_t) { p->validate = false; }, "Skip the CGAL validation of the output mesh");
  s->add_flag("--check-self-intersections", p->check_self_intersections, "Also check the output for self-intersections");
  s->add_flag("--timings", p->timings, "Print the time of each phase on stderr");
  s->add_option("-j,--threads", p->threads,
                "Threads for the levels of a surface or a mesh that is not a grid (default 1; the result is the same for any number)")
      ->check(whole_number(1, 256));
  s->add_option_function<double>("--max-points", [p](double n) { p->max_points = n; },
                                 "Refuse jobs above this many output control points (default: from available memory)")
      ->check(positive_number());
  s->add_option_function<std::string>(
      "--ev-rule", [p](const std::string& x) { p->ev_rule = x; },
      "Meshes that are not grids: the rule at extraordinary vertices, unmodified, catmull-clark or "
      "bounded-curvature (default: catmull-clark at degree 3, unmodified otherwise)");
  add_format_options(s, p->files, true);
  add_obj_options(s, p->files);
  add_picture_options(s, p->files);
  add_degree_options(s, p->degree);
  return {s, [a, policy] {
            a->level.multiplicity = multiplicity_from_string(policy->first);
            a->level.variant = variant_from_string(policy->second);
            return run_subdivide(*a);
          }};
}

Command add_convert(CLI::App& app) {
  auto f = std::make_shared<Files>();
  auto d = std::make_shared<DegreeArgs>();
  auto* c = app.add_subcommand("convert", "Convert between formats, keeping the knot data");
  c->add_option("input", f->input, "Input file (- for standard input)")->required();
  c->add_option("output", f->output, "Output file; format by extension (- for standard output)")->required();
  add_format_options(c, *f, true);
  add_obj_options(c, *f);
  add_picture_options(c, *f);
  add_degree_options(c, *d);
  return {c, [f, d] { return run_convert(*f, *d); }};
}

Command add_info(CLI::App& app) {
  auto f = std::make_shared<Files>();
  auto d = std::make_shared<DegreeArgs>();
  auto* i = app.add_subcommand("info", "Describe a file: mesh topology, grid, knots and where they came from, bounds");
  i->add_option("input", f->input, "Input file (- for standard input)")->required();
  add_format_options(i, *f, false);
  add_degree_options(i, *d);
  return {i, [f, d] { return run_info(*f, *d); }};
}

Command add_validate(CLI::App& app) {
  auto f = std::make_shared<Files>();
  auto d = std::make_shared<DegreeArgs>();
  auto self = std::make_shared<bool>(false);
  auto* v = app.add_subcommand("validate", "Check a model and its control mesh (CGAL)");
  v->add_option("input", f->input, "Input file (- for standard input)")->required();
  v->add_flag("--check-self-intersections", *self, "Also check for self-intersections");
  add_format_options(v, *f, false);
  add_degree_options(v, *d);
  return {v, [f, d, self] { return run_validate(*f, *d, *self); }};
}

Command add_evaluate(CLI::App& app) {
  auto a = std::make_shared<EvaluateArgs>();
  auto* e = app.add_subcommand("evaluate", "Sample the exact limit curve or surface");
  e->add_option("input", a->files.input, "Input file (- for standard input)")->required();
  e->add_option("-o,--output", a->files.output,
                "Output: a curve's samples as an .obj polyline, a surface's as a mesh (.obj, .off, .om, .ply)")
      ->required();
  e->add_option("--samples", a->samples,
                "Number of points: one for a curve, one or two (along u and v) for a surface (default 33)")
      ->expected(1, 2)
      ->check(whole_number(2, 1000000));
  add_format_options(e, a->files, true);
  add_degree_options(e, a->degree);
  return {e, [a] { return run_evaluate(*a); }};
}

Command add_knots(CLI::App& app) {
  auto a = std::make_shared<KnotsArgs>();
  auto values = std::make_shared<std::vector<double>>();
  KnotsArgs* p = a.get();
  auto* k = app.add_subcommand("knots", "Re-attach or edit the knot data of a mesh");
  k->add_option("input", p->files.input, "Mesh file (with --from: the edited mesh, whose points are kept)")->required();
  k->add_option("-o,--output", p->files.output, "Output mesh file")->required();
  k->add_option_function<std::string>("--from", [p](const std::string& x) { p->from = x; },
                                       "Take the knot data from this mesh (same vertices and faces; a "
                                       "triangulation of its faces is accepted)");
  k->add_option("--set-interval", *values,
                "I J H: the strip of quads through the edge between vertices I and J gets knot interval H "
                "(0 makes a multiple knot); repeatable")
      ->expected(3)
      ->allow_extra_args(false)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  add_format_options(k, p->files, true);
  add_degree_options(k, p->degree);
  return {k, [a, values] {
            const std::vector<double>& v = *values;
            for (std::size_t n = 0; n + 2 < v.size(); n += 3) a->set_intervals.push_back({v[n], v[n + 1], v[n + 2]});
            if (!a->from && a->set_intervals.empty())
              throw UsageError("knots: nothing to do: give --from ORIGINAL and/or --set-interval I J H");
            return run_knots(*a);
          }};
}

Command add_analyze(CLI::App& app) {
  auto a = std::make_shared<AnalyzeArgs>();
  AnalyzeArgs* p = a.get();
  auto* an = app.add_subcommand("analyze", "Subdivision matrix around an extraordinary vertex of valence N: "
                                           "eigenvalues, lambda, mu0, mu2, limit stencil, characteristic map; "
                                           "or (--boundary, --faces) around a boundary vertex: its eigenvalues");
  an->add_option("--degree", p->degree, "Degree (odd: the per-face rules; even: the uniform dual scheme)")
      ->required()
      ->check(whole_number(2, kMaxDegree));
  auto* valence = an->add_option("--valence", p->valence,
                                 "Valence of the extraordinary vertex (3 .. 64; required unless --boundary)")
                       ->check(whole_number(3, 64));
  auto* boundary = an->add_option_function<std::string>(
                         "--boundary", [p](const std::string& x) { p->boundary = x; },
                         "A boundary vertex (with --faces) under this rule: edge-only, edge-and-corner")
                       ->check(CLI::IsMember({"edge-only", "edge-and-corner"}));
  auto* faces = an->add_option("--faces", p->faces, "--boundary: faces at the boundary vertex (1 .. 64; 2 is regular)")
                    ->check(whole_number(1, 64));
  boundary->needs(faces);
  faces->needs(boundary);
  valence->excludes(boundary);
  an->add_option_function<std::string>("--ev-rule", [p](const std::string& x) { p->ev_rule = x; },
                                       "Rule at the EV: unmodified, catmull-clark, bounded-curvature "
                                       "(default: catmull-clark at degree 3, unmodified otherwise)");
  an->add_option("--rings", p->rings, "Rings of the neighbourhood (default: the smallest invariant one)")
      ->check(whole_number(1, 16));
  an->add_flag("--json", p->json, "Print one JSON object on standard output");
  an->add_option_function<std::string>("--matrix", [p](const std::string& x) { p->matrix = x; },
                                       "Write the matrix in MatrixMarket form (.mtx)");
  an->add_option_function<std::string>("--characteristic-map", [p](const std::string& x) { p->characteristic_map = x; },
                                       "Write the characteristic map's control net (.svg picture or .obj mesh)");
  return {an, [a] { return run_analyze(*a); }};
}

Command add_tune(CLI::App& app) {
  auto a = std::make_shared<TuneArgs>();
  TuneArgs* p = a.get();
  auto* tu = app.add_subcommand("tune", "Bounded-curvature multipliers alpha, beta, gamma (zeta at valence 3) "
                                        "giving lambda^2 = mu0 = mu2");
  tu->add_option("--degree", p->degree, "Odd degree")->check(whole_number(3, kMaxDegree));
  tu->add_option("--valence", p->valence, "Valence (3 .. 64)")->check(whole_number(3, 64));
  tu->add_option_function<double>("--gamma", [p](double g) { p->gamma = g; },
                                  "Fix gamma (default: the criterion beta = gamma)")
      ->check(positive_number());
  tu->add_flag("--json", p->json, "Print one JSON object on standard output");
  tu->add_flag("--table", p->table,
               "Print the multiplier table for odd degrees 3 .. --max-degree and valences 3 .. "
               "--max-valence as C++ source (src/quad/bounded_curvature_table.inc)");
  tu->add_option("--max-degree", p->max_degree, "--table: largest degree (default 15)")->check(whole_number(3, 63));
  tu->add_option("--max-valence", p->max_valence, "--table: largest valence (default 30)")->check(whole_number(3, 64));
  return {tu, [a, tu] {
            if (!a->table && (tu->count("--degree") == 0 || tu->count("--valence") == 0))
              throw UsageError("tune: give --degree D and --valence N (or --table)");
            return run_tune(*a);
          }};
}

// A mistyped subcommand: the word that was not recognised (CLI11 would call it an unexpected
// positional argument). False if there is none.
bool refuse_unknown_subcommand(const CLI::App& app, int argc, char** argv) {
  if (argc < 2 || argv[1][0] == '-') return false;
  const std::string word = argv[1];
  std::string names;
  for (const auto* sc : app.get_subcommands({})) {
    if (sc->get_name() == word) return false;
    names += (names.empty() ? "" : ", ") + sc->get_name();
  }
  print_error("unknown subcommand '" + word + "' (the subcommands are " + names + "; see nurbsub --help)");
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"nurbsub: non-uniform B-spline subdivision (Cashman, Dodgson and Sabin's refine and smooth)"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "nurbsub " NURBSUB_VERSION_STRING);
  app.fallthrough();  // so that --huge-pages may also follow the subcommand
  bool huge = false;
  app.add_flag("--huge-pages", huge,
               "Ask for transparent huge pages for large arrays (off by default in the CLI: on "
               "virtual machines that hand freed memory back to their host, a one-shot run is "
               "faster without; NURBSUB_HUGE_PAGES=1 or 0 sets it too)");
  const std::vector<Command> commands = {add_subdivide(app), add_convert(app),  add_info(app),
                                         add_validate(app),  add_evaluate(app), add_knots(app),
                                         add_analyze(app),   add_tune(app)};
  if (refuse_unknown_subcommand(app, argc, argv)) return int(ErrorKind::usage);

  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& ok) {
    return app.exit(ok);
  } catch (const CLI::ParseError& err) {
    app.exit(err);
    return int(ErrorKind::usage);
  }

  // A run of the CLI is one process that touches its large arrays once: see memory.hpp.
  if (huge)
    set_huge_pages(true);
  else if (!std::getenv("NURBSUB_HUGE_PAGES"))
    set_huge_pages(false);
  remove_temporaries_on_signals();

  try {
    for (const Command& c : commands)
      if (*c.app) return c.run();
  } catch (const Error& err) {
    print_error(err.what());
    return err.exit_code();
  } catch (const std::bad_alloc&) {
    print_error("out of memory");
    return int(ErrorKind::resource);
  } catch (const std::exception& err) {
    print_line(std::string("nurbsub: internal error: ") + err.what());
    return 1;
  }
  return 0;
}
