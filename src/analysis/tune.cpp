// Multiplier tuning (tune.hpp): one-dimensional roots of the spectrum's residuals.
#include "nurbsub/analysis/tune.hpp"

#include <cmath>
#include <functional>
#include <limits>
#include <sstream>

#include "nurbsub/analysis/subdivision_matrix.hpp"
#include "nurbsub/kernel/errors.hpp"
#include "nurbsub/quad/ev_rule.hpp"

namespace nurbsub {
namespace {

using Fn = std::function<double(double)>;

// Brent's method on a bracket [a, b] with f(a) f(b) <= 0, to a relative tolerance in x.
double brent(const Fn& f, double a, double b, double fa, double fb, double xtol) {
  if (fa == 0) return a;
  if (fb == 0) return b;
  double c = a, fc = fa, d = b - a, e = d;
  for (int it = 0; it < 200; ++it) {
    if ((fb > 0) == (fc > 0)) {
      c = a;
      fc = fa;
      d = e = b - a;
    }
    if (std::abs(fc) < std::abs(fb)) {
      a = b; b = c; c = a;
      fa = fb; fb = fc; fc = fa;
    }
    const double tol = 2 * std::numeric_limits<double>::epsilon() * std::abs(b) + 0.5 * xtol * std::max(std::abs(b), 1e-3);
    const double m = 0.5 * (c - b);
    if (std::abs(m) <= tol || fb == 0) return b;
    if (std::abs(e) >= tol && std::abs(fa) > std::abs(fb)) {
      double p, q, r;
      const double s = fb / fa;
      if (a == c) {
        p = 2 * m * s;
        q = 1 - s;
      } else {
        q = fa / fc;
        r = fb / fc;
        p = s * (2 * m * q * (q - r) - (b - a) * (r - 1));
        q = (q - 1) * (r - 1) * (s - 1);
      }
      if (p > 0) q = -q;
      p = std::abs(p);
      if (2 * p < std::min(3 * m * q - std::abs(tol * q), std::abs(e * q))) {
        e = d;
        d = p / q;
      } else {
        d = m;
        e = m;
      }
    } else {
      d = m;
      e = m;
    }
    a = b;
    fa = fb;
    b += std::abs(d) > tol ? d : (m > 0 ? tol : -tol);
    fb = f(b);
  }
  return b;
}

// A root of f near x0: steps outwards (multiplying by 2, or adding `step` when additive) in
// the direction in which |f| first decreases, then the other way, until f changes sign; then
// Brent. Throws InputError naming `what` when no sign change is found.
double find_root(const Fn& f, double x0, bool additive, double step, const std::string& what) {
  auto move = [&](double x, int dir) { return additive ? x + dir * step : (dir > 0 ? x * 2 : x / 2); };
  const double f0 = f(x0);
  if (f0 == 0) return x0;
  const double probe = additive ? x0 + 0.1 * step : x0 * 1.1;
  const double fp = f(probe);
  if ((fp > 0) != (f0 > 0)) return brent(f, x0, probe, f0, fp, 1e-14);
  const int first = std::abs(fp) < std::abs(f0) ? 1 : -1;
  for (int dir : {first, -first}) {
    double a = dir > 0 ? probe : x0, fa = dir > 0 ? fp : f0;
    for (int s = 0; s < (additive ? 24 : 30); ++s) {
      const double b = move(a, dir), fb = f(b);
      if (!std::isfinite(fb)) break;
      if ((fb > 0) != (fa > 0)) return dir > 0 ? brent(f, a, b, fa, fb, 1e-14) : brent(f, b, a, fb, fa, 1e-14);
      a = b;
      fa = fb;
    }
  }
  throw InputError("tune: no " + what + " found that reaches lambda^2 (no sign change)");
}

}  // namespace

TuneResult tune_multipliers(const TuneOptions& opt) {
  const int d = opt.degree, n = opt.valence;
  if (d < 3 || d > kMaxDegree || d % 2 == 0)
    throw InputError("tune: the multipliers are for odd degrees 3 .. " + std::to_string(kMaxDegree) +
                     " (got " + std::to_string(d) + "); even degrees use the uniform dual scheme, "
                     "whose rules at extraordinary points are not published (docs/analysis.md)");
  if (n < 3 || n > 64) throw InputError("tune: valence must be in 3 .. 64 (got " + std::to_string(n) + ")");
  if (opt.gamma && !(*opt.gamma > 0 && std::isfinite(*opt.gamma)))
    throw InputError("tune: gamma must be a positive number");
  TuneResult res;
  // The sector mesh of the invariant neighbourhood, found once (the matrix with all
  // multipliers 1 picks the spread; the multipliers do not change the support).
  const bool three = n == 3;
  ValenceMultipliers vm;
  vm.valence = n;
  if (three) {
    vm.alpha = 4.0 / 3.0;
    vm.zeta = 0.0;
  }
  const int rings = std::max((d - 1) / 2, three ? 2 : 1);
  SchemeOptions so;
  so.degree = d;
  so.valence = n;
  so.rings = rings;
  so.rule = multiplier_rule({vm});
  const SubdivisionMatrix first = subdivision_matrix(so);
  const SectorMesh mesh = sector_mesh(n, first.spread_levels);
  auto spectrum = [&](const ValenceMultipliers& x) {
    ++res.evaluations;
    so.rule = multiplier_rule({x});
    const SubdivisionMatrix m = subdivision_matrix(mesh, so);
    if (m.outside_weight > 1e-14) throw std::logic_error("tune: the neighbourhood stopped being invariant");
    return ev_spectrum(m);
  };
  if (n == 4) {
    const EvSpectrum sp = spectrum(vm);
    res.lambda = sp.lambda;
    res.mu0 = sp.mu0;
    res.mu2 = sp.mu2;
    return res;
  }
  // mu2 = lambda^2 in beta (gamma given, or gamma = beta).
  auto block12 = [&](double beta) {
    ValenceMultipliers x = vm;
    x.beta = beta;
    x.gamma = opt.gamma ? *opt.gamma : beta;
    const EvSpectrum sp = spectrum(x);
    return sp.lambda * sp.lambda - sp.mu2;
  };
  res.beta = find_root(block12, 1.0, false, 0, "beta");
  res.gamma = opt.gamma ? *opt.gamma : res.beta;
  vm.beta = res.beta;
  vm.gamma = res.gamma;
  // mu0 = lambda^2 in zeta (valence 3, alpha = 4/3) or in alpha.
  auto block0 = [&](double x) {
    ValenceMultipliers v = vm;
    (three ? v.zeta : v.alpha) = x;
    const EvSpectrum sp = spectrum(v);
    return sp.lambda * sp.lambda - sp.mu0;
  };
  if (three) {
    vm.zeta = find_root(block0, 0.0, true, 0.25, "zeta");
    res.zeta = vm.zeta;
  } else {
    vm.alpha = find_root(block0, 1.0, false, 0, "alpha");
  }
  res.alpha = vm.alpha;
  const EvSpectrum sp = spectrum(vm);
  res.lambda = sp.lambda;
  res.mu0 = sp.mu0;
  res.mu2 = sp.mu2;
  return res;
}

}  // namespace nurbsub
