// The charted level (charted_level.hpp): regular grid patches around each refined point read
// off the mesh and refined by the curve kernel in each direction (exact knot insertion with the
// `preserve` policy, so zero intervals get no new knot), and the closed planner's per-face rows
// near extraordinary vertices and faces that are not quads.
#include "charted_level.hpp"

#include <algorithm>
#include <bit>
#include <cstdint>
#include <exception>
#include <limits>
#include <memory>
#include <sstream>
#include <string>
#include <unordered_map>

#include "nurbsub/kernel/errors.hpp"
#include "nurbsub/kernel/level.hpp"
#include "nurbsub/kernel/memory.hpp"
#include "nurbsub/mesh/grid_mesh.hpp"
#include "grid_steps.hpp"
#include "parallel.hpp"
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
  auto by_source = [](const auto& a, const auto& b) { return a.first < b.first; };
  if (row.size() <= 16) {
    // Insertion sort, as std::sort itself sorts so few (the same order, equal sources kept in
    // turn), without its call.
    for (std::size_t i = 1; i < row.size(); ++i) {
      const auto x = row[i];
      std::size_t j = i;
      for (; j > 0 && x.first < row[j - 1].first; --j) row[j] = row[j - 1];
      row[j] = x;
    }
  } else {
    std::sort(row.begin(), row.end(), by_source);
  }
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
// (i + 1, j): all of them in `hb` (a patch built and checked cell by cell), or only row j = 0 in
// `row0`, the others found by stepping along v from there (a patch known to be regular).
struct Chart {
  Index i0 = 0, i1 = 0, j0 = 0, j1 = 0;  // cells i0 .. i1, j0 .. j1
  bool clamp_u0 = false, clamp_u1 = false, clamp_v0 = false, clamp_v1 = false;
  std::vector<Index> hb, row0;
  const PolyTopology* t = nullptr;
  Index cell(Index i, Index j) const {
    if (!hb.empty()) return hb[std::size_t((i - i0) * (j1 - j0 + 1) + (j - j0))];
    Index h = row0[std::size_t(i - i0)];
    for (; j > 0; --j) h = up_v(*t, h);
    for (; j < 0; ++j) h = down_v(*t, h);
    return h;
  }
  Index node(Index i, Index j) const {
    const Index ci = std::min(i, i1), cj = std::min(j, j1);
    Index h = cell(ci, cj);
    if (i > ci && j > cj) return t->from[t->next(t->next(h))];
    if (i > ci) return t->to(h);
    if (j > cj) return t->from[t->prev(h)];
    return t->from[h];
  }
};

// What a level reads of the input, shared by the parts that plan its rows.
struct Input {
  Input(const PolyTopology& topology, const EdgeKnots& k, int d)
      : t(topology), knots(k), degree(d), bnd(boundary_vertices(topology)) {
    // clear[v]: every vertex within d + 1 rings of faces around v is inside the mesh, of
    // valence 4, with quads only around it (1); and its edges have the mesh's largest interval,
    // split at the midpoint (2). Then the patch of any base quad at v (nodes -d .. d + 1 each
    // way from v) is a regular grid with no boundary: nothing in it needs checking; and with 2
    // its knots are those of every such patch. Distances to the nearest vertex that is not so,
    // relaxed face by face d + 1 times (each pass makes one more ring exact; they only ever fall
    // to the true distance).
    const Index nV = t.vertex_count, nF = t.face_count();
    const int far = d + 2;
    double h0 = 0;
    for (const double h : k.interval) h0 = std::max(h0, h);
    std::vector<std::array<int, 2>> dist(std::size_t(nV), {far, far});
    for (Index v = 0; v < nV; ++v)
      if (bnd[std::size_t(v)] || t.valence[v] != 4 || t.vertex_halfedge[v] < 0) dist[std::size_t(v)] = {0, 0};
    for (Index f = 0; f < nF; ++f)
      if (t.face_size(f) != 4)
        for (Index k2 = 0; k2 < t.face_size(f); ++k2) dist[std::size_t(t.from[t.first_halfedge(f) + k2])] = {0, 0};
    for (Index e = 0; e < t.edge_count; ++e) {
      const Index c = t.edge_halfedge[e];
      const double len = k.interval[std::size_t(e)];
      // As directions() reads them: the ratio of the near part along u, of the far one along v.
      if (len == h0 && k.near(t, c) / len == 0.5 && k.far(t, c) / len == 0.5) continue;
      dist[std::size_t(t.from[c])][1] = 0;
      dist[std::size_t(t.to(c))][1] = 0;
    }
    for (int pass = 0; pass <= d; ++pass)
      for (Index f = 0; f < nF; ++f) {
        const Index f0 = t.first_halfedge(f), n = t.face_size(f);
        std::array<int, 2> low{far, far};
        for (Index k2 = 0; k2 < n; ++k2) {
          const auto& x = dist[std::size_t(t.from[f0 + k2])];
          low = {std::min(low[0], x[0]), std::min(low[1], x[1])};
        }
        for (Index k2 = 0; k2 < n; ++k2) {
          auto& x = dist[std::size_t(t.from[f0 + k2])];
          x = {std::min(x[0], low[0] + 1), std::min(x[1], low[1] + 1)};
        }
      }
    clear.resize(std::size_t(nV));
    for (Index v = 0; v < nV; ++v)
      clear[std::size_t(v)] = char(dist[std::size_t(v)][0] < far ? 0 : dist[std::size_t(v)][1] < far ? 1 : 2);
  }
  const PolyTopology& t;
  const EdgeKnots& knots;
  int degree;
  std::vector<char> bnd;
  std::vector<char> clear;
};

// Why a point's patch is not regular: the element at fault, and words for it.
struct Irregular {
  MeshElementError::Element element = MeshElementError::Element::vertex;
  Index index = -1;
  std::string text;
};

// The row of a point whose patch is regular with the same knots as every such patch
// (Input::clear 2): the same terms, by node (i, j) of its chart, in the order row() makes them.
struct Pattern {
  bool ready = false;
  Index i_lo = 0, i_hi = -1, j_lo = 0, j_hi = -1;
  std::vector<std::array<Index, 2>> at;  // node (i, j) of each term
  std::vector<double> weight;

  void learn(const std::vector<std::pair<Index, double>>& tu, const std::vector<std::pair<Index, double>>& tv,
             Index i0, Index j0, Index d) {
    at.clear();
    weight.clear();
    i_lo = j_lo = d + 1;
    i_hi = j_hi = -d - 1;
    for (const auto& [pu, wu] : tu)
      for (const auto& [pv, wv] : tv) {
        const Index i = i0 + pu, j = j0 + pv;
        at.push_back({i, j});
        weight.push_back(wu * wv);
        i_lo = std::min(i_lo, i);
        i_hi = std::max(i_hi, i);
        j_lo = std::min(j_lo, j);
        j_hi = std::max(j_hi, j);
      }
    // Nodes of cells -d .. d (node (i, j) the first corner of cell (i, j)), as read below.
    ready = !at.empty() && i_lo >= -d && i_hi <= d && j_lo >= -d && j_hi <= d;
  }
  // The terms at base quad hb: the nodes found by stepping from cell to cell as Chart does.
  void apply(const PolyTopology& t, Index hb, std::vector<Index>& nodes, Row& out) const {
    const Index nj = j_hi - j_lo + 1;
    nodes.resize(std::size_t((i_hi - i_lo + 1) * nj));
    Index h = hb;
    for (Index i = 0; i > i_lo; --i) h = down_u(t, h);
    for (Index i = 0; i < i_lo; ++i) h = up_u(t, h);
    for (Index i = i_lo; i <= i_hi; ++i) {
      Index g = h;
      for (Index j = 0; j > j_lo; --j) g = down_v(t, g);
      for (Index j = 0; j < j_lo; ++j) g = up_v(t, g);
      for (Index j = j_lo; j <= j_hi; ++j) {
        nodes[std::size_t((i - i_lo) * nj + (j - j_lo))] = t.from[g];
        if (j < j_hi) g = up_v(t, g);
      }
      if (i < i_hi) h = up_u(t, h);
    }
    out.resize(at.size());
    for (std::size_t k = 0; k < at.size(); ++k)
      out[k] = {nodes[std::size_t((at[k][0] - i_lo) * nj + (at[k][1] - j_lo))], weight[k]};
  }
};

class Charter {
 public:
  explicit Charter(const Input& in) : in_(in), t_(in.t), k_(in.knots), d_(in.degree), m_((in.degree - 1) / 2) {
    chart_.t = &t_;
  }

  // The row of the refined point on the base quad of hb: old (0) or new (1) along u and v.
  // False when the patch is not regular; `why` then names the irregular element.
  bool row(Index hb, int new_u, int new_v, Row& out, Irregular& why) {
    Chart& c = chart_;
    const char clear = in_.clear[std::size_t(t_.from[hb])];
    Pattern& pattern = patterns_[std::size_t(new_u + new_v)];
    if (clear == 2 && pattern.ready) {
      pattern.apply(t_, hb, nodes_, out);
      merge_terms(out);
      return true;
    }
    if (clear)
      cross(hb, c);
    else if (!build(hb, c, why))
      return false;
    directions(c);
    clamped(c, iu_, true);
    clamped(c, iv_, false);
    const std::vector<std::pair<Index, double>>* tu = nullptr;
    const std::vector<std::pair<Index, double>>* tv = nullptr;
    try {
      tu = &row_1d(iu_, ru_, -c.i0, new_u);
      tv = &row_1d(iv_, rv_, -c.j0, new_v);
    } catch (const InputError& e) {
      // Knots the curve kernel refuses (too few points between two boundaries, too many equal
      // knots): named by the patch's vertex.
      throw MeshElementError(MeshElementError::Element::vertex, int(t_.from[hb]),
                             "the quads around vertex " + std::to_string(t_.from[hb]) + ": " + e.what());
    }
    out.clear();
    for (const auto& [pu, wu] : *tu)
      for (const auto& [pv, wv] : *tv) out.push_back({c.node(c.i0 + pu, c.j0 + pv), wu * wv});
    if (clear == 2) pattern.learn(*tu, *tv, c.i0, c.j0, d_);
    // A patch that wraps around a closed strip meets a vertex twice: one term per vertex.
    merge_terms(out);
    return true;
  }

 private:
  bool quad(Index h, Irregular& why) const {
    const Index f = t_.face(h);
    if (t_.face_size(f) == 4) return true;
    why = {MeshElementError::Element::face, f,
           "face " + std::to_string(f) + " (" + std::to_string(t_.face_size(f)) + " sides)"};
    return false;
  }
  Irregular at_vertex(Index v, const std::string& text) const {
    return {MeshElementError::Element::vertex, v, text};
  }

  // A patch whose every node is regular and inside (Input::clear at its base): cells -d .. d
  // each way, row 0 walked, the rest found on demand. The same cells build() finds.
  void cross(Index hb0, Chart& c) const {
    const Index r = d_;
    c.i0 = c.j0 = -r;
    c.i1 = c.j1 = r;
    c.clamp_u0 = c.clamp_u1 = c.clamp_v0 = c.clamp_v1 = false;
    c.hb.clear();
    c.row0.assign(std::size_t(2 * r + 1), -1);
    c.row0[std::size_t(r)] = hb0;
    for (Index i = 1; i <= r; ++i) {
      c.row0[std::size_t(r + i)] = up_u(t_, c.row0[std::size_t(r + i - 1)]);
      c.row0[std::size_t(r - i)] = down_u(t_, c.row0[std::size_t(r - i + 1)]);
    }
  }

  bool build(Index hb0, Chart& c, Irregular& why) const {
    const Index r = d_;  // cells -d .. d: the d knots each side of the point that its row reads
    c.row0.clear();
    c.clamp_u0 = c.clamp_u1 = c.clamp_v0 = c.clamp_v1 = false;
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
    std::vector<Index>& col = col_;
    std::vector<Index>& below = below_;
    col.assign(1, hb0);
    below.clear();
    if (!walk([this](Index h) { return up_u(t_, h); }, 1, c.i1, c.clamp_u1, nullptr) ||
        !walk([this](Index h) { return down_u(t_, h); }, -1, c.i0, c.clamp_u0, nullptr) ||
        !walk([this](Index h) { return up_v(t_, h); }, 1, c.j1, c.clamp_v1, &col) ||
        !walk([this](Index h) { return down_v(t_, h); }, -1, c.j0, c.clamp_v0, &below))
      return false;
    const Index nj = c.j1 - c.j0 + 1, ni = c.i1 - c.i0 + 1;
    c.hb.assign(std::size_t(ni * nj), -1);
    auto at = [&](Index i, Index j) -> Index& { return c.hb[std::size_t((i - c.i0) * nj + (j - c.j0))]; };
    for (Index j = 0; j <= c.j1; ++j) at(0, j) = col[std::size_t(j)];
    for (Index j = -1; j >= c.j0; --j) at(0, j) = below[std::size_t(-j - 1)];
    auto boundary_inside = [&](Index x) {
      why = at_vertex(t_.from[x], "the boundary at " + edge_name(t_, t_.edge[x]) + " inside its patch");
      return false;
    };
    for (Index j = c.j0; j <= c.j1; ++j) {
      for (Index i = 1; i <= c.i1; ++i) {
        const Index n = up_u(t_, at(i - 1, j));
        if (n < 0) return boundary_inside(t_.next(at(i - 1, j)));
        if (!quad(n, why)) return false;
        at(i, j) = n;
      }
      for (Index i = -1; i >= c.i0; --i) {
        const Index n = down_u(t_, at(i + 1, j));
        if (n < 0) return boundary_inside(t_.prev(at(i + 1, j)));
        if (!quad(n, why)) return false;
        at(i, j) = n;
      }
    }
    // The cells fit together along v too.
    for (Index i = c.i0; i <= c.i1; ++i)
      for (Index j = c.j0; j < c.j1; ++j)
        if (up_v(t_, at(i, j)) != at(i, j + 1)) {
          const Index v = t_.to(t_.next(at(i, j)));
          why = at_vertex(v, "the quads around vertex " + std::to_string(v) + ", which do not form a grid");
          return false;
        }
    // Nodes inside the patch are regular (valence 4, not on the boundary); nodes on a clamped
    // side are on the boundary.
    const std::vector<char>& bnd = in_.bnd;
    for (Index i = c.i0; i <= c.i1 + 1; ++i)
      for (Index j = c.j0; j <= c.j1 + 1; ++j) {
        const Index v = c.node(i, j);
        const bool on_u = (i == c.i0 && c.clamp_u0) || (i == c.i1 + 1 && c.clamp_u1);
        const bool on_v = (j == c.j0 && c.clamp_v0) || (j == c.j1 + 1 && c.clamp_v1);
        const bool inner = i > c.i0 && i <= c.i1 && j > c.j0 && j <= c.j1;
        if (inner && (t_.valence[v] != 4 || bnd[std::size_t(v)])) {
          why = at_vertex(v, "extraordinary vertex " + std::to_string(v) + " (valence " +
                                 std::to_string(t_.valence[v]) + ")");
          return false;
        }
        if ((on_u || on_v) && !bnd[std::size_t(v)]) {
          why = at_vertex(v, "the boundary near vertex " + std::to_string(v) + ", which does not run straight");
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
            << ": their intervals must be 0 (the grid path's clamped ends; see docs/quad-meshes.md), "
               "or the boundary edge-only (--boundary edge-only)";
        throw ClampedStripError(MeshElementError::Element::vertex, int(t_.from[h]), msg.str());
      }
  }

  // The patch's knot vectors (full, as Direction holds them) and ratios, into iu_, ru_, iv_,
  // rv_: beyond a clamped side m + 1 zero intervals; beyond a cut side, copies of the patch's
  // largest interval (far enough from the point not to change its row).
  void directions(const Chart& c) {
    auto fill = [&](bool clamp0, bool clamp1, std::vector<double>& knots_out, std::vector<double>& r_) {
      double big = 0;
      for (double h : edges_) big = std::max(big, h);
      if (big == 0) big = 1;
      knots_out.assign(std::size_t(m_ + 1), clamp0 ? 0.0 : big);
      r_.assign(std::size_t(m_ + 1), 0.5);
      knots_out.insert(knots_out.end(), edges_.begin(), edges_.end());
      r_.insert(r_.end(), ratios_.begin(), ratios_.end());
      knots_out.insert(knots_out.end(), std::size_t(m_ + 1), clamp1 ? 0.0 : big);
      r_.insert(r_.end(), std::size_t(m_ + 1), 0.5);
    };
    edges_.clear();
    ratios_.clear();
    for (Index i = c.i0; i <= c.i1; ++i) {
      const Index h = c.cell(i, 0);
      const double len = k_.interval[std::size_t(t_.edge[h])];
      edges_.push_back(len);
      ratios_.push_back(len > 0 ? k_.near(t_, h) / len : 0.5);
    }
    fill(c.clamp_u0, c.clamp_u1, iu_, ru_);
    edges_.clear();
    ratios_.clear();
    Index hv = c.cell(0, c.j0);
    for (Index j = c.j0; j <= c.j1; ++j) {
      // From node (0, j) to (0, j + 1): the cell's previous halfedge, the other way.
      if (j > c.j0) hv = c.hb.empty() ? up_v(t_, hv) : c.cell(0, j);
      const Index h = t_.prev(hv);
      const double len = k_.interval[std::size_t(t_.edge[h])];
      edges_.push_back(len);
      ratios_.push_back(len > 0 ? k_.far(t_, h) / len : 0.5);
    }
    fill(c.clamp_v0, c.clamp_v1, iv_, rv_);
  }

  // The kernel's row of the refined point at old knot (new = 0) or in the interval after point
  // a (new = 1), in the patch's point indices. Memoised: a regular region repeats its patches.
  const std::vector<std::pair<Index, double>>& row_1d(const std::vector<double>& iv,
                                                      const std::vector<double>& ratios, Index a,
                                                      int is_new) {
    std::vector<double>& key = key_;
    key.assign(iv.begin(), iv.end());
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
    return memo_.emplace(key, terms[std::size_t(k)]).first->second;
  }

  const Input& in_;
  const PolyTopology& t_;
  const EdgeKnots& k_;
  int d_, m_;
  Chart chart_;
  std::array<Pattern, 3> patterns_;  // old point, edge point, face point
  std::vector<Index> nodes_;
  mutable std::vector<Index> col_, below_;  // build()'s scratch
  std::vector<double> edges_, ratios_, iu_, ru_, iv_, rv_, key_;
  // Keys hashed by their bits (0 for both zeros, which compare equal).
  struct KeyHash {
    std::size_t operator()(const std::vector<double>& key) const {
      std::uint64_t h = 1469598103934665603ull;
      for (const double x : key) {
        const std::uint64_t b = x == 0 ? 0 : std::bit_cast<std::uint64_t>(x);
        h = (h ^ b) * 1099511628211ull;
        h ^= h >> 29;
      }
      return std::size_t(h);
    }
  };
  // Node-based: the rows handed out stay where they are as others are added.
  std::unordered_map<std::vector<double>, std::vector<std::pair<Index, double>>, KeyHash> memo_;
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
// by rings of faces; index -1 if there is none within `rings`.
Irregular nearest_irregular(const PolyTopology& t, Index v, int rings) {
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
        return {MeshElementError::Element::vertex, x,
                "extraordinary vertex " + std::to_string(x) + " (valence " + std::to_string(t.valence[x]) + ")"};
      for (const Index f : faces_at[std::size_t(x)]) {
        if (t.face_size(f) != 4)
          return {MeshElementError::Element::face, f,
                  "face " + std::to_string(f) + " (" + std::to_string(t.face_size(f)) + " sides)"};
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

bool needed(const EdgeKnots& knots, bool boundary) {
  return boundary || std::find(knots.interval.begin(), knots.interval.end(), 0.0) != knots.interval.end();
}

bool needed(const PolyTopology& t, const EdgeKnots& knots) { return needed(knots, has_boundary(t)); }

namespace {

// Per strip: whether it is one of the m strips running along a boundary (reached from a
// boundary vertex of valence 3 by its spoke into the mesh and straight on through regular
// vertices, depth 1 .. m).
std::vector<char> band_strips(const PolyTopology& t, const Strips& s, int m) {
  const std::vector<char> bnd = boundary_vertices(t);
  std::vector<char> band(std::size_t(s.count), 0);
  for (Index h = 0; h < t.halfedge_count() && m > 0; ++h) {
    if (t.twin[h] >= 0 || t.face_size(t.face(h)) != 4) continue;
    // From a boundary vertex into the mesh; at a corner (2 edges) along the boundary round it,
    // whose strip is the one along the other side there.
    const Index b = t.to(h);
    if (t.valence[b] != 3 && t.valence[b] != 2) continue;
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

namespace {

// Which refined point p is, in the input's words.
std::string point_name(const PolyTopology& t, Index p) {
  const Index nV = t.vertex_count, nE = t.edge_count;
  switch (per_face::point_type(t, p)) {
    case 0: return "the point of vertex " + std::to_string(p);
    case 1: return "the new point on " + edge_name(t, p - nV);
    default: return "the new point in face " + std::to_string(p - nV - nE);
  }
}

// The base quad of refined point p (its chart's cell (0, 0)), and whether p is new along u, v.
void base_of(const PolyTopology& t, Index p, Index& hb, int& nu, int& nv) {
  const Index nV = t.vertex_count, nE = t.edge_count;
  const int tp = per_face::point_type(t, p);
  nu = nv = 0;
  if (tp == 0) {
    hb = t.vertex_halfedge[p];
  } else if (tp == 1) {
    hb = t.edge_halfedge[p - nV];
    nu = 1;
  } else {
    hb = t.first_halfedge(p - nV - nE);
    nu = nv = 1;
  }
}

// What one part of the refined points left: the points whose patch is not regular (for the
// planner, on the calling thread, which alone calls the rule), and the first point whose row
// threw, if any (the part stops there).
struct Part {
  std::vector<Index> deferred;
  Index failed = -1;
  std::exception_ptr error;
};

// Hands a row to the sink without its zero terms (removed in place).
void emit(RowSink& sink, Index r, Row& row) {
  std::erase_if(row, [](const auto& term) { return term.second == 0; });
  sink.row(r, row);
}

}  // namespace

Level plan(const PolyTopology& t, const EdgeKnots& knots, int d, const EvRule& rule, RowSink& sink, int threads) {
  const bool open = has_boundary(t);
  if (d % 2 == 0)
    throw InputError("degree " + std::to_string(d) + (open ? " on a mesh with boundary" : " with zero intervals") +
                     ": the quad-mesh path has even degree only by the uniform dual scheme on "
                     "closed meshes; its rules at a boundary are not published (see "
                     "docs/spec/quad-meshes.md, section 5); use an odd degree");
  if (d < 1 || d > kMaxDegree)
    throw InputError("degree " + std::to_string(d) + " is out of range (1 .. " +
                     std::to_string(kMaxDegree) + ")");
  const Input in(t, knots, d);
  const std::vector<char>& bnd = in.bnd;
  for (Index v = 0; v < t.vertex_count; ++v)
    if (bnd[std::size_t(v)] && t.valence[v] > 3)
      throw MeshElementError(MeshElementError::Element::vertex, int(v),
                             "vertex " + std::to_string(v) + " is on the boundary with " +
                                 std::to_string(t.valence[v]) +
                                 " edges (extraordinary): extraordinary vertices on a clamped boundary "
                                 "are not covered by the published rules (see docs/quad-meshes.md); "
                                 "--boundary edge-only takes them");
  check_rule(t, d, rule, &bnd);
  const Index nV = t.vertex_count, nE = t.edge_count, nF = t.face_count(), N = nV + nE + nF;
  const auto& iv = knots.interval;
  // Output vertices: old vertices, split edges, faces split both ways.
  std::vector<Index> out_of(std::size_t(N), -1);
  Index count = 0;
  for (Index v = 0; v < nV; ++v) out_of[std::size_t(v)] = count++;
  for (Index e = 0; e < nE; ++e)
    if (iv[std::size_t(e)] > 0) out_of[std::size_t(nV + e)] = count++;
  for (Index f = 0; f < nF; ++f) {
    const Index h0 = t.first_halfedge(f), n = t.face_size(f);
    bool all = true;
    for (Index k = 0; k < n; ++k) all = all && iv[std::size_t(t.edge[h0 + k])] > 0;
    if (n != 4 && !all)
      throw MeshElementError(MeshElementError::Element::face, int(f),
                             "face " + std::to_string(f) + " has " + std::to_string(n) +
                                 " sides and a zero interval: a face that is not a quad needs uniform knots");
    if (n != 4 || (iv[std::size_t(t.edge[h0])] > 0 && iv[std::size_t(t.edge[h0 + 1])] > 0))
      out_of[std::size_t(nV + nE + f)] = count++;
  }
  // Every quad's opposite sides split alike (strips of one interval; checked, as a caller may
  // hand any knots).
  for (Index f = 0; f < nF; ++f) {
    if (t.face_size(f) != 4) continue;
    const Index h0 = t.first_halfedge(f);
    for (Index k = 0; k < 2; ++k)
      if ((iv[std::size_t(t.edge[h0 + k])] > 0) != (iv[std::size_t(t.edge[h0 + k + 2])] > 0))
        throw MeshElementError(MeshElementError::Element::face, int(f),
                               "face " + std::to_string(f) + ": " + edge_name(t, t.edge[h0 + k]) + " and " +
                                   edge_name(t, t.edge[h0 + k + 2]) +
                                   " are opposite sides of a quad (one strip), but only one has a zero interval");
  }
  // The output quads (halfedge 4 g + j from corner j of quad g), numbered as topology_from_mesh
  // numbers the mesh that add_face makes of them face by face: sides taken in order, an edge
  // made at the first side of each pair (its canonical halfedge), each vertex's halfedge its
  // first side. Opposite sides are known by construction: inside an input face, from its
  // pattern; along an input halfedge h, its pieces (piece0 from from[h], piece1 on to to(h)
  // when h is split) meet those of its twin, once that has been made.
  Level L;
  PolyTopology& o = L.output;
  L.edge_point.assign(out_of.begin() + nV, out_of.begin() + nV + nE);
  const Index nH = t.halfedge_count();
  Index quads = 0;
  for (Index f = 0; f < nF; ++f) {
    const Index h0 = t.first_halfedge(f);
    quads += out_of[std::size_t(nV + nE + f)] >= 0 ? t.face_size(f)
             : (iv[std::size_t(t.edge[h0])] > 0 || iv[std::size_t(t.edge[h0 + 1])] > 0) ? 2 : 1;
  }
  const std::size_t nq = std::size_t(4 * quads);
  o.vertex_count = count;
  reserve_huge(o.from, nq);
  reserve_huge(o.twin, nq);
  reserve_huge(o.edge, nq);
  o.from.resize(nq);
  o.twin.resize(nq, TopoIndex(-1));  // -1: on the boundary, unless paired
  o.edge.resize(nq);
  reserve_huge(o.edge_halfedge, nq);  // at most an edge per side; untouched beyond their number
  reserve_huge(L.output_intervals, nq);
  o.valence.assign(std::size_t(count), 0);
  o.vertex_halfedge.assign(std::size_t(count), TopoIndex(-1));
  std::vector<Index> piece0, piece1;
  reserve_huge(piece0, std::size_t(nH));
  reserve_huge(piece1, std::size_t(nH));
  piece0.resize(std::size_t(nH), -1);
  piece1.resize(std::size_t(nH), -1);
  // The knots as EdgeKnots::near and far read them.
  const auto* edge_of = t.edge.data();
  const auto* canonical = t.edge_halfedge.data();
  const double* left = knots.left.data();
  const double* right = knots.right.data();
  auto near = [&](Index h) { const Index e = edge_of[h]; return canonical[e] == h ? left[e] : right[e]; };
  auto far = [&](Index h) { const Index e = edge_of[h]; return canonical[e] == h ? right[e] : left[e]; };
  auto E = [&](Index h) { return out_of[std::size_t(nV + edge_of[h])]; };
  auto I = [&](Index h) { return iv[std::size_t(edge_of[h])]; };
  // One side, in order: q from corner c with interval x, opposite `other` (-1: none made yet).
  Index edges = 0;
  auto side = [&](Index q, Index c, double x, Index other) {
    o.from[std::size_t(q)] = TopoIndex(c);
    ++o.valence[std::size_t(c)];
    if (o.vertex_halfedge[std::size_t(c)] < 0) o.vertex_halfedge[std::size_t(c)] = TopoIndex(q);
    if (other >= 0) {
      o.twin[std::size_t(q)] = TopoIndex(other);
      o.twin[std::size_t(other)] = TopoIndex(q);
      o.edge[std::size_t(q)] = o.edge[std::size_t(other)];
      if (L.output_intervals[std::size_t(o.edge[std::size_t(q)])] != x)
        throw std::logic_error("charted level: an output edge with two intervals");
      return;
    }
    o.edge[std::size_t(q)] = TopoIndex(edges++);
    o.edge_halfedge.push_back(TopoIndex(q));
    L.output_intervals.push_back(x);
  };
  // The piece of input halfedge h that q is (0: from from[h], 1: on to to(h)), met with its
  // twin's made so far.
  auto piece = [&](Index q, Index h, int which, Index c, double x) {
    (which == 0 ? piece0 : piece1)[std::size_t(h)] = q;
    const Index tw = t.twin[h];
    Index other = -1;
    if (tw >= 0) other = which == 1 ? piece0[std::size_t(tw)] : I(h) > 0 ? piece1[std::size_t(tw)] : piece0[std::size_t(tw)];
    side(q, c, x, other);
  };
  Index q = 0;
  for (Index f = 0; f < nF; ++f) {
    const Index h0 = t.first_halfedge(f), n = t.face_size(f);
    const Index F = out_of[std::size_t(nV + nE + f)];
    if (F >= 0) {
      // Quad k: from[h], E(h), F, E(prev h); its side 1 meets side 2 of quad k + 1.
      const Index q0 = q;
      for (Index k = 0; k < n; ++k, q += 4) {
        const Index h = h0 + k, p = k > 0 ? h - 1 : h0 + n - 1, pp = k > 1 ? h - 2 : h0 + n - 2 + k;
        const double fp = far(p);
        piece(q, h, 0, t.from[h], near(h));
        side(q + 1, E(h), fp, k + 1 == n ? q0 + 2 : -1);
        side(q + 2, F, far(pp), k > 0 ? q - 4 + 1 : -1);
        piece(q + 3, p, 1, E(p), fp);
      }
      continue;
    }
    const bool split0 = I(h0) > 0, split1 = I(h0 + 1) > 0;
    if (!split0 && !split1) {
      for (Index k = 0; k < 4; ++k) piece(q + k, h0 + k, 0, t.from[h0 + k], I(h0 + k));
      q += 4;
      continue;
    }
    // Split across one direction only: halfedges a and c get points, b and e are zero. Quad A
    // (from[a], E(a), E(c), from[e]) and quad B (E(a), from[b], from[c], E(c)); A's side 1
    // meets B's side 3.
    const Index a = split0 ? h0 : h0 + 1, b = a + 1, c = split0 ? h0 + 2 : h0 + 3, e = split0 ? h0 + 3 : h0;
    piece(q, a, 0, t.from[a], near(a));
    side(q + 1, E(a), 0.0, -1);
    piece(q + 2, c, 1, E(c), far(c));
    piece(q + 3, e, 0, t.from[e], I(e));
    piece(q + 4, a, 1, E(a), far(a));
    piece(q + 5, b, 0, t.from[b], I(b));
    piece(q + 6, c, 0, t.from[c], near(c));
    side(q + 7, E(c), 0.0, q + 1);
    q += 8;
  }
  o.edge_count = edges;
  // An edge with one side counts at its other end too.
  auto next_q = [](Index x) { return (x & ~Index(3)) | ((x + 1) & 3); };
  for (Index x = 0; x < Index(nq); ++x)
    if (o.twin[std::size_t(x)] < 0) ++o.valence[std::size_t(o.from[std::size_t(next_q(x))])];
  piece0 = {};
  piece1 = {};

  // Rows: a regular patch where there is one (split among the threads), else the per-face
  // planner. Each row is a function of its point alone, so the parts give the same rows as one.
  sink.begin(count);
  const int parts = N < 4096 ? 1 : std::max(1, threads);
  std::vector<Part> part(static_cast<std::size_t>(parts));
  for_parts(parts, N, [&](int k, Index begin, Index end) {
    Part& P = part[std::size_t(k)];
    Charter charter(in);
    Row row;
    Irregular irregular;
    for (Index p = begin; p < end; ++p) {
      if (out_of[std::size_t(p)] < 0) continue;
      Index hb;
      int nu, nv;
      base_of(t, p, hb, nu, nv);
      try {
        if (!charter.row(hb, nu, nv, row, irregular)) {
          P.deferred.push_back(p);
          continue;
        }
        emit(sink, out_of[std::size_t(p)], row);
      } catch (...) {
        P.failed = p;
        P.error = std::current_exception();
        return;
      }
    }
  });
  // The first point whose row threw, and the planner's rows of the points before it, in order:
  // the same refusal as one pass over the points in order.
  Index stop = N;
  std::exception_ptr first;
  for (const Part& P : part)
    if (P.error) {
      stop = P.failed;
      first = P.error;
      break;
    }
  std::unique_ptr<Planner> planner;
  Row copy;
  for (const Part& P : part)
    for (const Index p : P.deferred) {
      if (p >= stop) break;
      if (!planner) planner = std::make_unique<Planner>(t, knots, d, rule);
      const Row* r = nullptr;
      std::string why;
      if (planner->composed(p, planner->stages() - 1, r, why)) {
        copy = *r;
        emit(sink, out_of[std::size_t(p)], copy);
        continue;
      }
      // Refused: named by the irregular element nearest to the point's patch, else by what
      // made the patch irregular.
      Index hb;
      int nu, nv;
      base_of(t, p, hb, nu, nv);
      Irregular irregular;
      Row scratch;
      Charter(in).row(hb, nu, nv, scratch, irregular);
      const Irregular named = nearest_irregular(t, t.from[hb], 2 * d + 4);
      if (named.index >= 0) irregular = named;
      // A zero strip that reaches the boundary is one of its clamped strips.
      bool zero = planner->zero_edge >= 0;
      if (zero && open) {
        const Strips strips = find_strips(t);
        zero = !band_strips(t, strips, (d - 1) / 2)[std::size_t(strips.of_edge[std::size_t(planner->zero_edge)])];
        if (!zero)  // a clamped strip: the boundary's, whether given or by default
          why = "its knot windows reach the clamped strip along the boundary (at " +
                edge_name(t, planner->zero_edge) + ")";
      }
      throw MeshElementError(irregular.element, int(irregular.index),
                             irregular.text + " is too close to " +
                                 (zero ? "a zero interval (multiple knot)" : "the boundary") + " for degree " +
                                 std::to_string(d) + " (" + point_name(t, p) +
                                 " needs the per-face rules there, and " + why +
                                 "): extraordinary vertices and faces that are not quads must lie farther "
                                 "from a clamped boundary and from zero intervals than the degree's "
                                 "stencils reach, see docs/quad-meshes.md" +
                                 (zero ? std::string() : "; --boundary edge-only takes them"));
    }
  if (first) std::rethrow_exception(first);
  return L;
}

Level plan(const PolyTopology& t, const EdgeKnots& knots, int d, const EvRule& rule, Stage& stage) {
  struct Rows : RowSink {
    std::vector<Row> rows;
    void begin(Index n) override { rows.assign(std::size_t(n), {}); }
    void row(Index r, std::span<const std::pair<Index, double>> terms) override {
      rows[std::size_t(r)].assign(terms.begin(), terms.end());
    }
  } rows;
  Level L = plan(t, knots, d, rule, rows, 1);
  stage = Stage{};
  stage.name = "charted";
  stage.input_size = t.vertex_count;
  for (const Row& r : rows.rows) {
    for (const auto& [src, w] : r) {
      stage.source.push_back(src);
      stage.weight.push_back(w);
    }
    stage.row_start.push_back(Index(stage.source.size()));
  }
  return L;
}

}  // namespace nurbsub::charted

namespace nurbsub {

std::vector<double> default_edge_intervals(const PolyTopology& t, int degree) {
  return degree % 2 == 1 ? charted::clamped_intervals(t, degree)
                         : std::vector<double>(std::size_t(t.edge_count), 1.0);
}

}  // namespace nurbsub
