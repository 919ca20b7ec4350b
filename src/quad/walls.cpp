// Walls of a level and the rows of the points on them (walls.hpp).
#include "walls.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "nurbsub/kernel/errors.hpp"

namespace nurbsub::walls {
namespace {

using crease::VertexRule;

bool smooth_rule(VertexRule r) { return r == VertexRule::smooth || r == VertexRule::dart; }

// The edges of vertex v in rotation order (a boundary vertex: from the outgoing halfedge with no
// face across it to the incoming one).
void edges_around(const PolyTopology& t, Index v, bool boundary, std::vector<Index>& edges) {
  edges.clear();
  Index h = t.vertex_halfedge[v];
  if (boundary)
    for (Index steps = 0; t.twin[h] >= 0 && steps <= t.valence[v]; ++steps) h = t.next(t.twin[h]);
  const Index h0 = h;
  while (true) {
    edges.push_back(t.edge[h]);
    const Index p = t.prev(h);
    if (t.twin[p] < 0) {
      edges.push_back(t.edge[p]);
      return;
    }
    h = t.twin[p];
    if (h == h0 || Index(edges.size()) > t.valence[v]) return;
  }
}

VertexPlan plan_of(VertexRule rule, const std::vector<Index>& edges, const std::vector<float>& sharp) {
  VertexPlan p;
  p.rule = rule;
  if (rule == VertexRule::crease) {
    int found = 0;
    for (std::size_t k = 0; k < edges.size() && found < 2; ++k)
      if (crease::is_sharp(sharp[k])) p.along[std::size_t(found++)] = edges[k];
  }
  return p;
}

Index other_end(const PolyTopology& t, Index e, Index v) {
  const Index c = t.edge_halfedge[e];
  return t.from[c] == v ? t.to(c) : t.from[c];
}

// The part of edge e's refined interval at its end v.
double part_at(const PolyTopology& t, const EdgeKnots& k, Index e, Index v) {
  return t.from[t.edge_halfedge[e]] == v ? k.left[std::size_t(e)] : k.right[std::size_t(e)];
}

// The refined intervals along a wall line beyond vertex u, reached along edge e: on through u
// while u is a crease vertex following e, up to `d` of them; whether the line ended (at a
// corner, a dart or the end of a sharp line) before that.
bool walk_line(const PolyTopology& t, const EdgeKnots& k, const LevelWalls& w, Index u, Index e,
               int d, std::vector<double>& out) {
  while (int(out.size()) < d) {
    const VertexPlan& vp = w.parent(u);
    if (vp.rule != VertexRule::crease || (vp.along[0] != e && vp.along[1] != e)) return true;
    const Index next = vp.along[0] == e ? vp.along[1] : vp.along[0];
    out.push_back(part_at(t, k, next, u));
    const Index far = other_end(t, next, u);
    if (int(out.size()) < d) out.push_back(part_at(t, k, next, far));
    u = far;
    e = next;
  }
  return false;
}

// The line through a wall point: its two neighbours along the wall and the windows towards each.
struct Line {
  Index qa = -1, qb = -1;
  std::vector<double> xa, xb;  // d each: towards qa, towards qb
};

Line line_of(const PolyTopology& t, const per_face::RefinedIntervals<double>& ri, const EdgeKnots& k,
             const LevelWalls& w, Index p, const VertexPlan* vp) {
  const int d = ri.degree;
  const Index nV = t.vertex_count;
  Line L;
  L.xa.resize(std::size_t(d));
  L.xb.resize(std::size_t(d));
  std::vector<double> fa, fb;
  bool ea = false, eb = false;
  if (vp) {  // a crease vertex p along vp->along
    const Index e0 = vp->along[0], e1 = vp->along[1];
    L.qa = nV + e0;
    L.qb = nV + e1;
    if (ri.uniform) {
      std::fill(L.xa.begin(), L.xa.end(), ri.part);
      std::fill(L.xb.begin(), L.xb.end(), ri.part);
      return L;
    }
    for (const auto& [e, out, end] : {std::tuple{e0, &fa, &ea}, std::tuple{e1, &fb, &eb}}) {
      const Index far = other_end(t, e, p);
      out->push_back(part_at(t, k, e, p));
      out->push_back(part_at(t, k, e, far));
      *end = walk_line(t, k, w, far, e, d, *out);
    }
  } else {  // the point of wall edge e, between its ends a and b
    const Index e = p - nV, c = t.edge_halfedge[e], a = t.from[c], b = t.to(c);
    L.qa = a;
    L.qb = b;
    if (ri.uniform) {
      std::fill(L.xa.begin(), L.xa.end(), ri.part);
      std::fill(L.xb.begin(), L.xb.end(), ri.part);
      return L;
    }
    fa.push_back(part_at(t, k, e, a));
    ea = walk_line(t, k, w, a, e, d, fa);
    fb.push_back(part_at(t, k, e, b));
    eb = walk_line(t, k, w, b, e, d, fb);
  }
  if (int(fa.size()) > d) fa.resize(std::size_t(d));
  if (int(fb.size()) > d) fb.resize(std::size_t(d));
  per_face::RefinedIntervals<double>::unfold_window(fa, ea, fb, eb, d, L.xa.data());
  per_face::RefinedIntervals<double>::unfold_window(fb, eb, fa, ea, d, L.xb.data());
  return L;
}

// The row of stage s of a point on a line (parity 0: an old knot, 1: a new one): each side's
// half rule, normalised.
Row line_row(const Line& L, Index p, int parity, int s, int d) {
  const per_face::Half<double> ha = per_face::half_rule<double>(s, parity, d, L.xa.data(), L.xb.data());
  const per_face::Half<double> hb = per_face::half_rule<double>(s, parity, d, L.xb.data(), L.xa.data());
  const double self = ha.s + hb.s, total = self + ha.w + hb.w;
  Row row;
  if (self != 0) row.push_back({p, self / total});
  if (ha.w != 0) row.push_back({L.qa, ha.w / total});
  if (hb.w != 0) row.push_back({L.qb, hb.w / total});
  return row;
}

Row blend(const Row& a, double wa, const Row& b) {
  Row r;
  for (const auto& [s, w] : a)
    if (wa * w != 0) r.push_back({s, wa * w});
  for (const auto& [s, w] : b)
    if ((1.0 - wa) * w != 0) r.push_back({s, (1.0 - wa) * w});
  return r;
}

}  // namespace

LevelWalls classify(const PolyTopology& t, const std::vector<float>& edge,
                    const std::vector<float>& vertex, const Rules& rules) {
  const Index nV = t.vertex_count, nE = t.edge_count, nF = t.face_count();
  LevelWalls w;
  w.rules = rules;
  // The sharpness the rules see: as given, with boundary edges infinitely sharp and, for
  // edge-and-corner, every boundary vertex of two edges an infinitely sharp corner.
  std::vector<float> es(std::size_t(nE), 0.0f), vs(std::size_t(nV), 0.0f);
  if (!edge.empty()) std::copy(edge.begin(), edge.end(), es.begin());
  if (!vertex.empty()) std::copy(vertex.begin(), vertex.end(), vs.begin());
  std::vector<char> on_boundary(std::size_t(nV), 0), edge_on_boundary(std::size_t(nE), 0);
  for (Index e = 0; e < nE; ++e) {
    const Index c = t.edge_halfedge[e];
    if (t.twin[c] >= 0) continue;
    edge_on_boundary[std::size_t(e)] = 1;
    es[std::size_t(e)] = kInfiniteSharpness;
    on_boundary[std::size_t(t.from[c])] = on_boundary[std::size_t(t.to(c))] = 1;
  }
  if (rules.boundary == BoundaryRule::edge_and_corner)
    for (Index v = 0; v < nV; ++v)
      if (on_boundary[std::size_t(v)] && t.valence[v] == 2) vs[std::size_t(v)] = kInfiniteSharpness;

  w.edge_wall.assign(std::size_t(nE), 0);
  w.edge_weight.assign(std::size_t(nE), 0.0f);
  w.feature_of.assign(std::size_t(nV), -1);
  w.on_wall.assign(std::size_t(nV + nE + nF), 0);
  // The output's sharpness: edges when some edge that is not a boundary is sharp, vertices
  // when some vertex was given a sharpness.
  bool inner_sharp = false;
  for (Index e = 0; e < nE && !inner_sharp; ++e)
    inner_sharp = !edge_on_boundary[std::size_t(e)] && crease::is_sharp(es[std::size_t(e)]);
  if (inner_sharp) w.child_edge_sharpness.assign(std::size_t(2 * nE + t.halfedge_count()), 0.0f);
  if (!vertex.empty()) w.child_vertex_sharpness.assign(std::size_t(nV + nE + nF), 0.0f);
  // Per edge: whether a half of it turns smooth over the level (its point then blends).
  std::vector<char> ends_here(std::size_t(nE), 0);
  // Vertices with a sharp edge or sharpness of their own; every other one is smooth, with
  // smooth children, and needs no look at its edges.
  std::vector<char> featured(std::size_t(nV), 0);
  for (Index e = 0; e < nE; ++e)
    if (crease::is_sharp(es[std::size_t(e)])) {
      const Index c = t.edge_halfedge[e];
      featured[std::size_t(t.from[c])] = featured[std::size_t(t.to(c))] = 1;
    }
  for (Index v = 0; v < nV; ++v)
    if (crease::is_sharp(vs[std::size_t(v)])) featured[std::size_t(v)] = 1;
  std::vector<Index> edges;
  std::vector<float> parent, child;
  for (Index v = 0; v < nV; ++v) {
    if (!featured[std::size_t(v)]) continue;  // smooth (the defaults), as is an isolated vertex
    edges_around(t, v, on_boundary[std::size_t(v)] != 0, edges);
    const std::size_t n = edges.size();
    parent.resize(n);
    child.resize(n);
    for (std::size_t k = 0; k < n; ++k) parent[k] = es[std::size_t(edges[k])];
    crease::child_sharpness_at_vertex(rules.crease_method, parent, child);
    for (std::size_t k = 0; k < n; ++k) {
      const Index e = edges[k];
      const Index part = t.from[t.edge_halfedge[e]] == v ? 2 * e : 2 * e + 1;
      if (!crease::is_sharp(child[k])) ends_here[std::size_t(e)] = 1;
      if (inner_sharp && !edge_on_boundary[std::size_t(e)]) w.child_edge_sharpness[std::size_t(part)] = child[k];
    }
    const float pv = vs[std::size_t(v)], cv = crease::decrement(pv);
    if (!vertex.empty()) w.child_vertex_sharpness[std::size_t(v)] = crease::decrement(vertex[std::size_t(v)]);
    const VertexRule pr = crease::vertex_rule(pv, parent), cr = crease::vertex_rule(cv, child);
    if (smooth_rule(pr) && on_boundary[std::size_t(v)])
      throw std::logic_error("walls: a boundary vertex without sharp boundary edges");
    FeatureVertex f;
    f.parent = plan_of(pr, edges, parent);
    if (smooth_rule(pr) || cr == pr) {
      f.child = f.parent;
    } else {
      f.child = plan_of(cr, edges, child);
      f.weight = crease::transition_weight(rules.crease_method, pv, cv, parent, child);
    }
    // A vertex that blends with its smooth rule keeps its EV multipliers (that rule is theirs).
    w.on_wall[std::size_t(v)] = !smooth_rule(pr) && !smooth_rule(f.child.rule);
    w.feature_of[std::size_t(v)] = TopoIndex(w.features.size());
    w.features.push_back(f);
  }
  for (Index e = 0; e < nE; ++e) {
    const float s = es[std::size_t(e)];
    if (!crease::is_sharp(s)) continue;
    w.edge_wall[std::size_t(e)] = 1;
    w.on_wall[std::size_t(nV + e)] = 1;
    // Sharp through the level when both halves stay sharp; else blended with the smooth rule
    // by the edge's sharpness (OpenSubdiv's ComputeEdgeVertexMask).
    w.edge_weight[std::size_t(e)] = ends_here[std::size_t(e)] ? s : 1.0f;
  }
  // Knot windows are mirrored across the walls that stay sharp through the level (and the
  // boundary): one that blends into the smooth rule is not mirrored, so the surface goes on
  // continuously as its weight goes to 0.
  w.edge_mirror.assign(std::size_t(nE), 0);
  for (Index e = 0; e < nE; ++e)
    w.edge_mirror[std::size_t(e)] = w.edge_wall[std::size_t(e)] && w.edge_weight[std::size_t(e)] == 1.0f;
  return w;
}

bool takes_wall_rows(const PolyTopology& t, const LevelWalls& w, Index p) {
  const Index nV = t.vertex_count;
  if (p < nV) return !smooth_rule(w.parent(p).rule);
  if (p < nV + t.edge_count) return w.edge_wall[std::size_t(p - nV)] != 0;
  return false;
}

void wall_rows(const PolyTopology& t, const per_face::RefinedIntervals<double>& ri,
               const EdgeKnots& knots, const LevelWalls& w, const EvRule& rule, Index p,
               per_face::Neighbourhood& nb, per_face::PointScratch<double>& sc,
               std::vector<Row>& rows) {
  const int d = ri.degree, m = (d - 1) / 2;
  const Index nV = t.vertex_count;
  const bool has_final = rule.has_final_stage(d);
  rows.assign(std::size_t(m + 1 + (has_final ? 1 : 0)), Row{});
  if (has_final) rows.back() = Row{{p, 1.0}};
  // The rows of one plan (a vertex) or of the edge's line, stages 0 .. m.
  auto plan_rows = [&](const VertexPlan* vp, std::vector<Row>& out) {
    out.assign(std::size_t(m + 1), Row{});
    if (vp && vp->rule == crease::VertexRule::corner) {
      for (Row& r : out) r = Row{{p, 1.0}};
      return;
    }
    const Line L = line_of(t, ri, knots, w, p, vp);
    const int parity = p < nV ? 0 : 1;
    for (int s = 0; s <= m; ++s) out[std::size_t(s)] = line_row(L, p, parity, s, d);
  };
  std::vector<Row> sharp, other;
  double weight = 1.0;
  if (p < nV) {
    const FeatureVertex& f = w.features[std::size_t(w.feature_of[std::size_t(p)])];
    const VertexPlan& pp = f.parent;
    const VertexPlan& cp = f.child;
    plan_rows(&pp, sharp);
    weight = f.weight;
    if (cp.rule != pp.rule) {
      if (smooth_rule(cp.rule)) {
        per_face::neighbourhood(t, p, nb);
        per_face::point_rows<double>(t, ri, rule, p, nb, sc, other, &w.on_wall);
      } else {
        plan_rows(&cp, other);
      }
    } else {
      weight = 1.0;
    }
  } else {
    plan_rows(nullptr, sharp);
    weight = double(w.edge_weight[std::size_t(p - nV)]);
    if (weight != 1.0) {
      per_face::neighbourhood(t, p, nb);
      per_face::point_rows<double>(t, ri, rule, p, nb, sc, other, &w.on_wall);
      if (w.rules.triangles == TriangleRule::smooth && d == 3) smooth_triangle_row(t, w, p, other[1]);
    }
  }
  for (int s = 0; s <= m; ++s)
    rows[std::size_t(s)] = weight == 1.0 ? std::move(sharp[std::size_t(s)])
                                         : blend(sharp[std::size_t(s)], weight, other[std::size_t(s)]);
  // The rule's final stage: a copy on the sharp side, the smooth rows' own final row (an EV of
  // the bounded-curvature rule) on the other.
  if (has_final && weight != 1.0 && other.size() > std::size_t(m + 1))
    rows.back() = blend(Row{{p, 1.0}}, weight, other[std::size_t(m + 1)]);
}

bool smooth_triangle_row(const PolyTopology& t, const LevelWalls& w, Index p, Row& row) {
  const Index nV = t.vertex_count, nE = t.edge_count;
  if (w.rules.triangles != TriangleRule::smooth || p < nV || p >= nV + nE) return false;
  const Index c = t.edge_halfedge[p - nV], tw = t.twin[c];
  if (tw < 0) return false;
  const Index f0 = t.face(c), f1 = t.face(tw);
  const bool tri0 = t.face_size(f0) == 3, tri1 = t.face_size(f1) == 3;
  if (!tri0 && !tri1) return false;
  // OpenSubdiv's (and Hbr's) weight of a face point next to a triangle, both faces taking the
  // mean; after the refine stage the vertices are the old ones and the face points centroids.
  const double k = 0.470;
  const double fw = 0.5 * ((tri0 ? k : 0.25) + (tri1 ? k : 0.25));
  const double vw = 0.5 * (1.0 - 2.0 * fw);
  row = Row{{t.from[c], vw}, {t.to(c), vw}, {nV + nE + f0, fw}, {nV + nE + f1, fw}};
  return true;
}

}  // namespace nurbsub::walls
