// Catmull-Clark with boundaries, creases and corners (crease_level.hpp): per vertex the rule
// its sharp edges give (smooth, crease or corner, blended by the fraction when a semi-sharp
// feature ends within the level), per edge the smooth or the midpoint rule (blended likewise),
// per face its centroid. The masks are those of DeRose, Kass and Truong (1998) as OpenSubdiv's
// Sdc states them; docs/quad-meshes.md gives them in full.
#include "crease_level.hpp"

#include <algorithm>
#include <string>

#include "nurbsub/kernel/errors.hpp"
#include "nurbsub/quad/crease_rules.hpp"

namespace nurbsub::creased {
namespace {

using crease::VertexRule;

// The neighbourhood of one vertex: its edges in rotation order with their far ends, its faces
// (faces[k] between edges k and k + 1; a boundary vertex has one edge more than faces).
struct Ring {
  std::vector<Index> edges, ends, faces;
  std::vector<float> parent, child;
  bool boundary = false;
};

void ring_of(const PolyTopology& t, Index v, bool boundary, Ring& r) {
  r.edges.clear();
  r.ends.clear();
  r.faces.clear();
  r.boundary = boundary;
  Index h = t.vertex_halfedge[v];
  if (boundary) {
    // Back to the outgoing halfedge with no face across it, where the fan starts.
    for (Index steps = 0; t.twin[h] >= 0 && steps <= t.valence[v]; ++steps) h = t.next(t.twin[h]);
  }
  const Index h0 = h;
  while (true) {
    r.edges.push_back(t.edge[h]);
    r.ends.push_back(t.to(h));
    r.faces.push_back(t.face(h));
    const Index p = t.prev(h);
    if (t.twin[p] < 0) {
      r.edges.push_back(t.edge[p]);
      r.ends.push_back(t.from[p]);
      break;
    }
    h = t.twin[p];
    if (h == h0) break;
  }
}

// A mask over the input's points (source < nV) and the face points (nV + f).
struct Mask {
  std::vector<std::pair<Index, double>> terms;
  void clear() { terms.clear(); }
  void add(Index s, double w) { terms.emplace_back(s, w); }
};

// The vertex point's mask under one rule, scaled by `scale`, appended to `m`.
void vertex_mask(VertexRule rule, Index v, const Ring& r, std::span<const float> sharp, Index nV,
                 double scale, Mask& m) {
  switch (rule) {
    case VertexRule::smooth:
    case VertexRule::dart: {
      const double n = double(r.faces.size());
      const double wv = (n - 2.0) / n, wq = 1.0 / (n * n);
      m.add(v, scale * wv);
      for (Index e : r.ends) m.add(e, scale * wq);
      for (Index f : r.faces) m.add(nV + f, scale * wq);
      return;
    }
    case VertexRule::crease: {
      m.add(v, scale * 0.75);
      int found = 0;
      for (std::size_t k = 0; k < r.edges.size() && found < 2; ++k)
        if (crease::is_sharp(sharp[k])) {
          m.add(r.ends[k], scale * 0.125);
          ++found;
        }
      return;
    }
    case VertexRule::corner:
      m.add(v, scale);
      return;
  }
}

void append(Stage& s, const Mask& m) {
  for (const auto& [src, w] : m.terms) {
    s.source.push_back(src);
    s.weight.push_back(w);
  }
  s.row_start.push_back(Index(s.source.size()));
}

}  // namespace

Level plan(const PolyTopology& t, const std::vector<float>& edge, const std::vector<float>& vertex,
           const Rules& rules) {
  const Index nV = t.vertex_count, nE = t.edge_count, nF = t.face_count();
  // The sharpness the rules see: as given, with boundary edges infinitely sharp and, for
  // edge-and-corner, every boundary vertex of two edges an infinitely sharp corner.
  std::vector<float> es(std::size_t(nE), 0.0f), vs(std::size_t(nV), 0.0f);
  if (!edge.empty()) std::copy(edge.begin(), edge.end(), es.begin());
  if (!vertex.empty()) std::copy(vertex.begin(), vertex.end(), vs.begin());
  std::vector<char> on_boundary(std::size_t(nV), 0), edge_on_boundary(std::size_t(nE), 0);
  for (Index e = 0; e < nE; ++e) {
    const Index c = t.edge_halfedge[e];
    if (t.twin[c] >= 0) continue;
    if (rules.boundary == BoundaryRule::clamped)
      throw InputError("the crease rules take edge-only or edge-and-corner boundaries, not clamped ones");
    edge_on_boundary[std::size_t(e)] = 1;
    es[std::size_t(e)] = kInfiniteSharpness;
    on_boundary[std::size_t(t.from[c])] = on_boundary[std::size_t(t.to(c))] = 1;
  }
  if (rules.boundary == BoundaryRule::edge_and_corner)
    for (Index v = 0; v < nV; ++v)
      if (on_boundary[std::size_t(v)] && t.valence[v] == 2) vs[std::size_t(v)] = kInfiniteSharpness;

  Level L;
  Stage& faces = L.stages.emplace_back();
  faces.name = "face points";
  faces.input_size = nV;
  faces.row_start.reserve(std::size_t(nV + nF + 1));
  faces.source.reserve(std::size_t(nV + t.halfedge_count()));
  faces.weight.reserve(std::size_t(nV + t.halfedge_count()));
  for (Index v = 0; v < nV; ++v) faces.add_copy(v);
  for (Index f = 0; f < nF; ++f) {
    const Index h0 = t.first_halfedge(f), n = t.face_size(f);
    for (Index k = 0; k < n; ++k) {
      faces.source.push_back(t.from[h0 + k]);
      faces.weight.push_back(1.0 / double(n));
    }
    faces.row_start.push_back(Index(faces.source.size()));
  }

  Stage& out = L.stages.emplace_back();
  out.name = "crease rules";
  out.input_size = nV + nF;
  out.row_start.reserve(std::size_t(nV + nE + nF + 1));
  out.source.reserve(std::size_t(9 * nV + 4 * nE + nF));
  out.weight.reserve(std::size_t(9 * nV + 4 * nE + nF));

  // Vertex points, and the child sharpness of each half edge at its vertex (refined edge 2 e
  // at the first vertex of e's canonical halfedge, 2 e + 1 at the other).
  L.child.edge.assign(std::size_t(2 * nE + t.halfedge_count()), 0.0f);
  L.child.vertex.assign(std::size_t(nV + nE + nF), 0.0f);
  std::vector<float> half(std::size_t(2 * nE), 0.0f);  // rules' child sharpness per half
  Ring r;
  Mask m, child_mask;
  for (Index v = 0; v < nV; ++v) {
    m.clear();
    if (t.vertex_halfedge[v] < 0) {  // isolated: topology_from_mesh refuses them
      m.add(v, 1.0);
      append(out, m);
      continue;
    }
    ring_of(t, v, on_boundary[std::size_t(v)] != 0, r);
    const std::size_t n = r.edges.size();
    r.parent.resize(n);
    r.child.resize(n);
    for (std::size_t k = 0; k < n; ++k) r.parent[k] = es[std::size_t(r.edges[k])];
    crease::child_sharpness_at_vertex(rules.crease_method, r.parent, r.child);
    for (std::size_t k = 0; k < n; ++k) {
      const Index e = r.edges[k];
      const Index part = t.from[t.edge_halfedge[e]] == v ? 2 * e : 2 * e + 1;
      half[std::size_t(part)] = r.child[k];
      if (!edge_on_boundary[std::size_t(e)]) L.child.edge[std::size_t(part)] = r.child[k];
    }
    const float pv = vs[std::size_t(v)], cv = crease::decrement(pv);
    L.child.vertex[std::size_t(v)] =
        vertex.empty() ? 0.0f : crease::decrement(vertex[std::size_t(v)]);
    const VertexRule parent_rule = crease::vertex_rule(pv, r.parent);
    const VertexRule child_rule = crease::vertex_rule(cv, r.child);
    const bool smooth_parent = parent_rule == VertexRule::smooth || parent_rule == VertexRule::dart;
    if (smooth_parent && r.boundary)
      throw std::logic_error("crease level: a boundary vertex without sharp boundary edges");
    if (smooth_parent || child_rule == parent_rule) {
      vertex_mask(parent_rule, v, r, r.parent, nV, 1.0, m);
    } else {
      // A feature ends within this level: the parent's mask and the child's, blended.
      const double w = crease::transition_weight(rules.crease_method, pv, cv, r.parent, r.child);
      vertex_mask(parent_rule, v, r, r.parent, nV, w, m);
      vertex_mask(child_rule, v, r, r.child, nV, 1.0 - w, m);
    }
    append(out, m);
  }

  // Edge points.
  for (Index e = 0; e < nE; ++e) {
    m.clear();
    const Index c = t.edge_halfedge[e], tw = t.twin[c];
    const Index a = t.from[c], b = t.to(c);
    const float s = es[std::size_t(e)];
    const bool midpoint = crease::is_sharp(s) && crease::is_sharp(half[std::size_t(2 * e)]) &&
                          crease::is_sharp(half[std::size_t(2 * e + 1)]);
    if (midpoint) {
      m.add(a, 0.5);
      m.add(b, 0.5);
      append(out, m);
      continue;
    }
    // The smooth mask, then (a sharp edge that turns smooth within the level) blended with the
    // midpoint by the edge's sharpness.
    double wv = 0.25, wf0 = 0.25, wf1 = 0.25;
    if (tw < 0) {
      wv = 0.25;
      wf0 = 0.5;
    } else if (rules.triangles == TriangleRule::smooth &&
               (t.face_size(t.face(c)) == 3 || t.face_size(t.face(tw)) == 3)) {
      const double k = 0.470;  // OpenSubdiv's (and Hbr's) weight next to a triangle
      const double f0 = t.face_size(t.face(c)) == 3 ? k : 0.25;
      const double f1 = t.face_size(t.face(tw)) == 3 ? k : 0.25;
      wf0 = wf1 = 0.5 * (f0 + f1);
      wv = 0.5 * (1.0 - 2.0 * wf0);
    }
    double keep = 1.0, to_mid = 0.0;
    if (crease::is_sharp(s)) {
      to_mid = double(s);
      keep = 1.0 - to_mid;
    }
    m.add(a, to_mid * 0.5 + keep * wv);
    m.add(b, to_mid * 0.5 + keep * wv);
    m.add(nV + t.face(c), keep * wf0);
    if (tw >= 0) m.add(nV + t.face(tw), keep * wf1);
    append(out, m);
  }

  // Face points: copied.
  for (Index f = 0; f < nF; ++f) out.add_copy(nV + f);
  return L;
}

}  // namespace nurbsub::creased
