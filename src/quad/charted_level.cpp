// The charted level (charted_level.hpp): regular grid patches around each refined point read
// off the mesh and refined by the curve kernel in each direction (exact knot insertion with the
// `preserve` policy, so zero intervals get no new knot), and the closed planner's per-face rows
// near extraordinary vertices and faces that are not quads.
#include "charted_level.hpp"

#include <algorithm>
#include <sstream>
#include <string>
#include <unordered_map>

#include "nurbsub/kernel/errors.hpp"
#include "nurbsub/kernel/level.hpp"
#include "point_rules.hpp"

namespace nurbsub::charted {
namespace {

std::string edge_name(const PolyTopology& t, Index e) {
  std::ostringstream m;
  const Index h = t.edge_halfedge[e];
  m << "edge " << e << " (vertices " << t.from[h] << " - " << t.to(h) << ")";
  return m.str();
}

// Sorts a row's terms by source and adds the terms of one source into one.
void merge_terms(Row& row) {
  std::sort(row.begin(), row.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::size_t n = 0;
  for (std::size_t r = 0; r < row.size(); ++r) {
    if (n > 0 && row[n - 1].first == row[r].first)
      row[n - 1].second += row[r].second;
    else
      row[n++] = row[r];
  }
  row.resize(n);
}

std::vector<char> boundary_vertices(const PolyTopology& t) {
  std::vector<char> b(std::size_t(t.vertex_count), 0);
  for (Index h = 0; h < t.halfedge_count(); ++h)
    if (t.twin[h] < 0) {
      b[std::size_t(t.from[h])] = 1;
      b[std::size_t(t.to(h))] = 1;
    }
  return b;
}

// A regular patch of quads around a base quad, read as grid cells (i, j): cell (0, 0) is the
// base quad, node (0, 0) the first vertex of its halfedge hb, u runs along hb and v along the
// quad's other edge at that vertex. Each cell is held as its halfedge from node (i, j) to node
// (i + 1, j).
struct Chart {
  Index i0 = 0, i1 = 0, j0 = 0, j1 = 0;  // cells i0 .. i1, j0 .. j1
  bool clamp_u0 = false, clamp_u1 = false, clamp_v0 = false, clamp_v1 = false;
  std::vector<Index> hb;
  Index cell(Index i, Index j) const { return hb[std::size_t((i - i0) * (j1 - j0 + 1) + (j - j0))]; }
  Index node(const PolyTopology& t, Index i, Index j) const {
    const Index ci = std::min(i, i1), cj = std::min(j, j1);
    Index h = cell(ci, cj);
    if (i > ci && j > cj) return t.from[t.next(t.next(h))];
    if (i > ci) return t.to(h);
    if (j > cj) return t.from[t.prev(h)];
    return t.from[h];
  }
};

class Charter {
 public:
  Charter(const PolyTopology& t, const EdgeKnots& k, int d) : t_(t), k_(k), d_(d), m_((d - 1) / 2) {
    bnd_ = boundary_vertices(t);
  }

  // The row of the refined point on the base quad of hb: old (0) or new (1) along u and v.
  // False when the patch is not regular; `why` then names the irregular element.
  bool row(Index hb, int new_u, int new_v, Row& out, std::string& why) {
    Chart c;
    if (!build(hb, c, why)) return false;
    std::vector<double> iu, ru, iv, rv;
    directions(c, iu, ru, iv, rv);
    clamped(c, iu, true);
    clamped(c, iv, false);
    const std::vector<std::pair<Index, double>>* tu = nullptr;
    const std::vector<std::pair<Index, double>>* tv = nullptr;
    try {
      tu = &row_1d(iu, ru, -c.i0, new_u);
      tv = &row_1d(iv, rv, -c.j0, new_v);
    } catch (const InputError& e) {
      // Knots the curve kernel refuses (too few points between two boundaries, too many equal
      // knots): named by the patch's vertex.
      throw InputError("the quads around vertex " + std::to_string(t_.from[hb]) + ": " + e.what());
    }
    out.clear();
    for (const auto& [pu, wu] : *tu)
      for (const auto& [pv, wv] : *tv) out.push_back({c.node(t_, c.i0 + pu, c.j0 + pv), wu * wv});
    // A patch that wraps around a closed strip meets a vertex twice: one term per vertex.
    merge_terms(out);
    return true;
  }

 private:
  bool quad(Index h, std::string& why) const {
    const Index f = t_.face(h);
    if (t_.face_size(f) == 4) return true;
    why = "face " + std::to_string(f) + " (" + std::to_string(t_.face_size(f)) + " sides)";
    return false;
  }
  // The neighbouring cells' halfedges (-1 across the boundary).
  Index up_u(Index h) const {
    const Index x = t_.twin[t_.next(h)];
    return x < 0 ? -1 : t_.next(x);
  }
  Index down_u(Index h) const {
    const Index x = t_.twin[t_.prev(h)];
    return x < 0 ? -1 : t_.prev(x);
  }
  Index up_v(Index h) const { return t_.twin[t_.next(t_.next(h))]; }
  Index down_v(Index h) const {
    const Index x = t_.twin[h];
    return x < 0 ? -1 : t_.next(t_.next(x));
  }

  bool build(Index hb0, Chart& c, std::string& why) const {
    const Index r = d_;  // cells -d .. d: the d knots each side of the point that its row reads
    if (!quad(hb0, why)) return false;
    // Extent along u (row 0) and v (column 0), stopped by the boundary or by r: from hb0 one
    // cell at a time by `step`, `extent` counting the cells passed (up by `sign`), `clamp` set
    // where the boundary stops it, `cells` (if given) receiving them.
    auto walk = [&](auto step, Index sign, Index& extent, bool& clamp, std::vector<Index>* cells) {
      Index h = hb0;
      for (extent = 0; extent * sign < r; extent += sign) {
        const Index n = step(h);
        if (n < 0) {
          clamp = true;
          return true;
        }
        if (!quad(n, why)) return false;
        if (cells) cells->push_back(n);
        h = n;
      }
      return true;
    };
    std::vector<Index> col{hb0}, below;
    if (!walk([this](Index h) { return up_u(h); }, 1, c.i1, c.clamp_u1, nullptr) ||
        !walk([this](Index h) { return down_u(h); }, -1, c.i0, c.clamp_u0, nullptr) ||
        !walk([this](Index h) { return up_v(h); }, 1, c.j1, c.clamp_v1, &col) ||
        !walk([this](Index h) { return down_v(h); }, -1, c.j0, c.clamp_v0, &below))
      return false;
    const Index nj = c.j1 - c.j0 + 1, ni = c.i1 - c.i0 + 1;
    c.hb.assign(std::size_t(ni * nj), -1);
    auto at = [&](Index i, Index j) -> Index& { return c.hb[std::size_t((i - c.i0) * nj + (j - c.j0))]; };
    for (Index j = 0; j <= c.j1; ++j) at(0, j) = col[std::size_t(j)];
    for (Index j = -1; j >= c.j0; --j) at(0, j) = below[std::size_t(-j - 1)];
    auto boundary_inside = [&](Index x) {
      why = "the boundary at " + edge_name(t_, t_.edge[x]) + " inside its patch";
      return false;
    };
    for (Index j = c.j0; j <= c.j1; ++j) {
      for (Index i = 1; i <= c.i1; ++i) {
        const Index n = up_u(at(i - 1, j));
        if (n < 0) return boundary_inside(t_.next(at(i - 1, j)));
        if (!quad(n, why)) return false;
        at(i, j) = n;
      }
      for (Index i = -1; i >= c.i0; --i) {
        const Index n = down_u(at(i + 1, j));
        if (n < 0) return boundary_inside(t_.prev(at(i + 1, j)));
        if (!quad(n, why)) return false;
        at(i, j) = n;
      }
    }
    // The cells fit together along v too.
    for (Index i = c.i0; i <= c.i1; ++i)
      for (Index j = c.j0; j < c.j1; ++j)
        if (up_v(at(i, j)) != at(i, j + 1)) {
          why = "the quads around vertex " + std::to_string(t_.to(t_.next(at(i, j)))) +
                ", which do not form a grid";
          return false;
        }
    // Nodes inside the patch are regular (valence 4, not on the boundary); nodes on a clamped
    // side are on the boundary.
    for (Index i = c.i0; i <= c.i1 + 1; ++i)
      for (Index j = c.j0; j <= c.j1 + 1; ++j) {
        const Index v = c.node(t_, i, j);
        const bool on_u = (i == c.i0 && c.clamp_u0) || (i == c.i1 + 1 && c.clamp_u1);
        const bool on_v = (j == c.j0 && c.clamp_v0) || (j == c.j1 + 1 && c.clamp_v1);
        const bool inner = i > c.i0 && i <= c.i1 && j > c.j0 && j <= c.j1;
        if (inner && (t_.valence[v] != 4 || bnd_[std::size_t(v)])) {
          why = "extraordinary vertex " + std::to_string(v) + " (valence " +
                std::to_string(t_.valence[v]) + ")";
          return false;
        }
        if ((on_u || on_v) && !bnd_[std::size_t(v)]) {
          why = "the boundary near vertex " + std::to_string(v) + ", which does not run straight";
          return false;
        }
      }
    return true;
  }

  // A clamped side needs its m nearest edges to be zero intervals (the end knot of multiplicity
  // d + 1, as the grid path's clamped ends): then the boundary vertices stay where they are and
  // every input vertex is an output vertex.
  void clamped(const Chart& c, const std::vector<double>& iv, bool u) const {
    const Index K = Index(iv.size());
    const bool lo = u ? c.clamp_u0 : c.clamp_v0, hi = u ? c.clamp_u1 : c.clamp_v1;
    for (Index k = 0; k < m_; ++k)
      for (const bool low : {true, false}) {
        if (!(low ? lo : hi)) continue;
        const Index q = low ? m_ + 1 + k : K - m_ - 2 - k;  // full-vector index of the edge
        if (q < m_ + 1 || q >= K - m_ - 1 || iv[std::size_t(q)] == 0) continue;
        const Index cell = (low ? (u ? c.i0 : c.j0) : (u ? c.i1 : c.j1)) + (low ? k : -k);
        const Index h = u ? c.cell(cell, 0) : t_.prev(c.cell(0, cell));
        std::ostringstream msg;
        msg.precision(17);
        msg << edge_name(t_, t_.edge[h]) << " has interval " << iv[std::size_t(q)] << " but is one of the "
            << m_ << " strips along the boundary, which the quad-mesh path clamps at degree " << d_
            << ": their intervals must be 0 (the grid path's clamped ends; see docs/quad-meshes.md)";
        throw InputError(msg.str());
      }
  }

  // The patch's knot vectors (full, as Direction holds them) and ratios: beyond a clamped side
  // m + 1 zero intervals; beyond a cut side, copies of the patch's largest interval (far enough
  // from the point not to change its row).
  void directions(const Chart& c, std::vector<double>& iu, std::vector<double>& ru,
                  std::vector<double>& iv, std::vector<double>& rv) const {
    auto fill = [&](bool clamp0, bool clamp1, const std::vector<double>& edges,
                    const std::vector<double>& ratios, std::vector<double>& iv_, std::vector<double>& r_) {
      double big = 0;
      for (double h : edges) big = std::max(big, h);
      if (big == 0) big = 1;
      iv_.assign(std::size_t(m_ + 1), clamp0 ? 0.0 : big);
      r_.assign(std::size_t(m_ + 1), 0.5);
      iv_.insert(iv_.end(), edges.begin(), edges.end());
      r_.insert(r_.end(), ratios.begin(), ratios.end());
      iv_.insert(iv_.end(), std::size_t(m_ + 1), clamp1 ? 0.0 : big);
      r_.insert(r_.end(), std::size_t(m_ + 1), 0.5);
    };
    std::vector<double> e, r;
    for (Index i = c.i0; i <= c.i1; ++i) {
      const Index h = c.cell(i, 0);
      const double len = k_.interval[std::size_t(t_.edge[h])];
      e.push_back(len);
      r.push_back(len > 0 ? k_.near(t_, h) / len : 0.5);
    }
    fill(c.clamp_u0, c.clamp_u1, e, r, iu, ru);
    e.clear();
    r.clear();
    for (Index j = c.j0; j <= c.j1; ++j) {
      // From node (0, j) to (0, j + 1): the cell's previous halfedge, the other way.
      const Index h = t_.prev(c.cell(0, j));
      const double len = k_.interval[std::size_t(t_.edge[h])];
      e.push_back(len);
      r.push_back(len > 0 ? k_.far(t_, h) / len : 0.5);
    }
    fill(c.clamp_v0, c.clamp_v1, e, r, iv, rv);
  }

  // The kernel's row of the refined point at old knot (new = 0) or in the interval after point
  // a (new = 1), in the patch's point indices. Memoised: a regular region repeats its patches.
  const std::vector<std::pair<Index, double>>& row_1d(const std::vector<double>& iv,
                                                      const std::vector<double>& ratios, Index a,
                                                      int is_new) {
    std::vector<double> key = iv;
    key.insert(key.end(), ratios.begin(), ratios.end());
    key.push_back(double(a));
    key.push_back(double(is_new));
    auto it = memo_.find(key);
    if (it != memo_.end()) return it->second;
    Direction dir;
    dir.degree = d_;
    dir.intervals = iv;
    LevelOptions lo;
    lo.ratios = ratios;
    lo.multiplicity = Multiplicity::preserve;
    const LevelPlan plan = plan_level(dir, lo);
    const auto terms = combined_terms(plan);
    // Output point k is centred on merged knot k + m + 1 from the first kept one (the kernel's
    // selective insertion): old knots and a new one in each selected interval (positive length,
    // not the outermost).
    const Index K = Index(iv.size());
    auto selected = [&](Index c) { return c >= 1 && c <= K - 2 && iv[std::size_t(c)] > 0; };
    std::vector<Index> old_pos(std::size_t(K + 1));
    Index q = 0;
    for (Index c = 0; c <= K; ++c) {
      old_pos[std::size_t(c)] = q++;
      if (c < K && selected(c)) ++q;
    }
    const Index knot = a + m_ + 1;
    if (is_new && !selected(knot))
      throw std::logic_error("charted level: a new point in an interval that gets no knot");
    const Index j = old_pos[std::size_t(knot)] + is_new;
    const Index i_lo = old_pos[std::size_t(d_)] - d_;
    const Index k = j - (m_ + 1) - i_lo;
    if (k < 0 || k >= Index(terms.size()))
      throw std::logic_error("charted level: the point is outside its patch's domain");
    return memo_.emplace(std::move(key), terms[std::size_t(k)]).first->second;
  }

  const PolyTopology& t_;
  const EdgeKnots& k_;
  int d_, m_;
  std::vector<char> bnd_;
  std::map<std::vector<double>, std::vector<std::pair<Index, double>>> memo_;
};

// The closed planner's rows (point_rules.hpp) composed over the level's stages, for points whose
// whole cone of dependence stays inside the mesh and away from zero intervals.
class Planner {
 public:
  Planner(const PolyTopology& t, const EdgeKnots& k, int d, const EvRule& rule)
      : t_(t), ri_(t, d, k.left, k.right), rule_(rule), d_(d) {
    bnd_ = boundary_vertices(t);
    stages_ = (d - 1) / 2 + 1 + (rule.has_final_stage(d) ? 1 : 0);
    composed_.resize(std::size_t(stages_));
  }
  int stages() const { return stages_; }
  // The zero-interval edge the last refusal met, if any.
  mutable Index zero_edge = -1;

  // The row of refined point p after stage s, from input vertices. False (with `why`) when a
  // stencil reaches the boundary or a zero interval.
  bool composed(Index p, int s, const Row*& out, std::string& why) {
    auto& memo = composed_[std::size_t(s)];
    auto it = memo.find(p);
    if (it != memo.end()) {
      out = &it->second;
      return true;
    }
    const std::vector<Row>* rows = nullptr;
    if (!point(p, rows, why)) return false;
    Row acc;
    if (s == 0) {
      acc = (*rows)[0];
    } else {
      for (const auto& [q, w] : (*rows)[std::size_t(s)]) {
        const Row* sub = nullptr;
        if (!composed(q, s - 1, sub, why)) return false;
        for (const auto& [src, ws] : *sub) acc.push_back({src, w * ws});
      }
      merge_terms(acc);
    }
    out = &memo.emplace(p, std::move(acc)).first->second;
    return true;
  }

 private:
  Index rtwin(Index x) const {
    const Index h = x >> 2;
    switch (x & 3) {
      case 0: {
        const Index tw = t_.twin[h];
        return tw < 0 ? -1 : 4 * t_.next(tw) + 3;
      }
      case 1: return 4 * t_.next(h) + 2;
      case 2: return 4 * t_.prev(h) + 1;
      default: {
        const Index tw = t_.twin[t_.prev(h)];
        return tw < 0 ? -1 : 4 * tw;
      }
    }
  }
  static Index qnext(Index h) { return (h & ~Index(3)) | ((h + 1) & 3); }
  static Index qprev(Index h) { return (h & ~Index(3)) | ((h + 3) & 3); }

  // The window walks of RefinedIntervals::windows, checked: every step stays on the mesh and
  // every interval read is positive.
  bool walk(Index h, bool forward, std::string& why) const {
    for (int j = 0; j < d_; ++j) {
      if (j > 0) {
        const Index x = rtwin(forward ? qnext(h) : qprev(h));
        if (x < 0) {
          why = "its knot windows reach the boundary";
          return false;
        }
        h = forward ? qnext(x) : qprev(x);
      }
      const double len = ri_.uniform ? ri_.part : ri_.len[std::size_t(h)];
      if (!(len > 0)) {
        // Refined sides 0 and 2 of quad h >> 2 are parts of its edge, 1 and 3 of the previous one.
        const Index x = (h & 1) ? t_.prev(h >> 2) : h >> 2;
        zero_edge = t_.edge[x];
        why = "its knot windows reach a zero interval (at " + edge_name(t_, t_.edge[x]) +
              "; zero intervals near extraordinary vertices have no published guarantee)";
        return false;
      }
    }
    return true;
  }
  bool start(Index x, Index& out, std::string& why) const {
    out = x < 0 ? -1 : x;
    if (out < 0) why = "its knot windows reach the boundary";
    return out >= 0;
  }

  bool point(Index p, const std::vector<Row>*& out, std::string& why) {
    auto it = rows_.find(p);
    if (it != rows_.end()) {
      out = &it->second;
      return true;
    }
    const Index nV = t_.vertex_count;
    const int tp = per_face::point_type(t_, p);
    if (tp == 0) {
      if (bnd_[std::size_t(p)]) {
        why = "its stencil reaches boundary vertex " + std::to_string(p);
        return false;
      }
    } else if (tp == 1) {
      if (t_.twin[t_.edge_halfedge[p - nV]] < 0) {
        why = "its stencil reaches the boundary at " + edge_name(t_, p - nV);
        return false;
      }
    }
    per_face::neighbourhood(t_, p, nb_);
    auto on_boundary = [&](Index q) { return q < nV && bnd_[std::size_t(q)]; };
    bool near = on_boundary(p);
    for (std::size_t k = 0; k < nb_.en.size(); ++k) near = near || on_boundary(nb_.en[k]) || on_boundary(nb_.dn[k]);
    if (near) {
      why = "its stencil reaches the boundary";
      return false;
    }
    for (Index c : nb_.ring) {
      Index s = -1;
      if (!walk(c, true, why) || !walk(qprev(c), false, why)) return false;
      if (!start(rtwin(qprev(c)), s, why) || !walk(qprev(s), false, why)) return false;
      if (!start(rtwin(c), s, why) || !walk(qnext(s), true, why)) return false;
    }
    std::vector<Row> rows;
    per_face::point_rows<double>(t_, ri_, rule_, p, nb_, scratch_, rows);
    out = &rows_.emplace(p, std::move(rows)).first->second;
    return true;
  }

  const PolyTopology& t_;
  per_face::RefinedIntervals<double> ri_;
  const EvRule& rule_;
  int d_;
  int stages_ = 1;
  std::vector<char> bnd_;
  per_face::Neighbourhood nb_;
  per_face::PointScratch<double> scratch_;
  std::unordered_map<Index, std::vector<Row>> rows_;
  std::vector<std::unordered_map<Index, Row>> composed_;
};

// The extraordinary vertex (not on the boundary) or face that is not a quad nearest to vertex v,
// by rings of faces; empty if there is none within `rings`.
std::string nearest_irregular(const PolyTopology& t, Index v, int rings) {
  const std::vector<char> bnd = boundary_vertices(t);
  std::vector<std::vector<Index>> faces_at(std::size_t(t.vertex_count));
  for (Index h = 0; h < t.halfedge_count(); ++h) faces_at[std::size_t(t.from[h])].push_back(t.face(h));
  std::vector<Index> ring{v};
  std::vector<char> seen(std::size_t(t.vertex_count), 0);
  seen[std::size_t(v)] = 1;
  for (int r = 0; r <= rings && !ring.empty(); ++r) {
    std::vector<Index> next;
    for (Index x : ring) {
      if (!bnd[std::size_t(x)] && t.valence[x] != 4)
        return "extraordinary vertex " + std::to_string(x) + " (valence " +
               std::to_string(t.valence[x]) + ")";
      for (const Index f : faces_at[std::size_t(x)]) {
        if (t.face_size(f) != 4)
          return "face " + std::to_string(f) + " (" + std::to_string(t.face_size(f)) + " sides)";
        for (Index k = 0; k < 4; ++k) {
          const Index y = t.from[t.first_halfedge(f) + k];
          if (!seen[std::size_t(y)]) {
            seen[std::size_t(y)] = 1;
            next.push_back(y);
          }
        }
      }
    }
    ring = std::move(next);
  }
  return {};
}

}  // namespace

void check_rule(const PolyTopology& t, int d, const EvRule& rule, const std::vector<char>* skip) {
  std::vector<char> seen(64, 0);
  auto check = [&](int n) {
    if (n == 4) return;
    if (n < int(seen.size()) && seen[std::size_t(n)]) return;
    if (n < int(seen.size())) seen[std::size_t(n)] = 1;
    rule.check(d, n);
  };
  for (Index v = 0; v < t.vertex_count; ++v)
    if (!skip || !(*skip)[std::size_t(v)]) check(t.valence[v]);
  for (Index f = 0; f < t.face_count(); ++f) check(int(t.face_size(f)));
}

bool has_boundary(const PolyTopology& t) {
  for (Index h = 0; h < t.halfedge_count(); ++h)
    if (t.twin[h] < 0) return true;
  return false;
}

bool needed(const PolyTopology& t, const EdgeKnots& knots) {
  for (double h : knots.interval)
    if (h == 0) return true;
  return has_boundary(t);
}

namespace {

// Per strip: whether it is one of the m strips running along a boundary (reached from a
// boundary vertex of valence 3 by its spoke into the mesh and straight on through regular
// vertices, depth 1 .. m).
std::vector<char> band_strips(const PolyTopology& t, const Strips& s, int m) {
  const std::vector<char> bnd = boundary_vertices(t);
  std::vector<char> band(std::size_t(s.count), 0);
  for (Index h = 0; h < t.halfedge_count() && m > 0; ++h) {
    if (t.twin[h] >= 0 || t.face_size(t.face(h)) != 4) continue;
    const Index b = t.to(h);
    if (t.valence[b] != 3) continue;
    Index y = t.next(h);
    for (int depth = 1; depth <= m; ++depth) {
      band[std::size_t(s.of_edge[t.edge[y]])] = 1;
      const Index c = t.to(y);
      if (depth == m || bnd[std::size_t(c)] || t.valence[c] != 4) break;
      Index x = t.twin[y];
      bool ok = true;
      for (int k = 0; k < 2 && ok; ++k) {
        const Index tw = t.twin[t.prev(x)];
        ok = tw >= 0;
        x = tw;
      }
      if (!ok) break;
      y = x;
    }
  }
  return band;
}

}  // namespace

std::vector<double> clamped_intervals(const PolyTopology& t, int degree) {
  std::vector<double> iv(std::size_t(t.edge_count), 1.0);
  const int m = (degree - 1) / 2;
  if (m <= 0 || !has_boundary(t)) return iv;
  const Strips s = find_strips(t);
  const std::vector<char> zero = band_strips(t, s, m);
  for (Index e = 0; e < t.edge_count; ++e)
    if (zero[std::size_t(s.of_edge[e])]) iv[std::size_t(e)] = 0.0;
  return iv;
}

Level plan(const PolyTopology& t, const EdgeKnots& knots, int d, const EvRule& rule) {
  const bool open = has_boundary(t);
  if (d % 2 == 0)
    throw InputError("degree " + std::to_string(d) + (open ? " on a mesh with boundary" : " with zero intervals") +
                     ": the quad-mesh path has even degree only by the uniform dual scheme on "
                     "closed meshes; its rules at a boundary are not published (EXTRAORDINARY.md "
                     "Section 5, see docs/quad-meshes.md); use an odd degree");
  if (d < 1 || d > kMaxDegree)
    throw InputError("degree " + std::to_string(d) + " is out of range (1 .. " +
                     std::to_string(kMaxDegree) + ")");
  const std::vector<char> bnd = boundary_vertices(t);
  for (Index v = 0; v < t.vertex_count; ++v)
    if (bnd[std::size_t(v)] && t.valence[v] > 3)
      throw InputError("vertex " + std::to_string(v) + " is on the boundary with " +
                       std::to_string(t.valence[v]) +
                       " edges (extraordinary): extraordinary vertices on a boundary are not "
                       "covered by the published rules (see docs/quad-meshes.md)");
  check_rule(t, d, rule, &bnd);
  const Index nV = t.vertex_count, nE = t.edge_count, nF = t.face_count();
  const auto& iv = knots.interval;
  // Output vertices: old vertices, split edges, faces split both ways.
  std::vector<int> out_of(std::size_t(nV + nE + nF), -1);
  int count = 0;
  for (Index v = 0; v < nV; ++v) out_of[std::size_t(v)] = count++;
  for (Index e = 0; e < nE; ++e)
    if (iv[std::size_t(e)] > 0) out_of[std::size_t(nV + e)] = count++;
  for (Index f = 0; f < nF; ++f) {
    const Index h0 = t.first_halfedge(f), n = t.face_size(f);
    bool all = true;
    for (Index k = 0; k < n; ++k) all = all && iv[std::size_t(t.edge[h0 + k])] > 0;
    if (n != 4 && !all)
      throw InputError("face " + std::to_string(f) + " has " + std::to_string(n) +
                       " sides and a zero interval: a face that is not a quad needs uniform knots");
    if (n != 4 || (iv[std::size_t(t.edge[h0])] > 0 && iv[std::size_t(t.edge[h0 + 1])] > 0))
      out_of[std::size_t(nV + nE + f)] = count++;
  }
  Level L;
  auto E = [&](Index h) { return out_of[std::size_t(nV + t.edge[h])]; };
  auto side = [&](int a, int b, double h) {
    auto [it, fresh] = L.interval.emplace(std::pair<int, int>(std::min(a, b), std::max(a, b)), h);
    if (!fresh && it->second != h)
      throw std::logic_error("charted level: an output edge with two intervals");
  };
  auto add_face = [&](std::vector<int> f, std::vector<double> h) {
    for (std::size_t k = 0; k < f.size(); ++k) side(f[k], f[(k + 1) % f.size()], h[k]);
    L.faces.push_back(std::move(f));
  };
  auto I = [&](Index h) { return iv[std::size_t(t.edge[h])]; };
  for (Index f = 0; f < nF; ++f) {
    const Index h0 = t.first_halfedge(f), n = t.face_size(f);
    const int F = out_of[std::size_t(nV + nE + f)];
    if (F >= 0) {
      for (Index k = 0; k < n; ++k) {
        const Index h = h0 + k, p = t.prev(h);
        add_face({int(t.from[h]), E(h), F, E(p)},
                 {knots.near(t, h), knots.far(t, p), knots.far(t, t.prev(p)), knots.far(t, p)});
      }
      continue;
    }
    const bool split0 = I(h0) > 0, split1 = I(h0 + 1) > 0;
    if (!split0 && !split1) {
      add_face({int(t.from[h0]), int(t.from[h0 + 1]), int(t.from[h0 + 2]), int(t.from[h0 + 3])},
               {I(h0), I(h0 + 1), I(h0 + 2), I(h0 + 3)});
      continue;
    }
    // Split across one direction only: halfedges a and c get points, b and e are zero.
    const Index a = split0 ? h0 : h0 + 1, b = t.next(a), c = t.next(b), e = t.next(c);
    add_face({int(t.from[a]), E(a), E(c), int(t.from[e])}, {knots.near(t, a), 0.0, knots.far(t, c), I(e)});
    add_face({E(a), int(t.from[b]), int(t.from[c]), E(c)}, {knots.far(t, a), I(b), knots.near(t, c), 0.0});
  }

  // Rows: a regular patch where there is one, else the per-face planner.
  Charter charter(t, knots, d);
  Planner planner(t, knots, d, rule);
  Stage& st = L.stage;
  st.name = "charted";
  st.input_size = nV;
  st.row_start.assign(1, 0);
  std::vector<std::pair<Index, int>> order;  // (refined point, output index)
  for (Index p = 0; p < nV + nE + nF; ++p)
    if (out_of[std::size_t(p)] >= 0) order.push_back({p, out_of[std::size_t(p)]});
  std::sort(order.begin(), order.end(), [](const auto& x, const auto& y) { return x.second < y.second; });
  Row row;
  for (const auto& [p, o] : order) {
    (void)o;
    const int tp = per_face::point_type(t, p);
    Index hb;
    int nu = 0, nv = 0;
    if (tp == 0) {
      hb = t.vertex_halfedge[p];
    } else if (tp == 1) {
      hb = t.edge_halfedge[p - nV];
      nu = 1;
    } else {
      hb = t.first_halfedge(p - nV - nE);
      nu = nv = 1;
    }
    std::string irregular;
    const Row* r = &row;
    if (!charter.row(hb, nu, nv, row, irregular)) {
      std::string why;
      if (!planner.composed(p, planner.stages() - 1, r, why)) {
        const Index base = t.from[hb];
        const std::string named = nearest_irregular(t, base, 2 * d + 4);
        if (!named.empty()) irregular = named;
        // A zero strip that reaches the boundary is one of its clamped strips.
        bool zero = planner.zero_edge >= 0;
        if (zero && open) {
          const Strips strips = find_strips(t);
          zero = !band_strips(t, strips, (d - 1) / 2)[std::size_t(strips.of_edge[std::size_t(planner.zero_edge)])];
        }
        throw InputError(irregular + " is too close to " +
                         (zero ? "a zero interval (multiple knot)" : "the boundary") + " for degree " +
                         std::to_string(d) + " (refined point " + std::to_string(p) +
                         " needs the per-face rules there, and " + why + "): extraordinary vertices and faces "
                         "that are not quads must lie farther from the boundary and from zero "
                         "intervals than the degree's stencils reach, see docs/quad-meshes.md");
      }
    }
    for (const auto& [src, w] : *r) {
      if (w == 0) continue;
      st.source.push_back(src);
      st.weight.push_back(w);
    }
    st.row_start.push_back(Index(st.source.size()));
  }
  return L;
}

std::vector<double> output_intervals(const Level& level, const PolyTopology& out) {
  std::vector<double> iv(std::size_t(out.edge_count));
  for (Index e = 0; e < out.edge_count; ++e) {
    const Index h = out.edge_halfedge[e];
    const int a = int(out.from[h]), b = int(out.to(h));
    const std::pair<int, int> key(std::min(a, b), std::max(a, b));
    auto it = level.interval.find(key);
    if (it == level.interval.end())
      throw std::logic_error("charted level: output edge " + std::to_string(key.first) + " - " +
                             std::to_string(key.second) + " has no interval");
    iv[std::size_t(e)] = it->second;
  }
  return iv;
}

}  // namespace nurbsub::charted

namespace nurbsub {

std::vector<double> default_edge_intervals(const PolyTopology& t, int degree) {
  return degree % 2 == 1 ? charted::clamped_intervals(t, degree)
                         : std::vector<double>(std::size_t(t.edge_count), 1.0);
}

}  // namespace nurbsub
