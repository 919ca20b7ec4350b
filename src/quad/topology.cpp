// Flat polygon-mesh connectivity: strips by union-find with orientation parity, and one level
// of linear subdivision written by formula (no search).
#include "nurbsub/quad/topology.hpp"

#include <algorithm>
#include <numeric>
#include <stdexcept>
#include <string>

#include "nurbsub/kernel/errors.hpp"

namespace nurbsub {
namespace {

// Union-find whose elements carry a parity relative to their root.
struct ParityUnionFind {
  std::vector<Index> parent;
  std::vector<char> parity;  // relative to parent
  std::vector<char> bad;     // per root: a contradiction was found in this set
  explicit ParityUnionFind(Index n)
      : parent(std::size_t(n)), parity(std::size_t(n), 0), bad(std::size_t(n), 0) {
    std::iota(parent.begin(), parent.end(), Index(0));
  }
  // Root of x, and x's parity relative to it (path halving keeps parities right).
  std::pair<Index, char> find(Index x) {
    char p = 0;
    Index r = x;
    while (parent[r] != r) {
      p = char(p ^ parity[r]);
      r = parent[r];
    }
    // Compress: point x and its ancestors straight at r.
    char q = p;
    while (parent[x] != r && parent[x] != x) {
      Index nx = parent[x];
      char px = parity[x];
      parent[x] = r;
      parity[x] = q;
      q = char(q ^ px);
      x = nx;
    }
    return {r, p};
  }
  // Joins a and b with parity(a) ^ parity(b) == rel.
  void join(Index a, Index b, char rel) {
    auto [ra, pa] = find(a);
    auto [rb, pb] = find(b);
    if (ra == rb) {
      if (char(pa ^ pb) != rel) bad[ra] = 1;
      return;
    }
    parent[rb] = ra;
    parity[rb] = char(pa ^ pb ^ rel);
    bad[ra] = char(bad[ra] | bad[rb]);
  }
};

}  // namespace

Strips find_strips(const PolyTopology& t) {
  ParityUnionFind uf(t.edge_count);
  for (Index f = 0; f < t.face_count(); ++f) {
    if (t.face_size(f) != 4) continue;
    const Index h0 = t.first_halfedge(f);
    for (Index k = 0; k < 2; ++k) {
      // Halfedge a -> b and the opposite one c -> d of a quad a b c d run in opposite senses
      // along the strip: a faces d, b faces c.
      const Index ha = h0 + k, hb = h0 + k + 2;
      // Whether each runs the way of its edge's canonical halfedge (compared by first vertex,
      // which also works on flat topology of a non-orientable surface).
      const char sa = t.from[ha] == t.from[t.edge_halfedge[t.edge[ha]]] ? 0 : 1;
      const char sb = t.from[hb] == t.from[t.edge_halfedge[t.edge[hb]]] ? 0 : 1;
      uf.join(t.edge[ha], t.edge[hb], char(sa ^ sb ^ 1));
    }
  }
  Strips s;
  s.of_edge.assign(std::size_t(t.edge_count), -1);
  s.flipped.assign(std::size_t(t.edge_count), 0);
  std::vector<Index> strip_of_root(std::size_t(t.edge_count), -1);
  for (Index e = 0; e < t.edge_count; ++e) {
    auto [r, p] = uf.find(e);
    if (strip_of_root[r] < 0) {
      strip_of_root[r] = s.count++;
      s.first_edge.push_back(e);
      s.orientable.push_back(char(uf.bad[r] ? 0 : 1));
    }
    s.of_edge[e] = strip_of_root[r];
    s.flipped[e] = p;
  }
  // `bad` is only reliable on the final root: recheck after all joins.
  for (Index e = 0; e < t.edge_count; ++e) {
    auto [r, p] = uf.find(e);
    (void)p;
    if (uf.bad[r]) s.orientable[s.of_edge[e]] = 0;
  }
  return s;
}

PolyTopology refine_topology(const PolyTopology& t) {
  const Index nV = t.vertex_count, nE = t.edge_count, nF = t.face_count(), nH = t.halfedge_count();
  if (4 * nH > kMaxTopoIndex)
    throw InputError("the refined mesh (" + std::to_string(nH) +
                     " faces) is too large for 32-bit indices");
  PolyTopology r;
  r.vertex_count = nV + nE + nF;
  r.edge_count = 2 * nE + nH;
  r.from.resize(std::size_t(4 * nH));
  r.twin.resize(std::size_t(4 * nH));
  r.edge.resize(std::size_t(4 * nH));
  for (Index h = 0; h < nH; ++h) {
    const Index p = t.prev(h), f = t.face(h);
    const Index eh = t.edge[h], ep = t.edge[p];
    const Index c = 4 * h;
    r.from[c + 0] = TopoIndex(t.from[h]);
    r.from[c + 1] = TopoIndex(nV + eh);
    r.from[c + 2] = TopoIndex(nV + nE + f);
    r.from[c + 3] = TopoIndex(nV + ep);
    const Index th = t.twin[h], tp = t.twin[p];
    r.twin[c + 0] = TopoIndex(th >= 0 ? 4 * t.next(th) + 3 : -1);
    r.twin[c + 1] = TopoIndex(4 * t.next(h) + 2);
    r.twin[c + 2] = TopoIndex(4 * p + 1);
    r.twin[c + 3] = TopoIndex(tp >= 0 ? 4 * tp + 0 : -1);
    r.edge[c + 0] = TopoIndex(t.canonical(h) ? 2 * eh : 2 * eh + 1);
    r.edge[c + 1] = TopoIndex(2 * nE + h);
    r.edge[c + 2] = TopoIndex(2 * nE + p);
    r.edge[c + 3] = TopoIndex(t.canonical(p) ? 2 * ep + 1 : 2 * ep);
  }
  r.edge_halfedge.resize(std::size_t(r.edge_count));
  for (Index e = 0; e < nE; ++e) {
    const Index c = t.edge_halfedge[e];
    r.edge_halfedge[2 * e] = TopoIndex(4 * c + 0);
    r.edge_halfedge[2 * e + 1] = TopoIndex(4 * t.next(c) + 3);
  }
  for (Index h = 0; h < nH; ++h) r.edge_halfedge[2 * nE + h] = TopoIndex(4 * h + 1);
  r.vertex_halfedge.resize(std::size_t(r.vertex_count));
  r.valence.resize(std::size_t(r.vertex_count));
  for (Index v = 0; v < nV; ++v) {
    r.vertex_halfedge[v] = TopoIndex(4 * t.vertex_halfedge[v]);
    r.valence[v] = t.valence[v];
  }
  for (Index e = 0; e < nE; ++e) {
    // The outgoing halfedge of lowest index, as topology_from_mesh picks it.
    const Index c = t.edge_halfedge[e], tw = t.twin[c];
    Index lo = std::min(4 * c + 1, 4 * t.next(c) + 3);
    if (tw >= 0) lo = std::min({lo, 4 * tw + 1, 4 * t.next(tw) + 3});
    r.vertex_halfedge[nV + e] = TopoIndex(lo);
    r.valence[nV + e] = t.twin[t.edge_halfedge[e]] >= 0 ? 4 : 3;
  }
  for (Index f = 0; f < nF; ++f) {
    r.vertex_halfedge[nV + nE + f] = TopoIndex(4 * t.first_halfedge(f) + 2);
    r.valence[nV + nE + f] = int(t.face_size(f));
  }
  return r;
}

PolyTopology dual_topology(const PolyTopology& t) {
  PolyTopology d;
  d.vertex_count = t.face_count();
  d.edge_count = t.edge_count;
  const Index nH = t.halfedge_count();
  std::vector<Index> pos(std::size_t(nH), -1);
  d.face_start.reserve(std::size_t(t.vertex_count + 1));
  d.face_start.push_back(0);
  bool quads = true;
  for (Index v = 0; v < t.vertex_count; ++v) {
    const Index y0 = t.vertex_halfedge[v];
    Index y = y0, k = 0;
    do {
      if (t.twin[y] < 0) throw std::logic_error("dual_topology: closed meshes only");
      pos[y] = d.face_start.back() + k++;
      y = t.rotate(y);
    } while (y != y0 && k <= nH);
    quads = quads && k == 4;
    d.face_start.push_back(TopoIndex(d.face_start.back() + k));
  }
  d.from.resize(std::size_t(nH));
  d.edge.resize(std::size_t(nH));
  d.twin.resize(std::size_t(nH));
  for (Index y = 0; y < nH; ++y) {
    const Index q = pos[y];
    d.from[q] = TopoIndex(t.face(y));
    d.edge[q] = TopoIndex(t.edge[t.prev(y)]);
    d.twin[q] = TopoIndex(pos[t.next(t.rotate(y))]);
  }
  d.edge_halfedge.assign(std::size_t(d.edge_count), -1);
  for (Index q = nH - 1; q >= 0; --q) d.edge_halfedge[d.edge[q]] = TopoIndex(q);
  d.vertex_halfedge.resize(std::size_t(d.vertex_count));
  d.valence.resize(std::size_t(d.vertex_count));
  for (Index g = 0; g < t.face_count(); ++g) {
    d.vertex_halfedge[g] = TopoIndex(pos[t.first_halfedge(g)]);
    d.valence[g] = int(t.face_size(g));
  }
  if (quads) {
    // Quad faces, but not numbered 4 f + i unless the rings were all of length 4 in order:
    // they are (face_start[v] = 4 v), so the formula holds.
    d.face_start.clear();
  } else {
    d.face_of.resize(std::size_t(nH));
    for (Index f = 0; f + 1 < Index(d.face_start.size()); ++f)
      for (Index q = d.face_start[f]; q < d.face_start[f + 1]; ++q) d.face_of[q] = TopoIndex(f);
  }
  return d;
}

}  // namespace nurbsub
