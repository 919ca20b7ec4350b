#pragma once
// One level of refine-and-smooth subdivision planned from knots alone: the stages (weight tables)
// that turn the control points on `input` into those on `output`, for any point type.
#include <Eigen/SparseCore>
#include <functional>
#include <vector>

#include "nurbsub/kernel/knots.hpp"
#include "nurbsub/kernel/stage.hpp"

namespace nurbsub {

enum class Multiplicity {
  preserve,  // zero-length intervals get no new knot: every multiplicity is kept (default)
  grow,      // the paper's plain algorithm: every interval gets a knot, multiplicity m -> 2m - 1
  filter,    // grow, then drop repeated control points so that no multiplicity exceeds d
};
enum class Variant {
  three_point,  // Figure 3 of the paper
  two_point,    // Section 3.1: odd degree by three two-point averages (even degree: as Figure 3)
  in_place,     // Section 3.2: every stage in one array
  two_stage,    // Section 3.3: even degree through half-way points (odd degree: as Figure 3)
};

struct LevelOptions {
  double ratio = 0.5;          // where the new knot sits in each interval, in (0, 1)
  std::vector<double> ratios;  // optional: one ratio per interval of Direction::intervals
  Multiplicity multiplicity = Multiplicity::preserve;
  Variant variant = Variant::three_point;
};

// The policy rules that every multi-level driver follows, in one place:
// - whether the input's multiplicities are checked against the degree (the `grow` policy makes
//   higher ones on purpose, so its output may be subdivided again);
inline bool checks_multiplicity(Multiplicity m) { return m != Multiplicity::grow; }
// - whether the output may repeat control points on purpose (zero-area faces on a mesh);
inline bool may_repeat_points(Multiplicity m) { return m != Multiplicity::preserve; }
// - the options of the levels after the first: per-interval ratios name the input's intervals,
//   which the first level refines, so the later levels use the single ratio.
inline LevelOptions later_level_options(LevelOptions opt) {
  opt.ratios.clear();
  return opt;
}

struct LevelPlan {
  Direction input;
  Direction output;
  // Applied in order to input.point_count() points give output.point_count() points.
  std::vector<Stage> stages;

  Index input_points() const { return input.point_count(); }
  Index output_points() const { return output.point_count(); }
};

// Plans one level. `preserve` uses the selective-insertion rules (docs/spec/curves.md §6),
// `grow` and `filter` Figure 3 and the chosen variant. Throws InputError on bad knots or options.
LevelPlan plan_level(const Direction& dir, const LevelOptions& opt = {});

// The whole level's weights per output point: (input index, weight), sorted, zeros dropped.
std::vector<std::vector<std::pair<Index, double>>> combined_terms(const LevelPlan& plan);

// The whole level as one sparse matrix: output = M * input (rows: output points).
Eigen::SparseMatrix<double, Eigen::RowMajor> combined_matrix(const LevelPlan& plan);

// Names for options, as used by the CLI and the docs.
const char* to_string(Multiplicity m);
const char* to_string(Variant v);
Multiplicity multiplicity_from_string(const std::string& s);
Variant variant_from_string(const std::string& s);

}  // namespace nurbsub
