#include "nurbsub/kernel/level.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

#include "nurbsub/kernel/errors.hpp"

namespace nurbsub {

namespace {

// Where an output point comes from: for odd degree the knot it is centred on (part 0: the old
// knot at the left end of input interval c, part 1: the new knot inside it); for even degree the
// piece of input interval c it sits on (part 0: first or only piece, part 1: second piece).
struct Anchor {
  Index interval;
  int part;
};

struct OpenLevel {
  std::vector<Stage> stages;
  std::vector<double> out_intervals;  // full-vector intervals of the output
  std::vector<Anchor> anchors;        // one per output point
  Index first_knot = 0;               // output knot 1 as: input knot `first_knot` ...
  bool first_knot_new = false;        // ... or the new knot inside input interval `first_knot`
};

// A merged knot sequence u, stored as its gaps; spans are sums of gaps (never differences of
// absolute knots), so a new knot at a ratio of an interval is exact and far-off knots stay accurate.
struct Merged {
  Index lo = 0;              // index of the first knot
  std::vector<double> gap;   // gap[q - lo] = u_{q+1} - u_q
  double span(Index a, Index e) const {
    assert(a <= e && a >= lo && e - lo <= Index(gap.size()));
    double s = 0;
    for (Index q = a; q < e; ++q) s += gap[std::size_t(q - lo)];
    return s;
  }
  // The paper's weights with their "else" values (they make zero-length intervals come out right).
  double lft(Index a, Index b, Index e) const {
    double den = span(a, e);
    return den != 0 ? span(a, b) / den : 0.0;
  }
  double rgt(Index a, Index c, Index e) const {
    double den = span(a, e);
    return den != 0 ? span(c, e) / den : 1.0;
  }
  double mid(Index a, Index b, Index c, Index e) const {
    double den = span(a, e);
    return den != 0 ? span(b, c) / den : 0.0;
  }
};

struct Split {
  std::vector<double> left, right;  // the two pieces of every input interval
};

Split split_intervals(const Direction& dir, const LevelOptions& opt) {
  Split s;
  const auto& h = dir.intervals;
  s.left.resize(h.size());
  s.right.resize(h.size());
  for (std::size_t c = 0; c < h.size(); ++c) {
    double r = opt.ratios.empty() ? opt.ratio : opt.ratios[c];
    s.left[c] = r * h[c];
    s.right[c] = h[c] - s.left[c];
  }
  return s;
}

Stage make_stage(std::string name, Index input_size, bool in_place = false) {
  Stage s;
  s.name = std::move(name);
  s.input_size = input_size;
  s.in_place = in_place;
  return s;
}

// ---- Figure 3 (grow), in the paper's indexing ------------------------------------------------

struct PaperIndexing {
  int d, m;          // m = (d-1)/2 for odd d, d/2 for even d
  bool odd;
  Index n;           // paper's n: points P_0 .. P_n
  Index off;         // tau interval k is full-vector interval k + off
  Index kmin, kmax;  // tau indices
};

PaperIndexing paper_indexing(const Direction& dir) {
  PaperIndexing p;
  p.d = dir.degree;
  p.odd = p.d % 2 == 1;
  p.m = p.odd ? (p.d - 1) / 2 : p.d / 2;
  p.n = dir.point_count() - 1;
  p.off = p.odd ? p.m + 1 : p.m;
  p.kmin = p.odd ? -p.m : 1 - p.m;
  p.kmax = p.n + p.m;
  return p;
}

Merged paper_merged(const PaperIndexing& p, const Split& s) {
  Merged u;
  u.lo = 2 * p.kmin;
  for (Index k = p.kmin; k < p.kmax; ++k) {
    u.gap.push_back(s.left[std::size_t(k + p.off)]);
    u.gap.push_back(s.right[std::size_t(k + p.off)]);
  }
  return u;
}

// The output's full-vector intervals under Figure 3: u_0..u_2n (odd) or u_1..u_2n+1 (even),
// with one extra knot at each end repeating its neighbour.
std::vector<double> figure3_out_intervals(const PaperIndexing& p, const Merged& u) {
  std::vector<double> out{0.0};
  Index a = p.odd ? 0 : 1, b = p.odd ? 2 * p.n : 2 * p.n + 1;
  for (Index q = a; q < b; ++q) out.push_back(u.gap[std::size_t(q - u.lo)]);
  out.push_back(0.0);
  return out;
}

void odd_smoothing(const PaperIndexing& p, const Merged& u, Variant v, std::vector<Stage>& st) {
  const Index L = 2 * p.n + 1, d = p.d;
  for (Index lam = 1; lam <= p.m; ++lam) {
    auto moving = [&](Index i) { return i >= lam && i <= 2 * p.n - lam && (lam % 2) != (i % 2); };
    std::string nm = "smooth " + std::to_string(lam);
    if (v == Variant::two_point) {
      // Section 3.1: Q- and Q+ into slots 2i and 2i+1, then their average.
      Stage a = make_stage("averages " + std::to_string(lam), L);
      Stage b = make_stage(nm, 2 * L);
      for (Index i = 0; i < L; ++i) {
        if (!moving(i)) {
          a.add_copy(i);
          a.add_copy(i);
          b.add_copy(2 * i);
          continue;
        }
        Index ia = i - d + lam, ib = i - lam, ic = i + lam, ie = i + d - lam, im = i;
        a.add_row({{i - 1, u.rgt(im, ic, ie)}, {i, u.lft(im, ic, ie)}});
        a.add_row({{i, u.rgt(ia, ib, im)}, {i + 1, u.lft(ia, ib, im)}});
        b.add_row({{2 * i, u.rgt(ia, im, ie)}, {2 * i + 1, u.lft(ia, im, ie)}});
      }
      st.push_back(std::move(a));
      st.push_back(std::move(b));
      continue;
    }
    // Moving points read only points that do not move in this stage: in place is the same table.
    Stage s = make_stage(nm, L, v == Variant::in_place);
    for (Index i = 0; i < L; ++i) {
      if (!moving(i)) {
        s.add_copy(i);
        continue;
      }
      Index a = i - d + lam, b = i - lam, c = i + lam, e = i + d - lam;
      s.add_row({{i - 1, u.rgt(a, c, e)}, {i, u.mid(a, b, c, e)}, {i + 1, u.lft(a, b, e)}});
    }
    st.push_back(std::move(s));
  }
}

void even_smoothing(const PaperIndexing& p, const Merged& u, Variant v, std::vector<Stage>& st) {
  const Index L = 2 * p.n + 2, d = p.d;
  for (Index lam = 1; lam <= p.m; ++lam) {
    auto in_range = [&](Index i) { return i >= lam && i <= 2 * p.n + 1 - lam; };
    std::string nm = "smooth " + std::to_string(lam);
    if (v == Variant::two_stage) {
      // Section 3.3: half-way points H_{i+1/2} in slots L + i.
      Stage a = make_stage("half-way " + std::to_string(lam), L);
      Stage b = make_stage(nm, 2 * L);
      for (Index i = 0; i < L; ++i) a.add_copy(i);
      for (Index i = 0; i < L; ++i) {
        if (in_range(i) && lam % 2 == i % 2) {
          Index ia = i - d + lam, ib = i + 1, ie = i + d - lam + 2;
          a.add_row({{i, u.rgt(ia, ib, ie)}, {i + 1, u.lft(ia, ib, ie)}});
        } else {
          a.add_copy(i);
        }
      }
      for (Index i = 0; i < L; ++i) {
        if (!in_range(i)) {
          b.add_copy(i);
        } else if (lam % 2 == i % 2) {
          Index ia = i - d + lam, ib = i - lam + 1, ie = i + 1;
          b.add_row({{i, u.rgt(ia, ib, ie)}, {L + i, u.lft(ia, ib, ie)}});
        } else {
          Index ia = i, ib = i + lam, ie = i + d - lam + 1;
          b.add_row({{L + i - 1, u.rgt(ia, ib, ie)}, {i, u.lft(ia, ib, ie)}});
        }
      }
      st.push_back(std::move(a));
      st.push_back(std::move(b));
      continue;
    }
    const bool in_place = v == Variant::in_place;
    Stage s = make_stage(nm, L, in_place);
    for (Index i = 0; i < L; ++i) {
      if (!in_range(i)) {
        s.add_copy(i);
      } else if (lam % 2 == i % 2) {
        Index a = i - d + lam, b = i - lam + 1, e = i + d - lam + 2;
        s.add_row({{i, u.rgt(a, b, e)}, {i + 1, u.lft(a, b, e)}});
      } else if (in_place) {
        // Section 3.2: slot i - 1 already holds its new value.
        Index a = i - lam, b = i + lam, e = i + d - lam + 1;
        s.add_row({{i - 1, u.rgt(a, b, e)}, {i, u.lft(a, b, e)}});
      } else {
        Index a = i - d + lam - 1, b = i + lam, e = i + d - lam + 1;
        s.add_row({{i - 1, u.rgt(a, b, e)}, {i, u.lft(a, b, e)}});
      }
    }
    st.push_back(std::move(s));
  }
}

OpenLevel figure3(const Direction& dir, const Split& sp, Variant v) {
  const PaperIndexing p = paper_indexing(dir);
  const Merged u = paper_merged(p, sp);
  OpenLevel r;
  const Index npts = p.n + 1;
  if (p.odd) {
    Stage s = make_stage("refine", npts);
    for (Index i = 0; i <= p.n; ++i) {
      s.add_copy(i);
      if (i == p.n) break;
      Index j = 2 * i + 1;
      s.add_row({{i, u.rgt(j - p.d, j, j + p.d)}, {i + 1, u.lft(j - p.d, j, j + p.d)}});
    }
    r.stages.push_back(std::move(s));
    odd_smoothing(p, u, v, r.stages);
  } else {
    Stage s = make_stage("refine", npts);
    for (Index i = 0; i <= p.n; ++i) {
      s.add_copy(i);
      s.add_copy(i);
    }
    r.stages.push_back(std::move(s));
    even_smoothing(p, u, v, r.stages);
  }
  const Index L = r.stages.back().output_size();
  const Index lo = p.odd ? p.m : p.m, hi = p.odd ? 2 * p.n - p.m : 2 * p.n + 1 - p.m;
  Stage out = make_stage("output", L);
  for (Index i = lo; i <= hi; ++i) {
    out.add_copy(i);
    // Odd: slot i is centred on u_i; even: slot i sits on [u_i, u_i+1]; u_2k lies on tau_k.
    r.anchors.push_back({i / 2 + p.off, int(i % 2)});
  }
  r.stages.push_back(std::move(out));
  r.out_intervals = figure3_out_intervals(p, u);
  // Output knot 1 is u_0 = tau_0 (odd) or u_1 = t_0 (even).
  r.first_knot = p.off;
  r.first_knot_new = !p.odd;
  return r;
}

// ---- Selective insertion (docs/spec/curves.md §6): zero-length intervals get no knot ----------

struct SelectiveMerge {
  Merged u;
  std::vector<char> old;         // per merged knot
  std::vector<Index> origin;     // input knot / interval index
  std::vector<Index> old_pos;    // merged index of input knot c
  std::vector<Index> old_upto;   // old knots at or before merged index q
  Index i_lo = 0, i_hi = -1;     // output points kept (the input's domain exactly)
};

SelectiveMerge selective_merge(const Direction& dir, const Split& sp) {
  const auto& h = dir.intervals;
  const Index K = Index(h.size());  // last input knot index
  const Index d = dir.degree, n = dir.point_count();
  SelectiveMerge s;
  for (Index c = 0; c <= K; ++c) {
    s.old_pos.push_back(Index(s.old.size()));
    s.old.push_back(1);
    s.origin.push_back(c);
    if (c == K) break;
    // The outermost intervals never matter; the others get a knot when of positive length.
    bool selected = c >= 1 && c <= K - 2 && h[std::size_t(c)] > 0;
    if (selected) {
      s.u.gap.push_back(sp.left[std::size_t(c)]);
      s.u.gap.push_back(sp.right[std::size_t(c)]);
      s.old.push_back(0);
      s.origin.push_back(c);
    } else {
      s.u.gap.push_back(h[std::size_t(c)]);
    }
  }
  Index count = 0;
  for (char o : s.old) s.old_upto.push_back(count += o);
  // Keep the domain: the output's t_d and t_n are the input's.
  s.i_lo = s.old_pos[std::size_t(d)] - d;
  s.i_hi = s.old_pos[std::size_t(n)] - 1;
  return s;
}

std::vector<double> selective_out_intervals(const SelectiveMerge& s, Index d) {
  std::vector<double> out{0.0};
  // Output points i_lo..i_hi use knots u_{i_lo} .. u_{i_hi + d + 1}.
  for (Index q = s.i_lo + 1; q < s.i_hi + d; ++q) out.push_back(s.u.gap[std::size_t(q)]);
  out.push_back(0.0);
  return out;
}

OpenLevel selective(const Direction& dir, const Split& sp) {
  const SelectiveMerge s = selective_merge(dir, sp);
  const Index d = dir.degree, n = dir.point_count();
  const bool odd = d % 2 == 1;
  const Index m = d / 2;
  const Index M = Index(s.old.size()) - 1;        // last merged index
  const Index old_count = s.old_upto.back();
  const Index K = odd ? M + 1 : M;                // V_j per merged knot (odd) or interval (even)
  // L(q, r): r-th old knot strictly left of q; R(q, r): r-th old knot strictly right of q.
  auto Lpos = [&](Index q, Index r) -> Index {
    Index before = s.old_upto[std::size_t(q)] - s.old[std::size_t(q)];
    return before - r >= 0 ? s.old_pos[std::size_t(before - r)] : -1;
  };
  auto Rpos = [&](Index q, Index r) -> Index {
    Index k = s.old_upto[std::size_t(q)] + r - 1;
    return k < old_count ? s.old_pos[std::size_t(k)] : -1;
  };
  std::vector<char> valid(std::size_t(K), 0);
  OpenLevel res;
  Stage st0 = make_stage("refine", n);
  for (Index j = 0; j < K; ++j) {
    bool ok = false;
    if (odd) {
      Index c = s.origin[std::size_t(j)], p0 = c - m - 1;
      if (s.old[std::size_t(j)]) {
        if (p0 >= 0 && p0 < n) {
          st0.add_copy(p0);
          ok = true;
        }
      } else {
        Index L = Lpos(j, m + 1), R = Rpos(j, m + 1);
        if (L >= 0 && R >= 0 && p0 >= 0 && p0 + 1 < n) {
          double den = s.u.span(L, R);
          st0.add_row({{p0, s.u.span(j, R) / den}, {p0 + 1, s.u.span(L, j) / den}});
          ok = true;
        }
      }
    } else {
      Index c = s.old_upto[std::size_t(j)] - 1, p0 = c - m;  // last old knot at or before j
      if (p0 >= 0 && p0 < n) {
        st0.add_copy(p0);
        ok = true;
      }
    }
    if (!ok) st0.add_row({{0, 0.0}});  // not computable from the input; never reaches the output
    valid[std::size_t(j)] = ok;
  }
  res.stages.push_back(std::move(st0));
  for (Index k = 1; k <= m; ++k) {
    Stage st = make_stage("smooth " + std::to_string(k), K);
    std::vector<char> next(std::size_t(K), 0);
    for (Index j = 0; j < K; ++j) {
      Index lo = odd ? j - k : j - k + 1, hi = j + k;
      bool ok = false;
      if (lo >= 0 && hi <= M && valid[std::size_t(j)]) {
        bool a_old = s.old[std::size_t(lo)], b_old = s.old[std::size_t(hi)];
        if (a_old && b_old) {
          st.add_copy(j);
          ok = true;
        } else {
          Index L = Lpos(lo, m - k + 1), R = Rpos(hi, m - k + 1);
          bool need_prev = !b_old, need_next = !a_old;
          bool have = L >= 0 && R >= 0 && (!need_prev || (j >= 1 && valid[std::size_t(j - 1)])) &&
                      (!need_next || (j + 1 < K && valid[std::size_t(j + 1)]));
          if (have) {
            double den = s.u.span(L, R);
            if (!a_old && !b_old)
              st.add_row({{j - 1, s.u.span(hi, R) / den},
                          {j, s.u.span(lo, hi) / den},
                          {j + 1, s.u.span(L, lo) / den}});
            else if (!a_old)
              st.add_row({{j, s.u.span(lo, R) / den}, {j + 1, s.u.span(L, lo) / den}});
            else
              st.add_row({{j - 1, s.u.span(hi, R) / den}, {j, s.u.span(L, hi) / den}});
            ok = true;
          }
        }
      }
      if (!ok) st.add_row({{j, 0.0}});
      next[std::size_t(j)] = ok;
    }
    valid = std::move(next);
    res.stages.push_back(std::move(st));
  }
  Stage out = make_stage("output", K);
  const Index shift = odd ? m + 1 : m;  // Q_i = V_{i + shift}
  for (Index i = s.i_lo; i <= s.i_hi; ++i) {
    Index j = i + shift;
    if (j < 0 || j >= K || !valid[std::size_t(j)])
      throw std::logic_error("selective insertion: output point not computable");
    out.add_copy(j);
    Index c = s.origin[std::size_t(j)];
    if (odd) {
      res.anchors.push_back({c, s.old[std::size_t(j)] ? 0 : 1});
    } else {
      // Merged interval j: the second piece of a split interval starts at a new knot.
      res.anchors.push_back({s.old_upto[std::size_t(j)] - 1, s.old[std::size_t(j)] ? 0 : 1});
    }
  }
  res.stages.push_back(std::move(out));
  res.out_intervals = selective_out_intervals(s, d);
  Index q1 = s.i_lo + 1;  // merged index of the output's knot 1
  res.first_knot = s.origin[std::size_t(q1)];
  res.first_knot_new = !s.old[std::size_t(q1)];
  return res;
}

// ---- Filter (the paper's Section 4): drop repeated points above multiplicity d ---------------

void filter_multiplicity(OpenLevel& r, Index d) {
  auto& g = r.out_intervals;
  const Index last = Index(g.size());  // last knot index
  const Index npts = Index(r.anchors.size());
  std::vector<char> drop_point(std::size_t(npts), 0), drop_gap(g.size(), 0);
  bool any = false;
  Index i = 0;
  while (i < last) {
    if (g[std::size_t(i)] != 0) {
      ++i;
      continue;
    }
    Index j = i;
    while (j < last && g[std::size_t(j)] == 0) ++j;
    // Knots i..j are equal. Points P_q = p(u_{q+1}..u_{q+d}) with all arguments in the run are
    // the same point; keep one, and drop as many knots.
    // Of those, the middle ones have empty support (no influence): keep P_{i-1}, or at the start
    // of the vector the last one, P_{j-d}.
    Index allowed = (i == 0 || j == last) ? d + 1 : d;
    Index excess = (j - i + 1) - allowed;
    if (excess > 0) {
      Index q0 = i == 0 ? 0 : i;
      for (Index q = q0; q < q0 + excess && q < npts; ++q) drop_point[std::size_t(q)] = 1;
      for (Index e = 0; e < excess; ++e) drop_gap[std::size_t(i + e)] = 1;
      any = true;
    }
    i = j;
  }
  if (!any) return;
  Stage s = make_stage("filter", npts);
  std::vector<Anchor> anchors;
  for (Index q = 0; q < npts; ++q)
    if (!drop_point[std::size_t(q)]) {
      s.add_copy(q);
      anchors.push_back(r.anchors[std::size_t(q)]);
    }
  std::vector<double> gaps;
  for (std::size_t e = 0; e < g.size(); ++e)
    if (!drop_gap[e]) gaps.push_back(g[e]);
  r.stages.push_back(std::move(s));
  r.anchors = std::move(anchors);
  r.out_intervals = std::move(gaps);
}

OpenLevel plan_open(const Direction& dir, const LevelOptions& opt) {
  const Split sp = split_intervals(dir, opt);
  if (opt.multiplicity == Multiplicity::preserve) {
    // Where no zero-length interval would receive a knot that survives into the output,
    // selective insertion and Figure 3 give the same knots, hence the same points: then run
    // Figure 3 and the chosen variant.
    const PaperIndexing p = paper_indexing(dir);
    const SelectiveMerge s = selective_merge(dir, sp);
    if (figure3_out_intervals(p, paper_merged(p, sp)) == selective_out_intervals(s, dir.degree))
      return figure3(dir, sp, opt.variant);
    return selective(dir, sp);
  }
  OpenLevel r = figure3(dir, sp, opt.variant);
  if (opt.multiplicity == Multiplicity::filter) filter_multiplicity(r, dir.degree);
  return r;
}

double knot_value(const Direction& dir, Index c, bool plus_left, const Split& sp) {
  // origin + h_0 + ... + h_{c-1} (+ the left piece of interval c), compensated.
  std::vector<double> k = Direction{dir.degree, false, dir.origin,
                                    std::vector<double>(dir.intervals.begin(),
                                                        dir.intervals.begin() + c)}
                              .knots();
  double v = k.back();
  if (plus_left) v += sp.left[std::size_t(c)];
  return v;
}

void check_options(const Direction& dir, const LevelOptions& opt) {
  auto bad_ratio = [](double r) { return !(r > 0.0 && r < 1.0); };
  if (bad_ratio(opt.ratio)) {
    std::ostringstream m;
    m << "ratio " << opt.ratio << " is not inside (0, 1)";
    throw InputError(m.str());
  }
  if (!opt.ratios.empty()) {
    if (opt.ratios.size() != dir.intervals.size()) {
      std::ostringstream m;
      m << "got " << opt.ratios.size() << " ratios for " << dir.intervals.size() << " intervals";
      throw InputError(m.str());
    }
    for (std::size_t i = 0; i < opt.ratios.size(); ++i)
      if (bad_ratio(opt.ratios[i])) {
        std::ostringstream m;
        m << "ratio " << i << " (" << opt.ratios[i] << ") is not inside (0, 1)";
        throw InputError(m.str());
      }
  }
}

}  // namespace

LevelPlan plan_level(const Direction& dir, const LevelOptions& opt) {
  validate(dir, "knots", checks_multiplicity(opt.multiplicity));
  check_options(dir, opt);
  LevelPlan plan;
  plan.input = dir;
  plan.output.degree = dir.degree;
  plan.output.periodic = dir.periodic;
  const Index d = dir.degree;
  const Index off = d % 2 == 1 ? (d - 1) / 2 + 1 : d / 2;  // interval c belongs to point c - off
  if (!dir.periodic) {
    OpenLevel r = plan_open(dir, opt);
    plan.stages = std::move(r.stages);
    plan.output.intervals = std::move(r.out_intervals);
    plan.output.origin =
        knot_value(dir, r.first_knot, r.first_knot_new, split_intervals(dir, opt));
    return plan;
  }
  // Periodic: the open algorithm on the periodic extension, then one period of the output.
  const Index n = dir.point_count();
  const Index k = 2 * d + 2;  // extension on each side: more than any stage or filter reaches
  Direction ext;
  ext.degree = dir.degree;
  ext.periodic = false;
  LevelOptions eopt = opt;
  eopt.ratios.clear();
  const Index N = n + 2 * k;
  for (Index c = 0; c < N + d; ++c) {
    Index src = ((c - off - k) % n + n) % n;
    ext.intervals.push_back(dir.intervals[std::size_t(src)]);
    eopt.ratios.push_back(opt.ratios.empty() ? opt.ratio : opt.ratios[std::size_t(src)]);
  }
  Stage extend = make_stage("extend", n);
  for (Index j = 0; j < N; ++j) extend.add_copy(((j - k) % n + n) % n);
  OpenLevel r = plan_open(ext, eopt);
  Stage period = make_stage("period", Index(r.anchors.size()));
  Index first = -1;
  for (Index p = 0; p < Index(r.anchors.size()); ++p) {
    Index c = r.anchors[std::size_t(p)].interval;
    if (c >= k + off && c < k + off + n) {
      if (first < 0) first = p;
      period.add_copy(p);
    }
  }
  const Index count = period.output_size();
  if (first < 0 || first + off + count > Index(r.out_intervals.size()))
    throw std::logic_error("periodic level: the period is not inside the extended output");
  plan.output.intervals.assign(r.out_intervals.begin() + first + off,
                               r.out_intervals.begin() + first + off + count);
  plan.stages.push_back(std::move(extend));
  for (auto& s : r.stages) plan.stages.push_back(std::move(s));
  plan.stages.push_back(std::move(period));
  return plan;
}

namespace {
// A point that is a sparse combination of input points: composing the stages on these gives
// the level's combined weights.
struct Combination {
  std::vector<std::pair<Index, double>> terms;  // sorted by index
};
}  // namespace

template <>
struct PointOps<Combination> {
  static Combination scaled(double w, const Combination& p) {
    Combination r = p;
    for (auto& t : r.terms) t.second *= w;
    return r;
  }
  static void add_scaled(Combination& acc, double w, const Combination& p) {
    std::vector<std::pair<Index, double>> merged;
    merged.reserve(acc.terms.size() + p.terms.size());
    auto a = acc.terms.begin(), ae = acc.terms.end();
    auto b = p.terms.begin(), be = p.terms.end();
    while (a != ae || b != be) {
      if (b == be || (a != ae && a->first < b->first)) {
        merged.push_back(*a++);
      } else if (a == ae || b->first < a->first) {
        merged.emplace_back(b->first, w * b->second);
        ++b;
      } else {
        merged.emplace_back(a->first, a->second + w * b->second);
        ++a;
        ++b;
      }
    }
    acc.terms = std::move(merged);
  }
};

std::vector<std::vector<std::pair<Index, double>>> combined_terms(const LevelPlan& plan) {
  std::vector<Combination> unit(std::size_t(plan.input_points()));
  for (Index i = 0; i < plan.input_points(); ++i) unit[std::size_t(i)].terms = {{i, 1.0}};
  auto out = apply_stages<Combination>(plan.stages, unit);
  std::vector<std::vector<std::pair<Index, double>>> rows;
  rows.reserve(out.size());
  for (auto& c : out) {
    std::vector<std::pair<Index, double>> t;
    for (auto& e : c.terms)
      if (e.second != 0.0) t.push_back(e);
    rows.push_back(std::move(t));
  }
  return rows;
}

Eigen::SparseMatrix<double, Eigen::RowMajor> combined_matrix(const LevelPlan& plan) {
  auto rows = combined_terms(plan);
  std::vector<Eigen::Triplet<double>> trip;
  for (std::size_t r = 0; r < rows.size(); ++r)
    for (auto& [c, w] : rows[r]) trip.emplace_back(Index(r), c, w);
  Eigen::SparseMatrix<double, Eigen::RowMajor> M(Index(rows.size()), plan.input_points());
  M.setFromTriplets(trip.begin(), trip.end());
  return M;
}

const char* to_string(Multiplicity m) {
  switch (m) {
    case Multiplicity::preserve: return "preserve";
    case Multiplicity::grow: return "grow";
    case Multiplicity::filter: return "filter";
  }
  return "?";
}
const char* to_string(Variant v) {
  switch (v) {
    case Variant::three_point: return "three-point";
    case Variant::two_point: return "two-point";
    case Variant::in_place: return "in-place";
    case Variant::two_stage: return "two-stage";
  }
  return "?";
}
Multiplicity multiplicity_from_string(const std::string& s) {
  for (auto m : {Multiplicity::preserve, Multiplicity::grow, Multiplicity::filter})
    if (s == to_string(m)) return m;
  throw UsageError("unknown multiplicity policy '" + s + "' (preserve, grow or filter)");
}
Variant variant_from_string(const std::string& s) {
  for (auto v : {Variant::three_point, Variant::two_point, Variant::in_place, Variant::two_stage})
    if (s == to_string(v)) return v;
  throw UsageError("unknown variant '" + s + "' (three-point, two-point, in-place or two-stage)");
}

}  // namespace nurbsub
