#pragma once
// Rules at extraordinary vertices (EVs) as policies. A rule sees neighbourhoods and knots,
// never points or the mesh type (as OpenSubdiv's Sdc): the level planner asks it for
// multipliers while it builds each stage's weight table, lets it rewrite the rows it wants, and
// asks it for an optional final stage. docs/quad-meshes.md explains the hooks, and
// tests/quad/custom_rule_test.cpp is a worked example of a rule written outside the library.
#include <limits>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "nurbsub/kernel/knots.hpp"

namespace nurbsub {

// How the target of a contribution relates to its source within one quad.
enum class EvRelation { self, edge, diagonal };

// One contribution of a quad to a target point, whose source is an EV (a vertex of valence
// other than 4 in the array the stage reads).
struct EvTerm {
  int degree = 3;
  int stage = 0;           // 0: refine, 1 .. (degree - 1) / 2: smoothing
  int source_valence = 4;  // valence of the EV the contribution comes from
  EvRelation relation = EvRelation::self;
  // The quad's knot windows for the target point (refined intervals, nearest first, up to
  // `degree` of them): along the quad's two directions, x forward (towards the quad), y back.
  std::span<const double> x_u, y_u, x_v, y_v;
};

// A normalised row (source index, weight) of a smoothing stage or of the final stage, with the
// target's neighbourhood in the refined mesh: its edge neighbours e[k] and diagonal
// neighbours f[k] in order around it (f[k] between e[k] and e[k + 1]).
struct EvRowContext {
  int degree = 3;
  int stage = 1;
  Index target = 0;
  int target_valence = 4;
  std::span<const Index> edge_neighbours, diagonal_neighbours;
  // Final stage only: the vertices diagonal to the target in the mesh before the level (the
  // opposite corners of its old faces, in order), as indices of the refined array; and the
  // product over the level's stages of the target's normalised weight on itself.
  std::span<const Index> prior_diagonal_neighbours;
  double theta = 1.0;
};
using Row = std::vector<std::pair<Index, double>>;

class EvRule {
 public:
  virtual ~EvRule() = default;
  virtual std::string name() const = 0;
  // Called once per level for every EV valence present; throws InputError when the rule has
  // nothing for it (degree, valence).
  virtual void check(int /*degree*/, int /*valence*/) const {}
  // Scales a contribution from an EV before the row is normalised (1: the unmodified rule).
  virtual double multiplier(const EvTerm& /*term*/) const { return 1.0; }
  // Whether override_row is called (for rows of smoothing stages whose target is an EV or has
  // an EV among its sources).
  virtual bool overrides_rows() const { return false; }
  virtual void override_row(const EvRowContext& /*ctx*/, Row& /*row*/) const {}
  // A final stage after the smoothing stages: final_row is called for every EV of the refined
  // mesh (its row starts as a copy); every other point is copied.
  virtual bool has_final_stage(int /*degree*/) const { return false; }
  virtual void final_row(const EvRowContext& /*ctx*/, Row& /*row*/) const {}
};

// All multipliers 1: the per-face rules of Cashman et al. as they stand.
std::shared_ptr<const EvRule> unmodified_rule();
// Degree 3 only: alpha = n - 3, beta = gamma = 1, which is exactly Catmull-Clark.
std::shared_ptr<const EvRule> catmull_clark_rule();
// Bounded-curvature multipliers (alpha, beta, gamma, and the valence-3 final stage with zeta)
// from the shipped table: odd degrees 3 .. 15, valences 3 .. 30; Cashman et al. 2009 Tables 1
// and 2 where published (n = 3, 5, 6, 8, 20; d = 3, 5, 7, 9), the analysis layer's tuner (beta =
// gamma) elsewhere (src/quad/bounded_curvature_table.inc, docs/analysis.md). Entries outside
// the table are refused.
std::shared_ptr<const EvRule> bounded_curvature_rule();

// Caller-given bounded-curvature multipliers (docs/spec/quad-meshes.md §2.7-2.8) for one
// valence: alpha (target the EV itself), beta (edge neighbour), gamma (diagonal), in every stage
// of the level; zeta (valence 3 only) turns on the final stage v' = theta v + (1 - theta)(1 -
// zeta)/3 sum e_i + (1 - theta) zeta/3 sum f_i. NaN zeta: no final stage.
struct ValenceMultipliers {
  int valence = 4;
  double alpha = 1, beta = 1, gamma = 1;
  double zeta = std::numeric_limits<double>::quiet_NaN();
};
// A rule with these multipliers for the listed valences and 1 (the unmodified rule) for every
// other valence; odd degrees only (check() refuses even ones). The analysis layer's tuner uses it.
std::shared_ptr<const EvRule> multiplier_rule(std::vector<ValenceMultipliers> entries,
                                              std::string name = "multipliers");

// The published multipliers (Cashman et al. 2009 Table 1, with Table 2's zeta at valence 3) as
// printed, for degrees 3, 5, 7, 9 and valences 3, 5, 6, 8, 20; nothing for other entries.
std::optional<ValenceMultipliers> published_multipliers(int degree, int valence);

// "unmodified", "catmull-clark", "bounded-curvature"; UsageError naming the choices otherwise.
std::shared_ptr<const EvRule> ev_rule_from_string(const std::string& name);
std::vector<std::string> ev_rule_names();
// The default: catmull-clark at degree 3, unmodified otherwise.
std::shared_ptr<const EvRule> default_ev_rule(int degree);

}  // namespace nurbsub
