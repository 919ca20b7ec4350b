#pragma once
// Multiplier tuning for the bounded-curvature rule (Cashman et al. 2009 Section 7.1,
// docs/spec/quad-meshes.md §3): alpha, beta, gamma (and zeta at valence 3) with
// lambda^2 = mu0 = mu2 for an odd degree and a valence. Blocks k >= 1 do not depend on alpha
// (nor on zeta), so mu2 = lambda^2 is solved first in (beta, gamma), with beta = gamma (the
// default criterion) or with the caller's gamma; then mu0 = lambda^2 in alpha (valence 3: alpha
// = 4/3 and zeta is solved). Each is a one-dimensional root found by bracketing outwards from
// the unmodified value and Brent's method (docs/analysis.md).
#include <optional>

namespace nurbsub {

struct TuneOptions {
  int degree = 3;
  int valence = 5;
  std::optional<double> gamma;  // fixed gamma; otherwise beta = gamma
};

struct TuneResult {
  double alpha = 1, beta = 1, gamma = 1;
  std::optional<double> zeta;  // valence 3 only
  double lambda = 0, mu0 = 0, mu2 = 0;
  int evaluations = 0;  // subdivision matrices built
};

// Throws InputError for an even degree, a degree out of 3..kMaxDegree or a valence below 3, and
// when no sign change is found (no multipliers of the kind asked for reach lambda^2).
TuneResult tune_multipliers(const TuneOptions& opt);

}  // namespace nurbsub
