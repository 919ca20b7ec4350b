#pragma once
// The per-face rules of one refined point (docs/spec/quad-meshes.md §2), written once for any
// scalar type: the planner builds its tables in double; the tests build the same rows in exact
// rational arithmetic and compare.
//
// For a refined point p and a refined quad g = (p, q_u, q_uv, q_v) at it, each of the two
// directions p -> q_u and p -> q_v has a parity (whether p is an old or a new knot along it)
// and two knot windows: x, the refined intervals along the line p -> q -> ... read on g's side
// (walking quad to quad, turning around extraordinary vertices), and y, the same line the
// other way from p, read on the same side. The half rule gives (s, w) per direction, g
// contributes s_u s_v p + w_u s_v q_u + s_u w_v q_v + w_u w_v q_uv, and the row of p is the sum
// over its quads divided by the sum of their weights.
//
// Refined points are numbered as refine_topology numbers them: vertex v, then edge points
// V + e, then face points V + E + f; refined halfedge 4 h + j is corner j of the quad at input
// halfedge h. Everything here is a formula of the input topology: the refined mesh is never
// built.
#include <cmath>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "nurbsub/kernel/errors.hpp"
#include "nurbsub/quad/ev_rule.hpp"
#include "nurbsub/quad/topology.hpp"

namespace nurbsub::per_face {

// 0: an input vertex, 1: an edge point, 2: a face point.
inline int point_type(const PolyTopology& t, Index v) {
  return v < t.vertex_count ? 0 : v < t.vertex_count + t.edge_count ? 1 : 2;
}

inline int refined_valence(const PolyTopology& t, Index v) {
  const int ty = point_type(t, v);
  return ty == 0 ? t.valence[v] : ty == 1 ? 4 : int(t.face_size(v - t.vertex_count - t.edge_count));
}

// Whether p is a new knot along the direction p -> q (1) or an old one (0).
inline int parity(const PolyTopology& t, Index p, Index q) {
  const int tp = point_type(t, p);
  return tp == 0 ? 0 : tp == 2 ? 1 : (point_type(t, q) == 0 ? 1 : 0);
}

// The refined quads at p (ring: the refined halfedge out of p in each), its edge neighbours
// en[k] (the far end of ring[k]) and diagonal neighbours dn[k] (opposite p in quad k), in
// rotation order.
struct Neighbourhood {
  std::vector<Index> ring, en, dn;
};

inline void neighbourhood(const PolyTopology& t, Index p, Neighbourhood& nb) {
  const Index nV = t.vertex_count, nE = t.edge_count;
  nb.ring.clear();
  nb.en.clear();
  nb.dn.clear();
  const int tp = point_type(t, p);
  if (tp == 0) {
    const Index h0 = t.vertex_halfedge[p];
    Index h = h0;
    do {
      nb.ring.push_back(4 * h);
      nb.en.push_back(nV + t.edge[h]);
      nb.dn.push_back(nV + nE + t.face(h));
      h = t.twin[t.prev(h)];
    } while (h != h0 && Index(nb.ring.size()) <= t.halfedge_count());
  } else if (tp == 1) {
    const Index c = t.edge_halfedge[p - nV], tw = t.twin[c];
    const Index nc = t.next(c), nt = t.next(tw);
    nb.ring = {4 * c + 1, 4 * nt + 3, 4 * tw + 1, 4 * nc + 3};
    nb.en = {nV + nE + t.face(c), t.from[c], nV + nE + t.face(tw), t.from[nc]};
    nb.dn = {nV + t.edge[t.prev(c)], nV + t.edge[nt], nV + t.edge[t.prev(tw)], nV + t.edge[nc]};
  } else {
    const Index f = p - nV - nE, h0 = t.first_halfedge(f);
    for (Index k = 0; k < t.face_size(f); ++k) {
      const Index h = h0 + k;
      nb.ring.push_back(4 * h + 2);
      nb.en.push_back(nV + t.edge[t.prev(h)]);
      nb.dn.push_back(t.from[h]);
    }
  }
}

// The refined intervals a level reads: one constant (uniform knots, midpoints), or one per
// refined halfedge (quad h has sides near(h) (V-E and F-E) and far(prev h) (E-F and E-V)).
template <class S>
struct RefinedIntervals {
  const PolyTopology* t = nullptr;
  int degree = 3;
  bool uniform = true;
  S part{};
  std::vector<S> len;

  // left/right: the two parts of every input edge (EdgeKnots' left and right, or exact ones).
  RefinedIntervals(const PolyTopology& topology, int d, const std::vector<S>& left,
                   const std::vector<S>& right)
      : t(&topology), degree(d) {
    part = left.empty() ? S(0) : left[0];
    for (std::size_t e = 0; e < left.size() && uniform; ++e)
      uniform = left[e] == part && right[e] == part;
    if (uniform) return;
    const Index nH = topology.halfedge_count();
    len.resize(std::size_t(4 * nH));
    auto near = [&](Index h) { return topology.canonical(h) ? left[topology.edge[h]] : right[topology.edge[h]]; };
    auto far = [&](Index h) { return topology.canonical(h) ? right[topology.edge[h]] : left[topology.edge[h]]; };
    for (Index h = 0; h < nH; ++h) {
      const S a = near(h), b = far(topology.prev(h));
      len[4 * h + 0] = a;
      len[4 * h + 1] = b;
      len[4 * h + 2] = a;
      len[4 * h + 3] = b;
    }
  }

  // refine_topology's twin of refined halfedge 4 h + j, by formula.
  Index rtwin(Index x) const {
    const Index h = x >> 2;
    switch (x & 3) {
      case 0: return 4 * t->next(t->twin[h]) + 3;
      case 1: return 4 * t->next(h) + 2;
      case 2: return 4 * t->prev(h) + 1;
      default: return 4 * t->twin[t->prev(h)];
    }
  }
  static Index qnext(Index h) { return (h & ~Index(3)) | ((h + 1) & 3); }
  static Index qprev(Index h) { return (h & ~Index(3)) | ((h + 3) & 3); }

  // Walls (walls.hpp): per input edge, whether a window stops there and is mirrored (the knots
  // of the mesh reflected across it); boundary edges always are. Null: none, and no boundary.
  const std::vector<char>* wall = nullptr;
  bool has_boundary = false;

  // Whether crossing refined halfedge x leaves the mesh or crosses a wall: x runs along input
  // edge edge[h] (x = 4 h) or edge[prev h] (x = 4 h + 3); the inner edges never do.
  bool stops(Index x) const {
    const int j = int(x & 3);
    if (j == 1 || j == 2) return false;
    const Index h = j == 0 ? (x >> 2) : t->prev(x >> 2);
    return t->twin[h] < 0 || (wall && (*wall)[std::size_t(t->edge[h])]);
  }

  // The four windows of the quad whose refined halfedge out of p is c: x_u, y_u, x_v, y_v,
  // `degree` intervals each, nearest first; mirrored at walls.
  void windows(Index c, S* w) const {
    const int d = degree;
    if (uniform) {
      for (int j = 0; j < 4 * d; ++j) w[j] = part;
      return;
    }
    if (!wall && !has_boundary) {
      auto fwd = [&](Index h, S* out) {
        for (int j = 0; j < d; ++j) {
          out[j] = len[std::size_t(h)];
          h = qnext(rtwin(qnext(h)));
        }
      };
      auto rev = [&](Index h, S* out) {
        for (int j = 0; j < d; ++j) {
          out[j] = len[std::size_t(h)];
          h = qprev(rtwin(qprev(h)));
        }
      };
      fwd(c, w);
      rev(qprev(rtwin(qprev(c))), w + d);
      rev(qprev(c), w + 2 * d);
      fwd(qnext(rtwin(c)), w + 3 * d);
      return;
    }
    // Each line read both ways from p until d intervals or a wall, then unfolded.
    struct Side {
      std::vector<S> v;
      bool ended = false;
    };
    auto fwd = [&](Index h, Side& out) {
      while (int(out.v.size()) < d) {
        out.v.push_back(len[std::size_t(h)]);
        if (stops(qnext(h))) return void(out.ended = true);
        h = qnext(rtwin(qnext(h)));
      }
    };
    auto rev = [&](Index h, Side& out) {
      while (int(out.v.size()) < d) {
        out.v.push_back(len[std::size_t(h)]);
        if (stops(qprev(h))) return void(out.ended = true);
        h = qprev(rtwin(qprev(h)));
      }
    };
    Side xu, yu, xv, yv;
    fwd(c, xu);
    if (stops(qprev(c))) yu.ended = true; else rev(qprev(rtwin(qprev(c))), yu);
    rev(qprev(c), xv);
    if (stops(c)) yv.ended = true; else fwd(qnext(rtwin(c)), yv);
    unfold_window(xu.v, xu.ended, yu.v, yu.ended, d, w);
    unfold_window(yu.v, yu.ended, xu.v, xu.ended, d, w + d);
    unfold_window(xv.v, xv.ended, yv.v, yv.ended, d, w + 2 * d);
    unfold_window(yv.v, yv.ended, xv.v, xv.ended, d, w + 3 * d);
  }

  // d intervals forward along a line from a point: `fwd` read forward (nearest first) and
  // `back` backward, each ended by a wall or cut at d; beyond a wall the line is mirrored.
  static void unfold_window(const std::vector<S>& fwd, bool fwd_end, const std::vector<S>& back,
                            bool back_end, int d, S* out) {
    const Index b = Index(back.size()), n = b + Index(fwd.size());
    for (int i = 0; i < d; ++i) {
      const Index pos = b + i;
      Index idx = pos;
      if (pos >= n) {
        if (!fwd_end) throw std::logic_error("unfold_window: a window cut short");
        if (back_end) {
          const Index r = pos % (2 * n);
          idx = r < n ? r : 2 * n - 1 - r;
        } else {
          idx = 2 * n - 1 - pos;
        }
      }
      out[i] = idx < b ? back[std::size_t(b - 1 - idx)] : fwd[std::size_t(idx - b)];
    }
  }
};

template <class S>
S window_sum(const S* v, int from, int to) {
  S a(0);
  for (int i = from; i < to; ++i) a += v[i];
  return a;
}

// (half of the self weight, weight of the neighbour) of one direction.
template <class S>
struct Half {
  S s, w;
};

// The half rule of stage L (0: refine) for a direction of parity `par`, windows x and y.
template <class S>
Half<S> half_rule(int L, int par, int d, const S* x, const S* y) {
  if (L == 0) {
    if (par == 0) return {S(1) / S(2), S(0)};
    const S sy = window_sum(y, 0, d);
    return {S(0), sy / (window_sum(x, 0, d) + sy)};
  }
  if (par == L % 2) return {S(1) / S(2), S(0)};
  const S den = window_sum(x, 0, d - L) + window_sum(y, 0, d - L);
  return {(window_sum(x, 0, L) + window_sum(y, 0, L)) / (S(2) * den), window_sum(y, L, d - L) / den};
}

template <class S>
using RowOf = std::vector<std::pair<Index, S>>;

// Scratch space reused from point to point.
template <class S>
struct PointScratch {
  std::vector<S> win, acc;
  std::vector<double> win_double;  // the windows as the EV rule sees them
  std::vector<Index> src, prior;
};

// The rows of refined point p at every stage: rows[0] refine, rows[s] smoothing stage s
// (s = 1 .. m), and rows[m + 1] the rule's final stage when it has one (a copy except at an EV
// that is an input vertex). Sources are refined indices (the refine stage reads only input
// vertices). Throws InputError when a row gets no usable weight. Rules that override rows or
// add a final stage see and return double rows, so they are for S = double only.
//
// `plain` (per refined point, optional): sources that take no EV multiplier whatever their
// valence (points on walls: boundaries and sharp lines, walls.hpp).
template <class S>
void point_rows(const PolyTopology& t, const RefinedIntervals<S>& ri, const EvRule& rule,
                Index p, const Neighbourhood& nb, PointScratch<S>& sc, std::vector<RowOf<S>>& rows,
                const std::vector<char>* plain = nullptr) {
  const int d = ri.degree, m = (d - 1) / 2;
  const Index nV = t.vertex_count;
  const bool has_final = rule.has_final_stage(d);
  const bool overrides = rule.overrides_rows();
  if constexpr (!std::is_same_v<S, double>) {
    if (has_final || overrides)
      throw std::logic_error("point_rows: rules that override rows work in double only");
  }
  const Index n = Index(nb.ring.size());
  sc.win.resize(std::size_t(4 * d * n));
  for (Index k = 0; k < n; ++k) ri.windows(nb.ring[std::size_t(k)], sc.win.data() + 4 * d * k);
  const double* wd = nullptr;
  if constexpr (std::is_same_v<S, double>) {
    wd = sc.win.data();
  } else {
    sc.win_double.resize(sc.win.size());
    for (std::size_t j = 0; j < sc.win.size(); ++j) sc.win_double[j] = sc.win[j].get_d();
    wd = sc.win_double.data();
  }
  // Sources by slot: 0 the point itself, 1 + k edge neighbour k, 1 + n + k diagonal neighbour
  // k; corner k contributes to slots 0, 1 + k, 1 + (k + 1) % n and 1 + n + k (its q_v is the
  // next corner's q_u).
  sc.src.resize(std::size_t(1 + 2 * n));
  sc.src[0] = p;
  for (Index k = 0; k < n; ++k) {
    sc.src[std::size_t(1 + k)] = nb.en[std::size_t(k)];
    sc.src[std::size_t(1 + n + k)] = nb.dn[std::size_t(k)];
  }
  const bool p_is_ev = refined_valence(t, p) != 4;
  rows.resize(std::size_t(m + 1 + (has_final ? 1 : 0)));
  double theta = 1.0;
  for (int s = 0; s <= m; ++s) {
    sc.acc.assign(std::size_t(1 + 2 * n), S(0));
    bool ev_source = false;
    for (Index k = 0; k < n; ++k) {
      const Index qu = nb.en[std::size_t(k)], qv = nb.en[std::size_t(k + 1 == n ? 0 : k + 1)];
      const S* w = sc.win.data() + 4 * d * k;
      const Half<S> hu = half_rule<S>(s, parity(t, p, qu), d, w, w + d);
      const Half<S> hv = half_rule<S>(s, parity(t, p, qv), d, w + 2 * d, w + 3 * d);
      const S wt0[4] = {hu.s * hv.s, hu.w * hv.s, hu.s * hv.w, hu.w * hv.w};
      const std::size_t slot[4] = {0, std::size_t(1 + k), std::size_t(1 + (k + 1 == n ? 0 : k + 1)),
                                   std::size_t(1 + n + k)};
      for (std::size_t j = 0; j < 4; ++j) {
        S wt = wt0[j];
        if (wt == 0) continue;
        const int val = refined_valence(t, sc.src[slot[j]]);
        if (val != 4 && !(plain && (*plain)[std::size_t(sc.src[slot[j]])])) {
          ev_source = true;
          EvTerm term;
          term.degree = d;
          term.stage = s;
          term.source_valence = val;
          term.relation = j == 0 ? EvRelation::self : j == 3 ? EvRelation::diagonal : EvRelation::edge;
          const double* wk = wd + 4 * d * k;
          term.x_u = {wk, std::size_t(d)};
          term.y_u = {wk + d, std::size_t(d)};
          term.x_v = {wk + 2 * d, std::size_t(d)};
          term.y_v = {wk + 3 * d, std::size_t(d)};
          wt *= S(rule.multiplier(term));
        }
        sc.acc[slot[j]] += wt;
      }
    }
    // A copy stays a copy whatever the multiplier on the point itself (Catmull-Clark's alpha
    // is 0 at valence 3: it must not empty the refine stage's copy of the old vertex).
    bool copy = true;
    for (std::size_t j = 1; j < sc.acc.size(); ++j) copy = copy && sc.acc[j] == 0;
    if (copy) sc.acc[0] = S(1);
    S total(0);
    for (const S& a : sc.acc) total += a;
    bool usable = total > 0;
    if constexpr (std::is_same_v<S, double>) usable = usable && std::isfinite(total);
    if (!usable)
      throw InputError("vertex " + std::to_string(p) + " of the refined mesh gets no usable "
                       "weights in stage " + std::to_string(s));
    for (S& a : sc.acc) a /= total;
    RowOf<S>& row = rows[std::size_t(s)];
    row.clear();
    for (std::size_t j = 0; j < sc.acc.size(); ++j)
      if (sc.acc[j] != 0) row.push_back({sc.src[j], sc.acc[j]});
    double self = 0;
    if constexpr (std::is_same_v<S, double>) {
      self = sc.acc[0];
      if (s > 0 && overrides && (p_is_ev || ev_source)) {
        EvRowContext ctx;
        ctx.degree = d;
        ctx.stage = s;
        ctx.target = p;
        ctx.target_valence = refined_valence(t, p);
        ctx.edge_neighbours = nb.en;
        ctx.diagonal_neighbours = nb.dn;
        rule.override_row(ctx, row);
        self = 0;
        for (const auto& tw : row)
          if (tw.first == p) self += tw.second;
      }
    }
    // In the refine stage only old vertices keep themselves (V is a copy of the old vertex).
    theta *= s == 0 ? (p < nV ? 1.0 : 0.0) : self;
  }
  if constexpr (std::is_same_v<S, double>) {
    if (has_final) {
      RowOf<S>& row = rows[std::size_t(m + 1)];
      row.assign(1, {p, 1.0});
      if (p_is_ev && p < nV) {
        // The old faces' corners opposite p (two steps along each face from p).
        sc.prior.clear();
        const Index c0 = t.vertex_halfedge[p];
        Index c = c0;
        do {
          sc.prior.push_back(t.from[t.next(t.next(c))]);
          c = t.rotate(c);
        } while (c != c0);
        EvRowContext ctx;
        ctx.degree = d;
        ctx.stage = m + 1;
        ctx.target = p;
        ctx.target_valence = refined_valence(t, p);
        ctx.edge_neighbours = nb.en;
        ctx.diagonal_neighbours = nb.dn;
        ctx.prior_diagonal_neighbours = sc.prior;
        ctx.theta = theta;
        rule.final_row(ctx, row);
      }
    }
  }
}

}  // namespace nurbsub::per_face
