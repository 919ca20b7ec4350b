// The per-face rules of EXTRAORDINARY.md Section 2 as weight tables.
//
// For a refined point p and a refined quad g = (p, q_u, q_uv, q_v) at it, each of the two
// directions p -> q_u and p -> q_v has a parity (whether p is an old or a new knot along it)
// and two knot windows: x, the refined intervals along the line p -> q -> ... read on g's side
// (walking quad to quad, turning around extraordinary vertices), and y, the same line the
// other way from p, read on the same side. The half rule gives (s, w) per direction, g
// contributes s_u s_v p + w_u s_v q_u + s_u w_v q_v + w_u w_v q_uv, and the row of p is the sum
// over its quads divided by the sum of their weights.
#include "nurbsub/quad/quad_level.hpp"

#include <cmath>
#include <sstream>

#include "nurbsub/kernel/errors.hpp"
#include "nurbsub/quad/quad_mesh.hpp"

namespace nurbsub {
namespace {

// (half of the self weight, weight of the neighbour) of one direction.
struct Half {
  double s, w;
};

double sum(const double* v, int from, int to) {
  double a = 0;
  for (int i = from; i < to; ++i) a += v[i];
  return a;
}

// The half rule of stage L (0: refine) for a direction of parity `par`, windows x and y.
Half half_rule(int L, int par, int d, const double* x, const double* y) {
  if (L == 0) {
    if (par == 0) return {0.5, 0.0};
    const double sy = sum(y, 0, d);
    return {0.0, sy / (sum(x, 0, d) + sy)};
  }
  if (par == L % 2) return {0.5, 0.0};
  const double den = sum(x, 0, d - L) + sum(y, 0, d - L);
  return {(sum(x, 0, L) + sum(y, 0, L)) / (2 * den), sum(y, L, d - L) / den};
}

void add_term(Row& row, Index src, double w) {
  for (auto& t : row)
    if (t.first == src) {
      t.second += w;
      return;
    }
  row.push_back({src, w});
}

void append(Stage& s, const Row& row) {
  for (const auto& [src, w] : row) {
    s.source.push_back(src);
    s.weight.push_back(w);
  }
  s.row_start.push_back(Index(s.source.size()));
}

Stage make_stage(std::string name, Index input_size, Index rows, Index terms) {
  Stage s;
  s.name = std::move(name);
  s.input_size = input_size;
  s.row_start.reserve(std::size_t(rows + 1));
  s.source.reserve(std::size_t(terms));
  s.weight.reserve(std::size_t(terms));
  return s;
}

std::string edge_name(const PolyTopology& t, Index e) {
  std::ostringstream m;
  const Index h = t.edge_halfedge[e];
  m << "edge " << e << " (vertices " << t.from[h] << " - " << t.to(h) << ")";
  return m.str();
}

}  // namespace

QuadLevel plan_quad_level(const PolyTopology& t, const EdgeKnots& knots, int d,
                          const EvRule& rule) {
  if (d < 1 || d > kMaxDegree)
    throw InputError("degree " + std::to_string(d) + " is out of range (1 .. " +
                     std::to_string(kMaxDegree) + ")");
  if (d % 2 == 0)
    throw InputError("even degree " + std::to_string(d) +
                     " on a mesh with extraordinary vertices: non-uniform even-degree rules at "
                     "extraordinary vertices are not published (Cashman et al. 2009 leave them "
                     "to future work; see docs/quad-meshes.md)");
  for (Index h = 0; h < t.halfedge_count(); ++h)
    if (t.twin[h] < 0)
      throw InputError(edge_name(t, t.edge[h]) +
                       " is on the boundary: meshes with boundary are not handled by the quad "
                       "path yet");
  {
    std::vector<char> seen(64, 0);
    auto check = [&](int n) {
      if (n == 4) return;
      if (n < int(seen.size()) && seen[std::size_t(n)]) return;
      if (n < int(seen.size())) seen[std::size_t(n)] = 1;
      rule.check(d, n);
    };
    for (int n : t.valence) check(n);
    for (Index f = 0; f < t.face_count(); ++f) check(int(t.face_size(f)));
  }
  const int m = (d - 1) / 2;
  QuadLevel L;
  L.degree = d;
  L.output = refine_topology(t);
  const PolyTopology& r = L.output;
  const Index nV = t.vertex_count, nE = t.edge_count, N = r.vertex_count;
  const Index nH = t.halfedge_count();
  // Refined interval of every refined halfedge: quad h has sides near(h) (V-E and F-E) and
  // far(prev h) (E-F and E-V).
  std::vector<double> len(std::size_t(4 * nH));
  for (Index h = 0; h < nH; ++h) {
    const double a = knots.near(t, h), b = knots.far(t, t.prev(h));
    len[4 * h + 0] = a;
    len[4 * h + 1] = b;
    len[4 * h + 2] = a;
    len[4 * h + 3] = b;
  }
  L.output_intervals.resize(std::size_t(r.edge_count));
  for (Index e = 0; e < r.edge_count; ++e) L.output_intervals[e] = len[r.edge_halfedge[e]];

  auto type = [&](Index v) { return v < nV ? 0 : v < nV + nE ? 1 : 2; };
  auto parity = [&](Index p, Index q) {
    const int tp = type(p);
    return tp == 0 ? 0 : tp == 2 ? 1 : (type(q) == 0 ? 1 : 0);
  };
  auto qnext = [](Index h) { return (h & ~Index(3)) | ((h + 1) & 3); };
  auto qprev = [](Index h) { return (h & ~Index(3)) | ((h + 3) & 3); };
  // x_j forward from halfedge h (along its direction, on its face's side) and backward.
  auto walk_fwd = [&](Index h, double* out) {
    for (int j = 0; j < d; ++j) {
      out[j] = len[h];
      h = qnext(r.twin[qnext(h)]);
    }
  };
  auto walk_rev = [&](Index h, double* out) {
    for (int j = 0; j < d; ++j) {
      out[j] = len[h];
      h = qprev(r.twin[qprev(h)]);
    }
  };

  const bool has_final = rule.has_final_stage(d);
  const bool overrides = rule.overrides_rows();
  L.stages.push_back(make_stage("refine", nV, N, 3 * N));
  for (int s = 1; s <= m; ++s) L.stages.push_back(make_stage("smooth " + std::to_string(s), N, N, 9 * N));
  Stage final_stage;
  if (has_final) final_stage = make_stage("final", N, N, N);

  std::vector<Index> ring, en, dn;
  std::vector<double> win;  // per corner: x_u, y_u, x_v, y_v, d each
  Row row;
  for (Index p = 0; p < N; ++p) {
    ring.clear();
    const Index x0 = r.vertex_halfedge[p];
    Index x = x0;
    do {
      ring.push_back(x);
      x = r.twin[qprev(x)];
    } while (x != x0 && Index(ring.size()) <= 4 * N);
    const Index n = Index(ring.size());
    win.resize(std::size_t(4 * d * n));
    en.resize(std::size_t(n));
    dn.resize(std::size_t(n));
    for (Index k = 0; k < n; ++k) {
      const Index c = ring[k];
      double* w = win.data() + 4 * d * k;
      walk_fwd(c, w);
      walk_rev(qprev(r.twin[qprev(c)]), w + d);
      walk_rev(qprev(c), w + 2 * d);
      walk_fwd(qnext(r.twin[c]), w + 3 * d);
      en[k] = r.from[qnext(c)];
      dn[k] = r.from[qnext(qnext(c))];
    }
    const bool p_is_ev = r.valence[p] != 4;
    double theta = 1.0;
    for (int s = 0; s <= m; ++s) {
      row.clear();
      double total = 0;
      bool ev_source = false;
      for (Index k = 0; k < n; ++k) {
        const Index c = ring[k];
        const Index qu = en[k], quv = dn[k], qv = r.from[qprev(c)];
        const double* w = win.data() + 4 * d * k;
        const Half hu = half_rule(s, parity(p, qu), d, w, w + d);
        const Half hv = half_rule(s, parity(p, qv), d, w + 2 * d, w + 3 * d);
        const std::array<std::pair<Index, double>, 4> terms{{{p, hu.s * hv.s},
                                                             {qu, hu.w * hv.s},
                                                             {qv, hu.s * hv.w},
                                                             {quv, hu.w * hv.w}}};
        for (int j = 0; j < 4; ++j) {
          auto [src, wt] = terms[std::size_t(j)];
          if (wt == 0) continue;
          const int val = r.valence[src];
          if (val != 4) {
            ev_source = true;
            EvTerm term;
            term.degree = d;
            term.stage = s;
            term.source_valence = val;
            term.relation = j == 0 ? EvRelation::self : j == 3 ? EvRelation::diagonal
                                                               : EvRelation::edge;
            term.x_u = {w, std::size_t(d)};
            term.y_u = {w + d, std::size_t(d)};
            term.x_v = {w + 2 * d, std::size_t(d)};
            term.y_v = {w + 3 * d, std::size_t(d)};
            wt *= rule.multiplier(term);
          }
          add_term(row, src, wt);
          total += wt;
        }
      }
      // A copy stays a copy whatever the multiplier on the point itself (Catmull-Clark's alpha
      // is 0 at valence 3: it must not empty the refine stage's copy of the old vertex).
      if (row.size() == 1 && row[0].first == p) {
        row[0].second = 1.0;
        total = 1.0;
      }
      if (!(total > 0) || !std::isfinite(total))
        throw InputError("vertex " + std::to_string(p) + " of the refined mesh gets no usable "
                         "weights in stage " + std::to_string(s) + " (sum " +
                         std::to_string(total) + ")");
      double self = 0;
      for (auto& tw : row) {
        tw.second /= total;
        if (tw.first == p) self = tw.second;
      }
      if (s > 0 && overrides && (p_is_ev || ev_source)) {
        EvRowContext ctx;
        ctx.degree = d;
        ctx.stage = s;
        ctx.target = p;
        ctx.target_valence = r.valence[p];
        ctx.edge_neighbours = en;
        ctx.diagonal_neighbours = dn;
        rule.override_row(ctx, row);
        self = 0;
        for (auto& tw : row)
          if (tw.first == p) self = tw.second;
      }
      // In the refine stage only old vertices keep themselves (V is a copy of the old vertex).
      theta *= s == 0 ? (p < nV ? 1.0 : 0.0) : self;
      append(L.stages[std::size_t(s)], row);
    }
    if (has_final) {
      row.assign(1, {p, 1.0});
      if (p_is_ev && p < nV) {
        EvRowContext ctx;
        ctx.degree = d;
        ctx.stage = m + 1;
        ctx.target = p;
        ctx.target_valence = r.valence[p];
        ctx.edge_neighbours = en;
        ctx.diagonal_neighbours = dn;
        ctx.theta = theta;
        rule.final_row(ctx, row);
      }
      append(final_stage, row);
    }
  }
  if (has_final) L.stages.push_back(std::move(final_stage));
  return L;
}

namespace {

struct Prepared {
  int degree;
  std::shared_ptr<const EvRule> rule;
  PolyTopology topology;
  EdgeKnots knots;
};

Prepared prepare(const Mesh& mesh, const QuadOptions& opt) {
  Prepared p;
  p.degree = opt.degree != 0 ? opt.degree : stored_degree(mesh).value_or(3);
  p.rule = opt.ev_rule ? opt.ev_rule : default_ev_rule(p.degree);
  p.topology = topology_from_mesh(mesh);
  const Strips s = find_strips(p.topology);
  p.knots = read_edge_knots(mesh, p.topology, s, opt.ratio);
  return p;
}

// Knots for the next level: midpoint (no strips needed) or the options' ratio per strip.
EdgeKnots next_knots(const PolyTopology& t, std::vector<double> intervals, double ratio) {
  if (ratio == 0.5) {
    EdgeKnots k;
    k.left.resize(intervals.size());
    for (std::size_t e = 0; e < intervals.size(); ++e) k.left[e] = 0.5 * intervals[e];
    k.right.resize(intervals.size());
    for (std::size_t e = 0; e < intervals.size(); ++e) k.right[e] = intervals[e] - k.left[e];
    k.interval = std::move(intervals);
    return k;
  }
  return split_intervals(t, find_strips(t), std::move(intervals), ratio);
}

template <class P>
std::vector<P> run_levels(Prepared& pr, std::vector<P> pts, int levels,
                          std::vector<double>& intervals, double ratio) {
  for (int l = 0; l < levels; ++l) {
    QuadLevel L = plan_quad_level(pr.topology, pr.knots, pr.degree, *pr.rule);
    pts = apply_stages<P>(L.stages, std::span<const P>(pts));
    pr.topology = std::move(L.output);
    intervals = L.output_intervals;
    if (l + 1 < levels) pr.knots = next_knots(pr.topology, std::move(L.output_intervals), ratio);
  }
  return pts;
}

}  // namespace

QuadLevel plan_quad_level(const Mesh& mesh, const QuadOptions& opt) {
  Prepared p = prepare(mesh, opt);
  return plan_quad_level(p.topology, p.knots, p.degree, *p.rule);
}

Eigen::SparseMatrix<double, Eigen::RowMajor> quad_level_matrix(const QuadLevel& level) {
  using M = Eigen::SparseMatrix<double, Eigen::RowMajor>;
  M acc;
  bool first = true;
  for (const Stage& s : level.stages) {
    std::vector<Eigen::Triplet<double>> trip;
    trip.reserve(s.weight.size());
    for (Index row = 0; row < s.output_size(); ++row) {
      auto src = s.sources(row);
      auto w = s.weights(row);
      for (std::size_t k = 0; k < src.size(); ++k) trip.emplace_back(row, src[k], w[k]);
    }
    M sm(s.output_size(), s.input_size);
    sm.setFromTriplets(trip.begin(), trip.end());
    if (first) {
      acc = sm;
      first = false;
    } else {
      acc = M(sm * acc);
    }
  }
  return acc;
}

Mesh mesh_from_topology(const PolyTopology& t, const std::vector<std::array<double, 3>>& points) {
  Mesh mesh;
  mesh.reserve(std::size_t(t.vertex_count), std::size_t(t.edge_count), std::size_t(t.face_count()));
  for (const auto& p : points) mesh.add_vertex(Mesh::Point(p[0], p[1], p[2]));
  std::vector<Mesh::VertexHandle> vs;
  for (Index f = 0; f < t.face_count(); ++f) {
    vs.clear();
    const Index h0 = t.first_halfedge(f);
    for (Index k = 0; k < t.face_size(f); ++k) vs.push_back(Mesh::VertexHandle(int(t.from[h0 + k])));
    if (!mesh.add_face(vs).is_valid())
      throw std::logic_error("mesh_from_topology: face " + std::to_string(f) + " was refused");
  }
  return mesh;
}

Mesh subdivide_quad_mesh(const Mesh& mesh, const QuadOptions& opt) {
  if (opt.levels < 0) throw InputError("levels must not be negative");
  Prepared pr = prepare(mesh, opt);
  const std::vector<double> weights = vertex_weights(mesh);
  for (std::size_t i = 0; i < weights.size(); ++i)
    if (!(weights[i] > 0) || !std::isfinite(weights[i]))
      throw InputError("vertex " + std::to_string(i) + ": weight " + std::to_string(weights[i]) +
                       " is not a positive finite number");
  std::vector<double> intervals = edge_intervals(mesh);
  std::vector<std::array<double, 3>> out;
  std::vector<double> out_w;
  if (weights.empty()) {
    std::vector<std::array<double, 3>> pts;
    pts.reserve(mesh.n_vertices());
    for (auto v : mesh.vertices()) {
      const auto& q = mesh.point(v);
      pts.push_back({q[0], q[1], q[2]});
    }
    out = run_levels(pr, std::move(pts), opt.levels, intervals, opt.ratio);
  } else {
    std::vector<std::array<double, 4>> pts;
    for (auto v : mesh.vertices()) {
      const auto& q = mesh.point(v);
      const double w = weights[std::size_t(v.idx())];
      pts.push_back({w * q[0], w * q[1], w * q[2], w});
    }
    auto h = run_levels(pr, std::move(pts), opt.levels, intervals, opt.ratio);
    for (const auto& q : h) {
      out.push_back({q[0] / q[3], q[1] / q[3], q[2] / q[3]});
      out_w.push_back(q[3]);
    }
  }
  if (opt.levels == 0) return mesh;
  Mesh res = mesh_from_topology(pr.topology, out);
  // Intervals by edge: each face's halfedges found by their first vertex.
  std::vector<double> per_edge(res.n_edges(), 1.0);
  for (auto f : res.faces()) {
    const Index h0 = pr.topology.first_halfedge(f.idx());
    for (auto h : res.fh_range(f)) {
      const Index v = res.from_vertex_handle(h).idx();
      for (Index k = 0; k < pr.topology.face_size(f.idx()); ++k)
        if (pr.topology.from[h0 + k] == v) per_edge[std::size_t(res.edge_handle(h).idx())] =
            intervals[std::size_t(pr.topology.edge[h0 + k])];
    }
  }
  set_edge_intervals(res, per_edge);
  set_degree(res, pr.degree);
  if (!out_w.empty()) set_weights(res, out_w);
  return res;
}

}  // namespace nurbsub
