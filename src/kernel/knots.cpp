#include "nurbsub/kernel/knots.hpp"

#include <cmath>
#include <sstream>

#include "nurbsub/kernel/errors.hpp"

namespace nurbsub {

namespace {
// Neumaier's compensated sum: absolute knots stay accurate when tiny intervals follow large ones.
struct CompensatedSum {
  double sum = 0.0, comp = 0.0;
  void add(double x) {
    double t = sum + x;
    comp += std::abs(sum) >= std::abs(x) ? (sum - t) + x : (x - t) + sum;
    sum = t;
  }
  double value() const { return sum + comp; }
};
}  // namespace

std::vector<double> Direction::knots() const {
  std::vector<double> k;
  k.reserve(intervals.size() + 1);
  CompensatedSum s;
  s.add(origin);
  k.push_back(origin);
  for (double h : intervals) {
    s.add(h);
    k.push_back(s.value());
  }
  return k;
}

Direction Direction::open_from_knots(int degree, std::span<const double> full_knots) {
  Direction d;
  d.degree = degree;
  d.periodic = false;
  if (!full_knots.empty()) d.origin = full_knots.front();
  for (std::size_t i = 1; i < full_knots.size(); ++i)
    d.intervals.push_back(full_knots[i] - full_knots[i - 1]);
  return d;
}

Direction Direction::periodic_from_intervals(int degree, std::vector<double> intervals) {
  Direction d;
  d.degree = degree;
  d.periodic = true;
  d.intervals = std::move(intervals);
  return d;
}

Direction Direction::uniform(int degree, Index points, bool periodic, bool clamped) {
  Direction d;
  d.degree = degree;
  d.periodic = periodic;
  if (periodic) {
    d.intervals.assign(std::size_t(points), 1.0);
    return d;
  }
  d.intervals.assign(std::size_t(points + degree), 1.0);
  if (clamped) {
    for (int i = 0; i < degree && i < Index(d.intervals.size()); ++i) {
      d.intervals[std::size_t(i)] = 0.0;
      d.intervals[d.intervals.size() - 1 - std::size_t(i)] = 0.0;
    }
  }
  return d;
}

void validate(const Direction& dir, const std::string& what, bool check_multiplicity) {
  const int d = dir.degree;
  if (d < 1 || d > kMaxDegree) {
    std::ostringstream m;
    m << what << ": degree " << d << " is outside 1.." << kMaxDegree;
    throw InputError(m.str());
  }
  if (!std::isfinite(dir.origin)) throw InputError(what + ": the first knot is not finite");
  const auto& h = dir.intervals;
  for (std::size_t i = 0; i < h.size(); ++i) {
    if (!std::isfinite(h[i])) {
      std::ostringstream m;
      m << what << ": interval " << i << " is not finite";
      throw InputError(m.str());
    }
    if (h[i] < 0) {
      std::ostringstream m;
      m << what << ": interval " << i << " is negative (" << h[i] << "): knots must not decrease";
      throw InputError(m.str());
    }
  }
  const Index n = dir.point_count();
  if (dir.periodic) {
    if (n < 2) throw InputError(what + ": a periodic direction needs at least 2 points");
    double total = 0;
    for (double x : h) total += x;
    if (!(total > 0)) throw InputError(what + ": every periodic interval is zero");
    // Cyclic runs of zero intervals: a run of z zeros is a knot of multiplicity z + 1.
    Index start = 0;
    while (h[std::size_t(start)] == 0) ++start;  // some interval is positive
    Index run = 0;
    for (Index s = 1; s <= Index(h.size()); ++s) {
      Index i = (start + s) % Index(h.size());
      if (h[std::size_t(i)] == 0) {
        if (++run + 1 > d && check_multiplicity) {
          std::ostringstream m;
          m << what << ": knot at interval " << i << " has multiplicity " << run + 1
            << ", above the degree " << d;
          throw InputError(m.str());
        }
      } else {
        run = 0;
      }
    }
    return;
  }
  if (Index(h.size()) < 2 * d + 1 || n < d + 1) {
    std::ostringstream m;
    m << what << ": degree " << d << " needs at least " << d + 1 << " control points and "
      << 2 * d + 2 << " knots, got " << std::max<Index>(n, 0) << " points and " << h.size() + 1
      << " knots";
    throw InputError(m.str());
  }
  // Runs of equal knots: at most d + 1 copies where the run contains the first or the last knot
  // (clamped ends), at most d elsewhere (d + 1 there would leave a point with no influence).
  const Index last = Index(h.size());  // index of the last knot
  Index i = 0;
  while (check_multiplicity && i < last) {
    if (h[std::size_t(i)] != 0) {
      ++i;
      continue;
    }
    Index j = i;
    while (j < last && h[std::size_t(j)] == 0) ++j;
    // knots i .. j are equal
    Index copies = j - i + 1;
    bool at_end = i == 0 || j == last;
    Index allowed = at_end ? d + 1 : d;
    if (copies > allowed) {
      std::ostringstream m;
      m << what << ": knot " << i << " has multiplicity " << copies << ", above " << allowed
        << (at_end ? " at an end" : " inside") << " for degree " << d;
      throw InputError(m.str());
    }
    i = j;
  }
  double domain = 0;
  for (Index c = d; c < n; ++c) domain += h[std::size_t(c)];
  if (!(domain > 0)) throw InputError(what + ": the parameter domain [t_d, t_n] is empty");
}

int max_interior_multiplicity(const Direction& dir) {
  const auto& h = dir.intervals;
  int best = h.empty() ? 0 : 1, run = 0;
  const std::size_t lo = dir.periodic ? 0 : std::size_t(dir.degree);
  const std::size_t hi = dir.periodic ? h.size() : std::size_t(std::max<Index>(dir.point_count(), 0));
  for (std::size_t rep = 0; rep < (dir.periodic ? 2u : 1u); ++rep)
    for (std::size_t i = lo; i < hi; ++i) {
      run = h[i] == 0 ? run + 1 : 0;
      best = std::max(best, run + 1);
    }
  return std::min(best, dir.degree + 1);
}

std::string describe(const Direction& dir) {
  std::ostringstream s;
  s << "degree " << dir.degree << ", " << (dir.periodic ? "periodic" : "open") << ", "
    << dir.point_count() << " points";
  return s.str();
}

}  // namespace nurbsub
