// nurbsub: non-uniform B-spline refine-and-smooth subdivision of curves, surfaces and quad-grid
// meshes. Exit codes: 0 success, 1 internal error, 2 usage, 3 bad input, 4 validation failed,
// 5 file I/O, 6 resource limit.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <cstdlib>
#include <new>
#include <string>

#include "commands.hpp"
#include "nurbsub/kernel/errors.hpp"
#include "nurbsub/kernel/memory.hpp"
#include "nurbsub/kernel/version.hpp"

using namespace nurbsub;
using namespace nurbsub::cli;

namespace {

void add_read_options(CLI::App* cmd, ReadOptions& r) {
  cmd->add_option_function<int>(
         "--degree", [&r](int d) { r.degree_u = r.degree_v = d; },
         "Degree in both directions for meshes without knot data (default 3)")
      ->check(CLI::Range(1, kMaxDegree));
  cmd->add_option("--degree-u", r.degree_u, "Degree along u for meshes without knot data")->check(CLI::Range(1, kMaxDegree));
  cmd->add_option("--degree-v", r.degree_v, "Degree along v for meshes without knot data")->check(CLI::Range(1, kMaxDegree));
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

  SubdivideArgs sub;
  std::string multiplicity = "preserve", variant = "three-point";
  auto* s = app.add_subcommand("subdivide", "Subdivide a curve, surface or quad-grid mesh");
  s->add_option("input", sub.input, "Input file (.json, .obj, .off, .om, .ply)")->required();
  s->add_option("-o,--output", sub.output, "Output file; format by extension (.json, .obj, .off, .om, .ply, .svg)")->required();
  s->add_option("-l,--levels", sub.levels, "Number of levels (default 1)")->check(CLI::Range(0, 30));
  s->add_option("-r,--ratio", sub.level.ratio, "Where the new knot sits in each interval, in (0, 1) (default 0.5)")
      ->check(CLI::Validator(
          [](std::string& text) -> std::string {
            try {
              double r = std::stod(text);
              if (r > 0 && r < 1) return {};
            } catch (const std::exception&) {
            }
            return "the ratio must be a number inside (0, 1), got " + text;
          },
          "RATIO in (0, 1)"));
  s->add_option("-m,--multiplicity", multiplicity, "Multiple knots: preserve (default), grow or filter")
      ->check(CLI::IsMember({"preserve", "grow", "filter"}));
  s->add_option("--variant", variant, "Algorithm variant: three-point (default), two-point, in-place, two-stage")
      ->check(CLI::IsMember({"three-point", "two-point", "in-place", "two-stage"}));
  s->add_flag("--no-validate", [&sub](std::int64_t) { sub.validate = false; }, "Skip the CGAL validation of the output mesh");
  s->add_flag("--check-self-intersections", sub.check_self_intersections, "Also check the output for self-intersections");
  s->add_flag("--force", sub.force, "Allow the output to overwrite the input");
  s->add_flag("--freeform", sub.freeform, "Write .obj as OBJ free-form geometry instead of a polygonal mesh");
  s->add_flag("--timings", sub.timings, "Print the time of each phase on stderr");
  s->add_option("-j,--threads", sub.threads,
                "Threads for a surface's levels (default 1; the result is the same for any number)")
      ->check(CLI::Range(1, 256));
  s->add_option_function<double>("--max-points", [&sub](double n) { sub.max_points = n; },
                                 "Refuse jobs above this many output control points (default: from available memory)")
      ->check(CLI::PositiveNumber);
  add_read_options(s, sub.read);

  std::string conv_in, conv_out;
  bool conv_force = false, conv_freeform = false;
  ReadOptions conv_read;
  auto* c = app.add_subcommand("convert", "Convert between formats, keeping the knot data");
  c->add_option("input", conv_in, "Input file")->required();
  c->add_option("output", conv_out, "Output file; format by extension")->required();
  c->add_flag("--force", conv_force, "Allow the output to overwrite the input");
  c->add_flag("--freeform", conv_freeform, "Write .obj as OBJ free-form geometry");
  add_read_options(c, conv_read);

  std::string info_in;
  ReadOptions info_read;
  auto* i = app.add_subcommand("info", "Describe a model: grid, degrees, ends, intervals, multiplicities, bounds");
  i->add_option("input", info_in, "Input file")->required();
  add_read_options(i, info_read);

  std::string val_in;
  bool val_self = false;
  ReadOptions val_read;
  auto* v = app.add_subcommand("validate", "Check a model and its control mesh (CGAL)");
  v->add_option("input", val_in, "Input file")->required();
  v->add_flag("--check-self-intersections", val_self, "Also check for self-intersections");
  add_read_options(v, val_read);

  std::string ev_in, ev_out;
  std::vector<Index> samples{33, 33};
  bool ev_force = false;
  ReadOptions ev_read;
  auto* e = app.add_subcommand("evaluate", "Sample the exact limit curve or surface on a parameter grid");
  e->add_option("input", ev_in, "Input file")->required();
  e->add_option("-o,--output", ev_out, "Output mesh (.ply, .obj, .off, .om; curves: .obj polyline)")->required();
  e->add_option("--samples", samples, "Samples along u and v (default 33 33)")->expected(2);
  e->add_flag("--force", ev_force, "Allow the output to overwrite the input");
  add_read_options(e, ev_read);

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

  try {
    if (*s) {
      sub.level.multiplicity = multiplicity_from_string(multiplicity);
      sub.level.variant = variant_from_string(variant);
      return run_subdivide(sub);
    }
    if (*c) return run_convert(conv_in, conv_out, conv_read, conv_force, conv_freeform);
    if (*i) return run_info(info_in, info_read);
    if (*v) return run_validate(val_in, val_read, val_self);
    if (*e) return run_evaluate(ev_in, ev_out, samples[0], samples[1], ev_read, ev_force);
  } catch (const Error& err) {
    std::fprintf(stderr, "nurbsub: error: %s\n", err.what());
    return err.exit_code();
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "nurbsub: error: out of memory\n");
    return int(ErrorKind::resource);
  } catch (const std::exception& err) {
    std::fprintf(stderr, "nurbsub: internal error: %s\n", err.what());
    return 1;
  }
  return 0;
}
