// The shipped rules at extraordinary vertices.
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <sstream>

#include "nurbsub/kernel/errors.hpp"
#include "nurbsub/quad/ev_rule.hpp"

namespace nurbsub {
namespace {

class Unmodified final : public EvRule {
 public:
  std::string name() const override { return "unmodified"; }
};

class CatmullClark final : public EvRule {
 public:
  std::string name() const override { return "catmull-clark"; }
  void check(int degree, int /*valence*/) const override {
    if (degree != 3)
      throw InputError("the catmull-clark rule is for degree 3 only (got degree " +
                       std::to_string(degree) + "); use unmodified or bounded-curvature");
  }
  double multiplier(const EvTerm& t) const override {
    return t.relation == EvRelation::self ? double(t.source_valence - 3) : 1.0;
  }
};

// Table 1 of Cashman et al. 2009, by valence row and degree column (3, 5, 7, 9), as printed.
struct Table1Row {
  int valence;
  std::array<double, 4> alpha, beta, gamma;
};
constexpr std::array<Table1Row, 5> kTable1{{
    {3, {4.0 / 3, 4.0 / 3, 4.0 / 3, 4.0 / 3}, {1.2560, 1.1370, 1.1204, 1.1172},
     {1.4012, 1.1003, 1.0758, 1.0608}},
    {5, {2.6079, 8.0641, 13.574, 19.510}, {0.6499, 0.7919, 0.8152, 0.8339},
     {0.6224, 0.7727, 0.8228, 0.8466}},
    {6, {4.6412, 15.560, 29.347, 45.446}, {0.4364, 0.6048, 0.6417, 0.6770},
     {0.4115, 0.5638, 0.6420, 0.6813}},
    {8, {9.9085, 34.571, 68.153, 108.89}, {0.2321, 0.3604, 0.3979, 0.4421},
     {0.2164, 0.3098, 0.3870, 0.4289}},
    {20, {73.691, 269.09, 536.37, 866.17}, {0.0343, 0.0578, 0.0664, 0.0790},
     {0.0317, 0.0430, 0.0605, 0.0695}},
}};
// Table 2: zeta for degrees 3, 5, ..., 13.
constexpr std::array<double, 6> kZeta{0.0013, 0.0813, 0.1915, 0.3537, 0.5732, 0.8550};

// The valence-3 final stage (docs/spec/quad-meshes.md §2.8): v' = theta v + (1 - theta)(1 -
// zeta)/3 sum e_i + (1 - theta) zeta/3 sum f_i. f_i: the vertices that were diagonal to v before
// the step, at their new positions. With the refined mesh's diagonal neighbours (the face
// points) instead, mu0 stays off lambda^2 (0.1415 against 0.1364 at d = 3); with these it equals
// lambda^2 to the tables' precision (tests/analysis/analysis_test.cpp).
void valence3_final_row(const EvRowContext& ctx, double zeta, Row& row) {
  const double th = ctx.theta;
  row.clear();
  row.push_back({ctx.target, th});
  for (Index e : ctx.edge_neighbours) row.push_back({e, (1 - th) * (1 - zeta) / 3});
  for (Index f : ctx.prior_diagonal_neighbours) row.push_back({f, (1 - th) * zeta / 3});
}

// The shipped multiplier table: odd degrees 3 .. 15, valences 3 .. 30 (4 excepted), published
// values where Table 1 has them, the analysis layer's tuner elsewhere. Generated data: see the
// file's first lines and docs/analysis.md for the command that regenerates it.
struct TableEntry {
  int degree, valence;
  double alpha, beta, gamma, zeta;
  bool published;
};
constexpr double kNoZeta = std::numeric_limits<double>::quiet_NaN();
constexpr TableEntry kBoundedCurvatureTable[] = {
#include "bounded_curvature_table.inc"
};

const TableEntry* table_entry(int degree, int valence) {
  for (const auto& e : kBoundedCurvatureTable)
    if (e.degree == degree && e.valence == valence) return &e;
  return nullptr;
}

class BoundedCurvature final : public EvRule {
 public:
  std::string name() const override { return "bounded-curvature"; }
  void check(int degree, int valence) const override {
    if (table_entry(degree, valence)) return;
    int max_d = 0, max_n = 0;
    for (const auto& e : kBoundedCurvatureTable) {
      max_d = std::max(max_d, e.degree);
      max_n = std::max(max_n, e.valence);
    }
    bool degree_listed = false;
    for (const auto& e : kBoundedCurvatureTable) degree_listed = degree_listed || e.degree == degree;
    std::ostringstream m;
    m << "the bounded-curvature rule has no multipliers for degree " << degree << " at a vertex or face of valence "
      << valence << ": "
      << (!degree_listed ? (degree % 2 == 0 ? "it is for odd degrees; " : "degree " + std::to_string(degree) +
                                                                              " is beyond the table; ")
                         : "valence " + std::to_string(valence) + " is not in the table; ")
      << "the table covers odd degrees 3 .. " << max_d << " and valences 3 .. " << max_n
      << " (Cashman et al. 2009 Table 1 where published, tuned elsewhere; docs/analysis.md; `nurbsub tune` computes "
         "multipliers for other odd degrees and valences)";
    throw InputError(m.str());
  }
  double multiplier(const EvTerm& t) const override {
    const TableEntry* r = table_entry(t.degree, t.source_valence);
    if (!r) return 1.0;  // check() refuses these before planning
    switch (t.relation) {
      case EvRelation::self: return r->alpha;
      case EvRelation::edge: return r->beta;
      case EvRelation::diagonal: return r->gamma;
    }
    return 1.0;
  }
  bool has_final_stage(int /*degree*/) const override { return true; }
  void final_row(const EvRowContext& ctx, Row& row) const override {
    if (ctx.target_valence != 3) return;
    const TableEntry* r = table_entry(ctx.degree, 3);
    if (!r || std::isnan(r->zeta)) return;
    valence3_final_row(ctx, r->zeta, row);
  }
};

class Multipliers final : public EvRule {
 public:
  Multipliers(std::vector<ValenceMultipliers> e, std::string name)
      : entries_(std::move(e)), name_(std::move(name)) {}
  std::string name() const override { return name_; }
  void check(int degree, int /*valence*/) const override {
    if (degree % 2 == 0)
      throw InputError("the " + name_ + " rule is for odd degrees (got degree " +
                       std::to_string(degree) + ")");
  }
  double multiplier(const EvTerm& t) const override {
    const ValenceMultipliers* r = find(t.source_valence);
    if (!r) return 1.0;
    switch (t.relation) {
      case EvRelation::self: return r->alpha;
      case EvRelation::edge: return r->beta;
      case EvRelation::diagonal: return r->gamma;
    }
    return 1.0;
  }
  bool has_final_stage(int /*degree*/) const override {
    const ValenceMultipliers* r = find(3);
    return r && !std::isnan(r->zeta);
  }
  void final_row(const EvRowContext& ctx, Row& row) const override {
    if (ctx.target_valence != 3) return;
    const ValenceMultipliers* r = find(3);
    if (!r || std::isnan(r->zeta)) return;
    valence3_final_row(ctx, r->zeta, row);
  }

 private:
  const ValenceMultipliers* find(int valence) const {
    for (const auto& r : entries_)
      if (r.valence == valence) return &r;
    return nullptr;
  }
  std::vector<ValenceMultipliers> entries_;
  std::string name_;
};

}  // namespace

std::optional<ValenceMultipliers> published_multipliers(int degree, int valence) {
  if (degree < 3 || degree > 9 || degree % 2 == 0) return std::nullopt;
  const std::size_t c = std::size_t((degree - 3) / 2);
  for (const auto& r : kTable1)
    if (r.valence == valence) {
      ValenceMultipliers m{.valence = valence, .alpha = r.alpha[c], .beta = r.beta[c], .gamma = r.gamma[c]};
      if (valence == 3) m.zeta = kZeta[c];
      return m;
    }
  return std::nullopt;
}

std::shared_ptr<const EvRule> multiplier_rule(std::vector<ValenceMultipliers> entries,
                                              std::string name) {
  return std::make_shared<Multipliers>(std::move(entries), std::move(name));
}

std::shared_ptr<const EvRule> unmodified_rule() { return std::make_shared<Unmodified>(); }
std::shared_ptr<const EvRule> catmull_clark_rule() { return std::make_shared<CatmullClark>(); }
std::shared_ptr<const EvRule> bounded_curvature_rule() {
  return std::make_shared<BoundedCurvature>();
}

std::vector<std::string> ev_rule_names() {
  return {"unmodified", "catmull-clark", "bounded-curvature"};
}

std::shared_ptr<const EvRule> ev_rule_from_string(const std::string& name) {
  if (name == "unmodified") return unmodified_rule();
  if (name == "catmull-clark") return catmull_clark_rule();
  if (name == "bounded-curvature") return bounded_curvature_rule();
  std::string m = "unknown EV rule '" + name + "' (choose one of:";
  for (const auto& n : ev_rule_names()) m += " " + n;
  throw UsageError(m + ")");
}

std::shared_ptr<const EvRule> default_ev_rule(int degree) {
  return degree == 3 ? catmull_clark_rule() : unmodified_rule();
}

}  // namespace nurbsub
