// The parts of the STEP/IGES support that need no OCCT: file types and periodic recovery.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numeric>

#include "cad_common.hpp"
#include "nurbsub/formats/cad.hpp"
#include "nurbsub/kernel/errors.hpp"
#include "nurbsub/kernel/evaluate.hpp"

namespace nurbsub {

std::optional<CadFormat> cad_format_of(const std::string& path) {
  std::string e = std::filesystem::path(path).extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  if (e == ".step" || e == ".stp") return CadFormat::step;
  if (e == ".iges" || e == ".igs") return CadFormat::iges;
  return std::nullopt;
}

namespace cad {

namespace {

// The data as unwrap_periodic writes it: N = n + d points.
std::optional<Rewrapped> rewrap_full(const Direction& open, const std::function<bool(Index, Index)>& same) {
  const Index d = open.degree, N = open.point_count(), n = N - d;
  if (open.periodic || n < 2 || Index(open.intervals.size()) != N + d) return std::nullopt;
  // Where unwrap_periodic puts things: a probe whose interval k is k + 1 shows which periodic
  // interval open interval 0 copies, and its source[0] which periodic point open point 0 copies.
  std::vector<double> marks(static_cast<std::size_t>(n));
  std::iota(marks.begin(), marks.end(), 1.0);
  const Unwrapped probe = unwrap_periodic(Direction::periodic_from_intervals(int(d), marks));
  const Index m0 = Index(probe.knots.intervals[0]) - 1, s0 = probe.source[0];
  const auto mod = [n](Index k) { return ((k % n) + n) % n; };

  Rewrapped r;
  r.knots.degree = int(d);
  r.knots.periodic = true;
  r.knots.intervals.resize(std::size_t(n));
  // Periodic interval k is open interval c with c = k - m0 (mod n), taken in the domain's
  // window [d, d + n): those are the differences of the knots that bound the domain.
  for (Index c = d; c < d + n; ++c) r.knots.intervals[std::size_t(mod(c + m0))] = open.intervals[std::size_t(c)];
  r.pick.resize(std::size_t(n));
  for (Index p = 0; p < n; ++p) r.pick[std::size_t(p)] = mod(p - s0);

  // Check: unrolling the candidate gives the open data back (intervals to rounding, points exactly).
  const Unwrapped back = unwrap_periodic(r.knots);
  const double period = std::accumulate(r.knots.intervals.begin(), r.knots.intervals.end(), 0.0);
  if (!(period > 0)) return std::nullopt;
  for (Index c = 0; c < N + d; ++c)
    if (!(std::abs(back.knots.intervals[std::size_t(c)] - open.intervals[std::size_t(c)]) <= 1e-12 * period))
      return std::nullopt;
  for (Index j = 0; j < N; ++j) {
    const Index source = r.pick[std::size_t(back.source[std::size_t(j)])];
    if (source != j && !same(j, source)) return std::nullopt;
  }
  try {
    validate(r.knots, "periodic knots");
  } catch (const InputError&) {
    return std::nullopt;  // e.g. a multiplicity a periodic direction cannot have: stay open
  }
  return r;
}

}  // namespace

std::optional<Rewrapped> rewrap_periodic(const Direction& open,
                                         const std::function<bool(Index, Index)>& same) {
  const Index d = open.degree, N = open.point_count();
  if (open.periodic || Index(open.intervals.size()) != N + d) return std::nullopt;
  // OCCT leaves out the first `lead` points of the unrolled data when the domain starts at a
  // multiple knot (their basis functions vanish on the domain): put them back, as the periodic
  // copies they are, and check the rest.
  for (Index lead = 0; lead < d; ++lead) {
    const Index n = N - d + lead;
    if (n < 2 || n - lead < 0) continue;
    Direction full;
    full.degree = open.degree;
    for (Index k = 0; k < lead; ++k) full.intervals.push_back(open.intervals[std::size_t(n - lead + k)]);
    full.intervals.insert(full.intervals.end(), open.intervals.begin(), open.intervals.end());
    // The domain must not move: the restored points' knots all sit at its start.
    bool vanish = true;
    for (Index c = d; c < d + lead; ++c) vanish = vanish && full.intervals[std::size_t(c)] == 0;
    if (!vanish) continue;
    const auto to_open = [&](Index e) { return e < lead ? n - lead + e : e - lead; };
    auto r = rewrap_full(full, [&](Index a, Index b) { return to_open(a) == to_open(b) || same(to_open(a), to_open(b)); });
    if (!r) continue;
    for (Index& p : r->pick) p = to_open(p);
    return r;
  }
  return std::nullopt;
}

}  // namespace cad
}  // namespace nurbsub
