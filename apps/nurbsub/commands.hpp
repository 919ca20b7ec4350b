#pragma once
// The subcommands of `nurbsub`, as functions the executable's argument parser calls. Each reads
// its input once through the formats layer and writes through it; `subdivide` runs the library's
// job (nurbsub/pipeline/job.hpp).
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "nurbsub/formats/documents.hpp"
#include "nurbsub/kernel/level.hpp"
#include "nurbsub/mesh/sharp_features.hpp"

namespace nurbsub::cli {

// Where a command reads and writes, and in which formats ("-" is standard input or output).
struct Files {
  std::string input, output;
  std::optional<std::string> input_format;  // --input-format, else --format for an input "-"
  std::optional<std::string> format;        // --format: the output's
  bool force = false;                       // the output may overwrite the input
  bool freeform = false;                    // --freeform
  bool polygon_mesh = false;                // --polygon-mesh
  bool ply_ascii = false;                   // --ply-ascii
  int entity = 0;                           // --entity: of a STEP or IGES input (0: automatic)
  NetPictureOptions picture;                // --isolines, --plain-faces: .svg/.png of a surface or mesh
  int png_width = 1600;                     // --png-width
};

// --degree, --degree-u, --degree-v: for meshes without knot data only; --boundary: the boundary
// rule of a mesh (nullopt: the mesh's own, else boundary_rule_of's default).
struct DegreeArgs {
  std::optional<int> u, v;
  std::optional<BoundaryRule> boundary;
};

struct SubdivideArgs {
  Files files;
  DegreeArgs degree;
  int levels = 1;
  LevelOptions level;
  bool validate = true;
  bool check_self_intersections = false;
  bool timings = false;  // print per-phase times on stderr
  std::optional<double> max_points;
  int threads = 1;
  // --ev-rule: the rule at extraordinary vertices of the quad-mesh path (default: catmull-clark
  // at degree 3, unmodified otherwise).
  std::optional<std::string> ev_rule;
};

struct EvaluateArgs {
  Files files;
  DegreeArgs degree;
  std::vector<Index> samples;  // curves: one number of points; surfaces: one or two
};

struct KnotsArgs {
  Files files;
  std::optional<std::string> from;  // --from ORIGINAL: knot data of ORIGINAL, points of the input
  // --set-interval I J H: the strip through the edge between vertices I and J gets interval H.
  std::vector<std::array<double, 3>> set_intervals;
  DegreeArgs degree;
};

// `analyze`: the subdivision matrix around an EV and its eigen-structure (docs/analysis.md).
struct AnalyzeArgs {
  int degree = 3, valence = 0, rings = 0;  // valence 0: not given
  std::optional<std::string> boundary;     // a boundary vertex under this rule, with `faces`
  int faces = 0;
  std::optional<std::string> ev_rule;
  bool json = false;
  std::optional<std::string> matrix, characteristic_map;  // .mtx; .svg or .obj
};

// `tune`: bounded-curvature multipliers for one degree and valence, or (--table) the whole
// table the quad layer's bounded-curvature rule uses, as C++ source.
struct TuneArgs {
  int degree = 3, valence = 5;
  std::optional<double> gamma;
  bool json = false;
  bool table = false;
  int max_degree = 15, max_valence = 30;
};

int run_analyze(const AnalyzeArgs& a);
int run_tune(const TuneArgs& a);
int run_subdivide(const SubdivideArgs& a);
int run_convert(const Files& f, const DegreeArgs& d);
int run_info(const Files& f, const DegreeArgs& d);
int run_validate(const Files& f, const DegreeArgs& d, bool self_intersections);
int run_evaluate(const EvaluateArgs& a);
int run_knots(const KnotsArgs& a);

}  // namespace nurbsub::cli
