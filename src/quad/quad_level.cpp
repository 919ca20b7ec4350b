// One level of the per-face rules (docs/spec/quad-meshes.md §2) as weight tables: the rows of
// each refined point come from point_rules.hpp (written once for any scalar type); regular
// points with uniform knots share their type's rows, planned once. The level is applied stage
// by stage, the last stage straight into the output mesh.
#include "nurbsub/quad/quad_level.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <span>
#include <sstream>

#include "nurbsub/kernel/errors.hpp"
#include "nurbsub/kernel/memory.hpp"
#include "nurbsub/mesh/grid_mesh.hpp"
#include "nurbsub/mesh/mesh_build.hpp"
#include <OpenMesh/Core/Utils/PropertyManager.hh>
#include "nurbsub/quad/quad_mesh.hpp"
#include "charted_level.hpp"
#include "walls.hpp"
#include "parallel.hpp"
#include "regular_tiles.hpp"
#include "point_rules.hpp"

namespace nurbsub {
namespace {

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

namespace {

// Even degree: the uniform dual scheme of Zorin-Schroeder and Stam (docs/spec/quad-meshes.md
// §4): linear subdivision, then d - 1 centroid averages, alternating to the dual mesh and back;
// an odd number of them, so the output lives on the dual of the refined mesh.
QuadLevel plan_dual_level(const PolyTopology& t, const EdgeKnots& knots, int d,
                          const EvRule& rule) {
  // The dual has a face per vertex of the refined mesh, as many sides as its edges.
  for (Index v = 0; v < t.vertex_count; ++v)
    if (t.valence[v] == 2)
      throw MeshElementError(MeshElementError::Element::vertex, int(v),
                             "vertex " + std::to_string(v) + " has only 2 edges: even degree " +
                                 std::to_string(d) + " (the dual scheme) would make a face of 2 "
                                 "sides there; use an odd degree, or remove the vertex");
  const double h0 = knots.left.empty() ? 0.0 : knots.left[0];
  for (Index e = 0; e < t.edge_count; ++e)
    if (knots.left[e] != h0 || knots.right[e] != h0)
      throw InputError("even degree " + std::to_string(d) + " with non-uniform knots (" +
                       edge_name(t, e) + " differs from edge 0, or its new knot is not at the "
                       "midpoint): non-uniform even-degree rules at extraordinary vertices are "
                       "not published (Cashman et al. 2009 leave them to future work, see "
                       "docs/quad-meshes.md); grids take the grid path");
  for (int n : t.valence)
    if (n != 4) rule.check(d, n);
  QuadLevel lin = plan_quad_level(t, knots, 1, *unmodified_rule());
  QuadLevel L;
  L.degree = d;
  const PolyTopology& r = lin.output;
  L.stages.push_back(std::move(lin.stages.at(0)));
  L.stages.back().name = "linear";
  for (int step = 1; step < d; ++step) {
    const bool to_dual = step % 2 == 1;
    Stage s;
    s.name = "average " + std::to_string(step);
    if (to_dual) {
      s.input_size = r.vertex_count;
      for (Index g = 0; g < r.face_count(); ++g) {
        const Index h = r.first_halfedge(g), n = r.face_size(g);
        for (Index k = 0; k < n; ++k) {
          s.source.push_back(r.from[h + k]);
          s.weight.push_back(1.0 / double(n));
        }
        s.row_start.push_back(Index(s.source.size()));
      }
    } else {
      s.input_size = r.face_count();
      for (Index v = 0; v < r.vertex_count; ++v) {
        const Index y0 = r.vertex_halfedge[v];
        Index y = y0;
        do {
          s.source.push_back(r.face(y));
          s.weight.push_back(1.0 / double(r.valence[v]));
          y = r.rotate(y);
        } while (y != y0);
        s.row_start.push_back(Index(s.source.size()));
      }
    }
    L.stages.push_back(std::move(s));
  }
  L.output = dual_topology(r);
  // Uniform knots stay uniform: every edge of the dual gets the refined interval.
  L.output_intervals.assign(std::size_t(L.output.edge_count), lin.output_intervals.empty() ? 0.0 : lin.output_intervals[0]);
  return L;
}

}  // namespace

namespace {

// A level as plan_level_impl returns it. In compact form (uniform knots, odd degree) the stage
// tables hold the rows of `listed` points only, in increasing order: the points whose
// neighbourhood is not regular (an extraordinary vertex or a face that is not a quad among
// the point and its neighbours) and the first regular point of each type. Every other point
// is regular, and its rows are `regular[type]`: with uniform knots they depend only on the
// point's type (old vertex, edge point, face point), its sources being the point itself, its
// edge neighbours and its diagonal neighbours in ring order (regular_sources).
struct RegularRow {
  int terms = 0;
  std::array<int, 9> slot{};  // 0 the point, 1 + k edge neighbour k, 5 + k diagonal neighbour k
  std::array<double, 9> weight{};
  unsigned used() const {  // bit k: slot k has a term
    unsigned u = 0;
    for (int k = 0; k < terms; ++k) u |= 1u << slot[std::size_t(k)];
    return u;
  }
};
struct PlannedLevel {
  QuadLevel level;
  bool compact = false;
  // Compact levels leave level.output_intervals empty: every refined edge gets this part.
  double uniform_part = 0;
  std::vector<Index> listed;
  std::array<std::vector<RegularRow>, 3> regular;  // per type, per stage (final: a copy)
  // Compact levels of closed quad meshes: the regular regions' points as tiles on the grid
  // path's stencils (regular_tiles.hpp); the stages then run only where the others need them.
  tiles::Plan tiles;
};

// with_output: whether QuadLevel::output is built (the planning itself reads only the input
// topology: the refined links, intervals and rings are formulas of it). compact: see
// PlannedLevel (only taken with uniform knots).
// walls: the level's boundaries and sharp lines (walls.hpp), whose points take wall rows and
// whose neighbours mirror their knot windows there; null for a closed mesh without them.
PlannedLevel plan_level_impl(const PolyTopology& t, const EdgeKnots& knots, int d,
                             const EvRule& rule, bool with_output, bool compact = false,
                             const walls::LevelWalls* walls = nullptr) {
  if (d < 1 || d > kMaxDegree)
    throw InputError("degree " + std::to_string(d) + " is out of range (1 .. " +
                     std::to_string(kMaxDegree) + ")");
  if (d % 2 == 0) {
    PlannedLevel dual;
    dual.level = plan_dual_level(t, knots, d, rule);
    return dual;
  }
  // t is closed or has walls: plan_quad_level and prepare() send other meshes with boundary to
  // the charted level, and the refinement of a closed mesh is closed. Points on walls take no
  // EV rule.
  if (walls) {
    std::vector<char> skip(walls->on_wall.begin(), walls->on_wall.begin() + t.vertex_count);
    charted::check_rule(t, d, rule, &skip);
  } else {
    charted::check_rule(t, d, rule);
  }
  const int m = (d - 1) / 2;
  PlannedLevel planned;
  QuadLevel& L = planned.level;
  L.degree = d;
  if (with_output) L.output = refine_topology(t);
  const Index nV = t.vertex_count, nE = t.edge_count, N = nV + nE + t.face_count();
  const Index nH = t.halfedge_count(), nE2 = 2 * nE + nH;  // refined edges
  per_face::RefinedIntervals<double> ri(t, d, knots.left, knots.right);
  if (walls) {
    ri.wall = &walls->edge_mirror;
    ri.has_boundary = true;
  }
  const bool uniform = ri.uniform;
  planned.compact = compact && uniform;
  // Compact form: the points with an extraordinary vertex or a non-quad face point among
  // themselves and their sources (an EV's refined ring, and everything around a non-quad
  // face), which are planned one by one.
  std::vector<char> irregular;
  if (planned.compact) {
    irregular.assign(std::size_t(N), 0);
    const Index E0 = nV, F0 = nV + nE;
    for (Index v = 0; v < nV; ++v) {
      if (walls && walls->on_wall[std::size_t(v)]) continue;  // a wall point: marked below
      if (t.valence[v] == 4) continue;
      irregular[v] = 1;
      const Index h0 = t.vertex_halfedge[v];
      Index h = h0;
      do {
        irregular[E0 + t.edge[h]] = 1;
        irregular[F0 + t.face(h)] = 1;
        h = t.rotate(h);
      } while (h != h0);
    }
    for (Index f = 0; f < t.face_count(); ++f) {
      if (t.face_size(f) == 4) continue;
      irregular[F0 + f] = 1;
      for (Index k = 0; k < t.face_size(f); ++k) {
        const Index h = t.first_halfedge(f) + k;
        irregular[E0 + t.edge[h]] = 1;
        irregular[t.from[h]] = 1;
      }
    }
    // Points on walls take their own rows; every other point's row is its type's regular row
    // (uniform knots, and no EV multiplier from a source on a wall).
    if (walls)
      for (Index p = 0; p < N; ++p)
        if (walls::takes_wall_rows(t, *walls, p)) irregular[std::size_t(p)] = 1;
  }
  // Refined edges 2 e and 2 e + 1 are the parts of edge e, 2 nE + h the inner edge of quad h
  // (refine_topology's numbering), whose interval is the far part of the previous edge.
  if (planned.compact) {
    planned.uniform_part = ri.part;
  } else if (uniform) {
    L.output_intervals.assign(std::size_t(nE2), ri.part);
  } else {
    L.output_intervals.resize(std::size_t(nE2));
    for (Index e = 0; e < nE; ++e) {
      L.output_intervals[2 * e] = knots.left[e];
      L.output_intervals[2 * e + 1] = knots.right[e];
    }
    for (Index h = 0; h < nH; ++h) L.output_intervals[2 * nE + h] = knots.far(t, t.prev(h));
  }

  const bool has_final = rule.has_final_stage(d);
  const Index rows = planned.compact ? 0 : N;  // reserved: compact tables are short
  L.stages.push_back(make_stage("refine", nV, rows, 3 * rows));
  for (int s = 1; s <= m; ++s)
    L.stages.push_back(make_stage("smooth " + std::to_string(s), N, rows, 9 * rows));
  Stage final_stage;
  if (has_final) final_stage = make_stage("final", N, rows, rows);
  auto stage_of = [&](std::size_t s) -> Stage& {
    return s < L.stages.size() ? L.stages[s] : final_stage;
  };

  per_face::Neighbourhood nb;
  per_face::PointScratch<double> scratch;
  std::vector<Row> point;
  // With uniform knots a regular point's rows depend only on its type: planned once per type,
  // then reused with the point's own sources (slot order: the point, its edge neighbours, its
  // diagonal neighbours).
  std::array<std::vector<RegularRow>, 3> memo;
  Index slot_src[9];
  for (Index p = 0; p < N; ++p) {
    const int tp = per_face::point_type(t, p);
    if (planned.compact) {
      if (!irregular[p] && !planned.regular[std::size_t(tp)].empty()) {
        // On to the next irregular point or the first point of the next type.
        const Index type_end = tp == 0 ? nV : tp == 1 ? nV + nE : N;
        const char* next = std::find(irregular.data() + p, irregular.data() + type_end, 1);
        p = Index(next - irregular.data()) - 1;
        continue;
      }
      planned.listed.push_back(p);
    }
    if (walls && walls::takes_wall_rows(t, *walls, p)) {
      walls::wall_rows(t, ri, knots, *walls, rule, p, nb, scratch, point);
      for (std::size_t s = 0; s < point.size(); ++s) append(stage_of(s), point[s]);
      continue;
    }
    per_face::neighbourhood(t, p, nb);
    bool regular = uniform && nb.ring.size() == 4 && per_face::refined_valence(t, p) == 4;
    for (std::size_t k = 0; k < nb.en.size() && regular; ++k)
      regular = per_face::refined_valence(t, nb.en[k]) == 4 &&
                per_face::refined_valence(t, nb.dn[k]) == 4;
    auto& pattern = memo[std::size_t(tp)];
    if (regular && !pattern.empty()) {
      slot_src[0] = p;
      for (std::size_t k = 0; k < 4; ++k) {
        slot_src[1 + k] = nb.en[k];
        slot_src[5 + k] = nb.dn[k];
      }
      for (std::size_t s = 0; s < pattern.size(); ++s) {
        Stage& st = stage_of(s);
        const RegularRow& rr = pattern[s];
        for (int k = 0; k < rr.terms; ++k) {
          st.source.push_back(slot_src[rr.slot[std::size_t(k)]]);
          st.weight.push_back(rr.weight[std::size_t(k)]);
        }
        st.row_start.push_back(Index(st.source.size()));
      }
      continue;
    }
    per_face::point_rows<double>(t, ri, rule, p, nb, scratch, point, walls ? &walls->on_wall : nullptr);
    if (walls && d == 3 && walls::smooth_triangle_row(t, *walls, p, point[1])) regular = false;
    for (std::size_t s = 0; s < point.size(); ++s) append(stage_of(s), point[s]);
    if (regular) {
      // The same rows by slot, for the next regular points of this type.
      for (const Row& row : point) {
        RegularRow rr;
        for (const auto& [src, w] : row) {
          int j = 0;
          while (scratch.src[std::size_t(j)] != src) ++j;
          rr.slot[std::size_t(rr.terms)] = j;
          rr.weight[std::size_t(rr.terms++)] = w;
        }
        pattern.push_back(rr);
      }
      if (planned.compact) planned.regular[std::size_t(tp)] = pattern;
    }
  }
  if (has_final) L.stages.push_back(std::move(final_stage));
  if (planned.compact) {
    std::vector<char> blocked;  // vertices on walls, which no tile may hold
    if (walls) {
      blocked.assign(std::size_t(nV), 0);
      for (Index e = 0; e < nE; ++e)
        if (walls->edge_wall[std::size_t(e)]) {
          const Index c = t.edge_halfedge[e];
          blocked[std::size_t(t.from[c])] = blocked[std::size_t(t.to(c))] = 1;
        }
      for (Index v = 0; v < nV; ++v)
        if (walls::takes_wall_rows(t, *walls, v)) blocked[std::size_t(v)] = 1;
    }
    planned.tiles = tiles::plan(t, d, walls ? &blocked : nullptr);
  }
  return planned;
}

// The sources of a regular refined point p in slot order (see RegularRow): per_face::neighbourhood's
// lists for a valence-4 point, written straight into an array (this runs for every point the
// tiles leave, at every stage); only the slots in `used` (bit k: slot k) are looked up, as most
// rows have few terms. QuadRules.RegularTiles_* checks the two agree, bit for bit in the
// result, on the points no tile owns.
inline void regular_sources(const PolyTopology& t, Index p, int type, unsigned used, Index* src) {
  const Index nV = t.vertex_count, E0 = nV, F0 = nV + t.edge_count;
  src[0] = p;
  if (type == 0) {
    Index h = t.vertex_halfedge[p];
    for (int k = 0; k < 4; ++k) {
      src[1 + k] = E0 + t.edge[h];
      src[5 + k] = F0 + t.face(h);
      h = t.twin[t.prev(h)];
    }
  } else if (type == 1) {
    const Index c = t.edge_halfedge[p - E0];
    const Index nc = t.next(c);
    if (used & 0x2) src[1] = F0 + t.face(c);
    if (used & 0x4) src[2] = t.from[c];
    if (used & 0x10) src[4] = t.from[nc];
    if (used & 0x20) src[5] = E0 + t.edge[t.prev(c)];
    if (used & 0x100) src[8] = E0 + t.edge[nc];
    if (used & 0xC8) {
      const Index tw = t.twin[c];
      src[3] = F0 + t.face(tw);
      src[6] = E0 + t.edge[t.next(tw)];
      src[7] = E0 + t.edge[t.prev(tw)];
    }
  } else {
    const Index h0 = t.first_halfedge(p - F0);
    for (Index k = 0; k < 4; ++k) {
      src[1 + k] = E0 + t.edge[t.prev(h0 + k)];
      src[5 + k] = t.from[h0 + k];
    }
  }
}

// The indices first, ..., last - 1 as a range of Index (what std::views::iota gives, which
// clang 14 cannot compile with libstdc++ 12).
struct IndexRange {
  struct iterator {
    Index i;
    Index operator*() const { return i; }
    iterator& operator++() {
      ++i;
      return *this;
    }
    bool operator==(const iterator&) const = default;
  };
  Index first, last;
  iterator begin() const { return {first}; }
  iterator end() const { return {last}; }
};

// The rows of stage s for `points` (increasing), each handed to sink(row, value). A compact
// level (PlannedLevel) takes listed points from the table rows and the others from their type's
// regular row; the sums run in the order the table rows would list them, so the result is the
// one the full tables give.
template <class P, class Ops, class Points, class Sink>
void run_stage(const PolyTopology& t, const PlannedLevel& pl, std::size_t s, const P* in,
               const Points& points, Sink& sink) {
  const Stage& st = pl.level.stages[s];
  const std::span<const P> input(in, std::size_t(st.input_size));
  if (!pl.compact) {
    for (Index r : points) sink(r, combine_row<P, Ops>(st, r, input));
    return;
  }
  if (points.begin() == points.end()) return;
  const Index nV = t.vertex_count, nE = t.edge_count;
  struct TypeRow {
    RegularRow rr;
    bool copy = false;
    unsigned used = 0;
  };
  std::array<TypeRow, 3> types;
  for (std::size_t type = 0; type < 3; ++type) {
    if (pl.regular[type].empty()) continue;
    TypeRow& tr = types[type];
    tr.rr = pl.regular[type][s];
    tr.copy = tr.rr.terms == 1 && tr.rr.slot[0] == 0 && tr.rr.weight[0] == 1.0;
    tr.used = tr.rr.used();
  }
  std::size_t i = std::size_t(std::lower_bound(pl.listed.begin(), pl.listed.end(),
                                               Index(*points.begin())) -
                              pl.listed.begin());
  for (Index p : points) {
    while (i < pl.listed.size() && pl.listed[i] < p) ++i;
    if (i < pl.listed.size() && pl.listed[i] == p) {
      sink(p, combine_row<P, Ops>(st, Index(i), input));
      ++i;
      continue;
    }
    const int type = p < nV ? 0 : p < nV + nE ? 1 : 2;
    const TypeRow& tr = types[std::size_t(type)];
    if (tr.copy) {
      sink(p, in[p]);
      continue;
    }
    Index src[9];
    regular_sources(t, p, type, tr.used, src);
    const RegularRow& rr = tr.rr;
    P acc = Ops::scaled(rr.weight[0], in[src[rr.slot[0]]]);
    for (int k = 1; k < rr.terms; ++k)
      Ops::add_scaled(acc, rr.weight[std::size_t(k)], in[src[rr.slot[std::size_t(k)]]]);
    sink(p, acc);
  }
}

// A tiled compact level's per-point work: for each stage, the points (increasing) whose rows
// the points no tile owns depend on, the last stage's being those points themselves.
std::vector<std::vector<TopoIndex>> untiled_points(const PolyTopology& t, const PlannedLevel& pl) {
  const auto& stages = pl.level.stages;
  const Index nV = t.vertex_count, nE = t.edge_count;
  const Index N = nV + nE + t.face_count();
  std::vector<std::vector<TopoIndex>> need(stages.size());
  for (Index p = 0; p < N; ++p)
    if (!pl.tiles.owned[std::size_t(p)]) need.back().push_back(TopoIndex(p));
  std::vector<char> mark;
  for (std::size_t s = stages.size() - 1; s > 0; --s) {
    mark.assign(std::size_t(N), 0);
    const Stage& st = stages[s];
    std::size_t i = 0;
    for (const Index p : need[s]) {
      while (i < pl.listed.size() && pl.listed[i] < p) ++i;
      if (i < pl.listed.size() && pl.listed[i] == p) {
        for (Index q : st.sources(Index(i))) mark[std::size_t(q)] = 1;
        ++i;
        continue;
      }
      const int type = p < nV ? 0 : p < nV + nE ? 1 : 2;
      const RegularRow& rr = pl.regular[std::size_t(type)][s];
      Index src[9];
      regular_sources(t, p, type, rr.used(), src);
      for (int k = 0; k < rr.terms; ++k) mark[std::size_t(src[rr.slot[std::size_t(k)]])] = 1;
    }
    for (Index q = 0; q < N; ++q)
      if (mark[std::size_t(q)]) need[s - 1].push_back(TopoIndex(q));
  }
  return need;
}

// The level's output intervals, one per output edge (a compact level's are all one part),
// moved out of the level.
std::vector<double> output_intervals(PlannedLevel& pl, Index edges) {
  if (!pl.compact) return std::move(pl.level.output_intervals);
  return std::vector<double>(std::size_t(edges), pl.uniform_part);
}

// Applies a planned level to `input` (one point per vertex of t): the tiles' points (a tiled
// compact level) straight to last(row, value), then stage by stage the other rows, the last
// stage's to last, the others to scratch buffers. Tiles and rows are split among `threads`
// threads (each point is written once, so the result does not depend on their number).
template <class P, class Ops = PointOps<P>, class Sink>
void apply_level(const PolyTopology& t, const PlannedLevel& pl, std::span<const P> input,
                 int threads, Sink&& last) {
  const auto& stages = pl.level.stages;
  // A compact level's tables are short: each of its stages has a row per refined point.
  const Index refined = t.vertex_count + t.edge_count + t.face_count();
  auto rows_of = [&](const Stage& st) { return pl.compact ? refined : st.output_size(); };
  Index largest = 0;
  for (const Stage& st : stages) largest = std::max(largest, rows_of(st));
  const bool tiled = !pl.tiles.tiles.empty();
  std::vector<std::vector<TopoIndex>> need;
  if (tiled) {
    tiles::apply<P>(t, pl.tiles, input.data(), threads, last);
    need = untiled_points(t, pl);
  }
  std::unique_ptr<P[]> buffer[2];
  const P* in = input.data();
  for (std::size_t s = 0; s < stages.size(); ++s) {
    const Index rows = tiled ? Index(need[s].size()) : rows_of(stages[s]);
    P* out = nullptr;
    if (s + 1 < stages.size()) {
      auto& b = buffer[s % 2];
      if (!b) b = std::make_unique_for_overwrite<P[]>(std::size_t(largest));
      out = b.get();
    }
    auto to_buffer = [out](Index r, const P& v) { out[r] = v; };
    auto part = [&](Index begin, Index end) {
      auto run = [&](const auto& points) {
        if (out)
          run_stage<P, Ops>(t, pl, s, in, points, to_buffer);
        else
          run_stage<P, Ops>(t, pl, s, in, points, last);
      };
      if (tiled)
        run(std::span<const TopoIndex>(need[s]).subspan(std::size_t(begin), std::size_t(end - begin)));
      else
        run(IndexRange{begin, end});
    };
    parallel_for(threads, rows, part);
    in = out;
  }
}

}  // namespace

QuadLevel plan_quad_level(const PolyTopology& t, const EdgeKnots& knots, int d,
                          const EvRule& rule) {
  if (charted::needed(t, knots)) {
    // A boundary or a zero interval: one stage of whole rows (charted_level.hpp).
    QuadLevel L;
    L.degree = d;
    L.stages.emplace_back();
    charted::Level cl = charted::plan(t, knots, d, rule, L.stages.back());
    L.output = std::move(cl.output);
    L.output_intervals = std::move(cl.output_intervals);
    return L;
  }
  return plan_level_impl(t, knots, d, rule, true).level;
}

namespace {

struct Prepared {
  int degree;
  std::shared_ptr<const EvRule> rule;
  PolyTopology topology;
  EdgeKnots knots;
  bool boundary = false;
  bool default_knots = false;  // no knot data: the intervals are the clamped defaults
  BoundaryRule boundary_rule = BoundaryRule::clamped;
  SharpFeatures sharp;
  // Whether the levels take the crease rules (crease_level.hpp): a boundary under edge-only or
  // edge-and-corner, a sharp edge or vertex, or the smooth rule for triangles.
  bool creased = false;
};

// The rules of a mesh that takes walls (a closed mesh's boundary rule does not matter).
walls::Rules walls_rules(const Prepared& p) {
  return {p.boundary_rule == BoundaryRule::clamped ? BoundaryRule::edge_only : p.boundary_rule,
          p.sharp.crease_method, p.sharp.triangles};
}

// Refuses what the rules for sharp features (walls.hpp) cannot take.
void check_wall_input(const Prepared& p) {
  const std::string what = p.sharp.any_sharp() ? std::string("sharp edges or corners")
                           : p.boundary && p.boundary_rule != BoundaryRule::clamped
                               ? "the " + to_string(p.boundary_rule) + " boundary rule"
                               : std::string("the smooth rule for triangles");
  if (p.sharp.triangles == TriangleRule::smooth && p.degree != 3)
    throw InputError("the smooth rule for triangles (OpenSubdiv's TRI_SUB_SMOOTH) is a degree-3 rule, "
                     "not one of degree " + std::to_string(p.degree) + "; use catmark triangles");
  if (p.degree % 2 == 0)
    throw InputError(what + " at even degree " + std::to_string(p.degree) +
                     ": the rules for boundaries, creases and corners are those of odd degrees "
                     "(docs/quad-meshes.md); use an odd degree" +
                     (p.boundary ? std::string(" (even degrees take closed meshes only)") : ""));
  if (p.boundary && p.boundary_rule == BoundaryRule::clamped)
    throw InputError(what + " on a mesh whose boundary is clamped: the rules for sharp features "
                     "take edge-only or edge-and-corner boundaries (use --boundary edge-only)");
  for (std::size_t e = 0; e < p.knots.interval.size(); ++e)
    if (p.knots.interval[e] == 0)
      throw InputError(what + " on a mesh with zero intervals (multiple knots, edge " + std::to_string(e) +
                       "): the two are not combined (docs/quad-meshes.md); use --boundary clamped "
                       "without sharp features, or intervals above 0");
}

Prepared prepare(const Mesh& mesh, const QuadOptions& opt) {
  Prepared p;
  p.degree = opt.degree != 0 ? opt.degree : stored_degree(mesh).value_or(3);
  p.rule = opt.ev_rule ? opt.ev_rule : default_ev_rule(p.degree);
  p.topology = topology_from_mesh(mesh);
  p.knots = read_edge_knots(mesh, p.topology, opt.ratio);
  p.boundary = charted::has_boundary(p.topology);
  p.sharp = read_sharp_features(mesh);
  p.boundary_rule = boundary_rule_of(mesh, opt.boundary, p.degree);
  p.creased = p.sharp.any_sharp() || (p.boundary && p.boundary_rule != BoundaryRule::clamped) ||
              p.sharp.triangles == TriangleRule::smooth;
  if (p.creased) {
    check_wall_input(p);
    return p;
  }
  if (p.degree % 2 == 1 && p.boundary &&
      !OpenMesh::hasProperty<OpenMesh::EdgeHandle, double>(const_cast<Mesh&>(mesh),
                                                           kQuadIntervalProperty)) {
    // No knot data on a mesh with boundary: clamped ends, as the grid path's defaults.
    p.default_knots = true;
    const std::vector<double> iv = default_edge_intervals(p.topology, p.degree);
    check_default_clamping(p.topology, iv, p.degree);
    for (std::size_t e = 0; e < iv.size(); ++e)
      if (iv[e] == 0) p.knots.interval[e] = p.knots.left[e] = p.knots.right[e] = 0.0;
  }
  return p;
}

// Knots for the next level, on the output `t` of a level whose input was `in` with knots
// `parent`: midpoint (no strips needed) or the options' ratio per strip, each strip in the
// direction of the one it was refined from (`edge_point`: see refined_knots).
EdgeKnots next_knots(const PolyTopology& in, const EdgeKnots& parent,
                     const std::vector<Index>& edge_point, const PolyTopology& t,
                     std::vector<double> intervals, double ratio) {
  if (ratio == 0.5) {
    EdgeKnots k;
    k.left.resize(intervals.size());
    for (std::size_t e = 0; e < intervals.size(); ++e) k.left[e] = 0.5 * intervals[e];
    k.right.resize(intervals.size());
    for (std::size_t e = 0; e < intervals.size(); ++e) k.right[e] = intervals[e] - k.left[e];
    k.interval = std::move(intervals);
    return k;
  }
  return refined_knots(in, parent, edge_point, t, std::move(intervals), ratio);
}

// The point of input edge e of a refinement (refine_topology's numbering), for odd degree;
// none for the even degree's dual.
std::vector<Index> refined_edge_points(const PolyTopology& t, int degree) {
  std::vector<Index> p;
  if (degree % 2 == 0) return p;
  p.resize(std::size_t(t.edge_count));
  for (Index e = 0; e < t.edge_count; ++e) p[std::size_t(e)] = t.vertex_count + e;
  return p;
}

// `levels` levels, each giving a new topology (pr.topology) and knots (pr.knots).
template <class P>
std::vector<P> run_levels(Prepared& pr, std::vector<P> pts, int levels, double ratio,
                          int threads) {
  for (int l = 0; l < levels; ++l) {
    PlannedLevel planned = plan_level_impl(pr.topology, pr.knots, pr.degree, *pr.rule, true, true);
    std::vector<P> next(std::size_t(planned.level.output.vertex_count));
    apply_level<P>(pr.topology, planned, std::span<const P>(pts), threads,
                   [&next](Index r, const P& v) { next[std::size_t(r)] = v; });
    pts = std::move(next);
    const PolyTopology& out = planned.level.output;
    EdgeKnots knots = next_knots(pr.topology, pr.knots, refined_edge_points(pr.topology, pr.degree), out,
                                 output_intervals(planned, out.edge_count), ratio);
    pr.knots = std::move(knots);
    pr.topology = std::move(planned.level.output);
  }
  return pts;
}

Mesh topology_connectivity(const PolyTopology& t, int threads);

// `levels` (at least 1) charted levels (a boundary or zero intervals), each planned from the
// last one's output topology and intervals; the last written to a mesh.
template <class P>
Mesh subdivide_charted(Prepared& pr, std::vector<P> pts, const QuadOptions& opt) {
  for (int l = 0;; ++l) {
    // Each row applied as it is planned, summed in extended precision: a row here is a whole
    // level (up to (d + 2)^2 terms). Rows come from several threads, each written once.
    struct Apply : charted::RowSink {
      const std::vector<P>& in;
      std::vector<P> out;
      explicit Apply(const std::vector<P>& input) : in(input) {}
      void begin(Index n) override {
        out.reserve(std::size_t(n));
        advise_huge_pages(out.data(), std::size_t(n) * sizeof(P));
        out.resize(std::size_t(n));
      }
      void row(Index r, std::span<const std::pair<Index, double>> terms) override {
        constexpr std::size_t D = std::tuple_size_v<P>;
        std::array<long double, D> acc{};
        for (const auto& [src, w] : terms)
          for (std::size_t c = 0; c < D; ++c)
            acc[c] += static_cast<long double>(w) * in[std::size_t(src)][c];
        for (std::size_t c = 0; c < D; ++c) out[std::size_t(r)][c] = double(acc[c]);
      }
    } apply(pts);
    charted::Level cl;
    try {
      cl = charted::plan(pr.topology, pr.knots, pr.degree, *pr.rule, apply, opt.threads);
    } catch (const charted::ClampedStripError& e) {
      if (l == 0 && pr.default_knots)  // said about the mesh, not about intervals it did not give
        throw MeshElementError(e.element, e.index,
                               std::string("the mesh has no knot data, and the clamped ends that "
                                           "--boundary clamped gives it do not fit: ") +
                                   e.what() + "; the default boundary rule, edge-only, takes the mesh");
      if (l == 0) throw;
      throw InputError("level " + std::to_string(l + 1) + ", on the input refined " + std::to_string(l) +
                       (l == 1 ? " time: " : " times: ") + e.what());
    } catch (const MeshElementError& e) {
      if (l == 0) throw;
      // Elements of a refined mesh: no line of the input names them.
      throw InputError("level " + std::to_string(l + 1) + ", on the input refined " + std::to_string(l) +
                       (l == 1 ? " time: " : " times: ") + e.what());
    }
    pts = std::move(apply.out);
    if (l + 1 >= opt.levels) {
      Mesh res = topology_connectivity(cl.output, opt.threads);
      static_assert(sizeof(Mesh::Point) == 3 * sizeof(double));
      double* xyz = res.property(res.points_pph()).data_vector().data()->data();
      std::vector<double> weights;
      for (std::size_t v = 0; v < pts.size(); ++v) {
        if constexpr (std::tuple_size_v<P> == 3) {
          for (std::size_t k = 0; k < 3; ++k) xyz[3 * v + k] = pts[v][k];
        } else {
          for (std::size_t k = 0; k < 3; ++k) xyz[3 * v + k] = pts[v][k] / pts[v][3];
          weights.push_back(pts[v][3]);
        }
      }
      pts = {};
      set_edge_intervals(res, cl.output_intervals);  // mesh_of keeps the edge numbering
      if (opt.ratio != 0.5)  // the direction of every strip, for the next level
        set_strip_directions(res, cl.output,
                             next_knots(pr.topology, pr.knots, cl.edge_point, cl.output,
                                        cl.output_intervals, opt.ratio),
                             opt.ratio);
      set_degree(res, pr.degree);
      if (!weights.empty()) set_weights(res, weights);
      return res;
    }
    pr.knots = next_knots(pr.topology, pr.knots, cl.edge_point, cl.output,
                          std::move(cl.output_intervals), opt.ratio);
    pr.topology = std::move(cl.output);
  }
}

}  // namespace

QuadLevel plan_quad_level(const Mesh& mesh, const QuadOptions& opt) {
  Prepared p = prepare(mesh, opt);
  if (p.creased) {  // the walled level, its stages as full tables
    const walls::LevelWalls w = walls::classify(p.topology, p.sharp.edge, p.sharp.vertex, walls_rules(p));
    return plan_level_impl(p.topology, p.knots, p.degree, *p.rule, true, false, &w).level;
  }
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

namespace {

// An OpenMesh mesh on `t` (closed or with boundary), its points to be written: vertex v =
// vertex v, face f = face f listed from its first corner, edge e = edge e with its canonical
// halfedge as halfedge 0, so topology_from_mesh gives `t` back. Written by `threads` threads
// (the same mesh for any number).
Mesh topology_connectivity(const PolyTopology& t, int threads) {
  const Index nV = t.vertex_count, nE = t.edge_count, nF = t.face_count(), nH = t.halfedge_count();
  if (2 * nE + nV + nF > Index(std::numeric_limits<int>::max()))
    throw InputError("the refined mesh (" + std::to_string(nF) + " faces) is too large for OpenMesh's 32-bit handles");
  using HH = Mesh::HalfedgeHandle;
  using VH = Mesh::VertexHandle;
  Mesh m;
  size_fresh_mesh(m, std::size_t(nV), std::size_t(nE), std::size_t(nF));
  // OpenMesh halfedge of each halfedge: 2 e for edge e's canonical halfedge, 2 e + 1 for the
  // other (a boundary halfedge when the edge has one face).
  auto om = [&](Index h) {
    const Index e = t.edge[h];
    return HH(int(2 * e + (t.edge_halfedge[e] == h ? 0 : 1)));
  };
  const int parts = nH < 65536 ? 1 : std::max(1, threads);
  for_parts(parts, nE, [&](int, Index begin, Index end) {
    for (Index e = begin; e < end; ++e) {
      const Index c = t.edge_halfedge[e];
      m.set_vertex_handle(HH(int(2 * e)), VH(int(t.to(c))));
      m.set_vertex_handle(HH(int(2 * e + 1)), VH(int(t.from[c])));
    }
  });
  for_parts(parts, nF, [&](int, Index begin, Index end) {
    for (Index f = begin; f < end; ++f) {
      const auto fh = Mesh::FaceHandle(int(f));
      const Index h0 = t.first_halfedge(f), n = t.face_size(f);
      for (Index k = 0; k < n; ++k) {
        const Index h = h0 + k;
        m.set_face_handle(om(h), fh);
        m.set_next_halfedge_handle(om(h), om(t.next(h)));  // sets the prev link too
      }
      // As add_face does: the face's halfedge ends at its first corner, where fv_range starts.
      m.set_halfedge_handle(fh, om(h0 + n - 1));
    }
  });
  // Vertex halfedges; a boundary vertex's is its boundary one (one: the vertices are
  // manifold), as OpenMesh keeps it.
  for_parts(parts, nV, [&](int, Index begin, Index end) {
    for (Index v = begin; v < end; ++v)
      if (t.vertex_halfedge[v] >= 0) m.set_halfedge_handle(VH(int(v)), om(t.vertex_halfedge[v]));
  });
  std::vector<char> gap(static_cast<std::size_t>(nV), 0);
  for (Index e = 0; e < nE; ++e) {
    const Index c = t.edge_halfedge[e];
    if (t.twin[c] >= 0) continue;
    char& g = gap[std::size_t(t.to(c))];
    if (g) throw std::logic_error("topology_connectivity: a vertex with two boundary gaps");
    g = 1;
    m.set_halfedge_handle(VH(int(t.to(c))), HH(int(2 * e + 1)));
  }
  for (Index e = 0; e < nE; ++e) {
    const Index c = t.edge_halfedge[e];
    if (t.twin[c] >= 0) continue;
    // Along the boundary: from to(c) to from(c), then on out of from(c).
    const HH b(int(2 * e + 1));
    m.set_face_handle(b, Mesh::FaceHandle());
    m.set_next_halfedge_handle(b, m.halfedge_handle(VH(int(t.from[c]))));
  }
  return m;
}

// The OpenMesh mesh of refine_topology(t) (closed or with boundary), its points to be written,
// built by formula with `threads` threads; with `intervals` (one per refined edge, moved in), its
// edge interval property too.
Mesh refinement_connectivity(const PolyTopology& t, int threads,
                             std::vector<double>* intervals = nullptr) {
  const Index nV = t.vertex_count, nE = t.edge_count, nF = t.face_count(), nH = t.halfedge_count();
  if (4 * nE + 2 * nH + nV + nE + nF + nH > Index(std::numeric_limits<int>::max()))
    throw InputError("the refined mesh (" + std::to_string(nH) +
                     " faces) is too large for OpenMesh's 32-bit handles");
  using HH = Mesh::HalfedgeHandle;
  using VH = Mesh::VertexHandle;
  Mesh m;
  if (intervals) {
    size_fresh_mesh(m, std::size_t(nV + nE + nF), std::size_t(2 * nE + nH), std::size_t(nH),
                    kQuadIntervalProperty, std::move(*intervals));
    OpenMesh::getProperty<OpenMesh::EdgeHandle, double>(m, kQuadIntervalProperty).set_persistent(true);
  } else {
    size_fresh_mesh(m, std::size_t(nV + nE + nF), std::size_t(2 * nE + nH), std::size_t(nH));
  }
  // Refined quad g (one per input halfedge g, at from[g]) has OpenMesh halfedges, in order:
  // first_half(g) from from[g] to g's edge point, inner(g, 0) on to the face point,
  // inner(prev(g), 1) on to prev(g)'s edge point, second_half(prev(g)) back to from[g]. Input
  // edge e is split into refined edges 2 e (OpenMesh halfedges 4 e, 4 e + 1) and 2 e + 1
  // (4 e + 2, 4 e + 3), 4 e and 4 e + 2 running along its canonical halfedge (side 0, as
  // mesh_from_topology writes it); input halfedge h gives the inner edge 2 nE + h, from its edge
  // point to its face's point on side 0.
  auto first_half = [&](Index h) { return int(4 * t.edge[h] + (t.canonical(h) ? 0 : 3)); };
  auto second_half = [&](Index h) { return int(4 * t.edge[h] + (t.canonical(h) ? 2 : 1)); };
  auto inner = [&](Index h, int side) { return int(2 * (2 * nE + h) + side); };
  auto om = [&](Index h, Index j) {
    switch (j) {
      case 0: return HH(first_half(h));
      case 1: return HH(inner(h, 0));
      case 2: return HH(inner(t.prev(h), 1));
      default: return HH(second_half(t.prev(h)));
    }
  };
  if (!halfedge_links_match_openmesh())
    throw std::logic_error("refinement_connectivity: OpenMesh's halfedge layout is not the expected one");
  // A boundary edge (its canonical halfedge has no twin) keeps 4 e + 1 and 4 e + 3 outside,
  // linked along the boundary: per boundary vertex, the boundary edge whose halfedge starts
  // there and the one whose halfedge ends there.
  std::vector<TopoIndex> starts, ends;
  for (Index e = 0; e < nE; ++e) {
    const Index c = t.edge_halfedge[e];
    if (t.twin[c] >= 0) continue;
    if (starts.empty()) starts.assign(std::size_t(nV), -1), ends.assign(std::size_t(nV), -1);
    starts[std::size_t(t.from[c])] = TopoIndex(e);
    ends[std::size_t(t.to(c))] = TopoIndex(e);
  }
  // Every halfedge is written whole, once, in memory order: each loop below writes the elements
  // of its own edges, halfedges or faces, so the loops split among threads.
  parallel_for(threads, nE, [&](Index begin, Index end) {
    for (Index e = begin; e < end; ++e) {
      const Index c = t.edge_halfedge[e], tw = t.twin[c], nc = t.next(c);
      const int ev = int(nV + e);
      set_halfedge_links(m, HH(int(4 * e)), {int(c), ev, inner(c, 0), second_half(t.prev(c))});
      set_halfedge_links(m, HH(int(4 * e + 2)), {int(nc), int(t.from[nc]), first_half(nc), inner(c, 1)});
      if (tw < 0) {
        // Outside, from the edge's end back to its start: 4 e + 3 to the edge point, 4 e + 1 on.
        const Index a = t.from[c], b = t.to(c);
        set_halfedge_links(m, HH(int(4 * e + 1)), {-1, int(a), int(4 * ends[std::size_t(a)] + 3), int(4 * e + 3)});
        set_halfedge_links(m, HH(int(4 * e + 3)), {-1, ev, int(4 * e + 1), int(4 * starts[std::size_t(b)] + 1)});
        m.set_halfedge_handle(VH(ev), HH(int(4 * e + 1)));  // a boundary vertex's is its boundary one
        continue;
      }
      const Index ntw = t.next(tw);
      set_halfedge_links(m, HH(int(4 * e + 1)), {int(ntw), int(t.from[c]), first_half(ntw), inner(tw, 1)});
      set_halfedge_links(m, HH(int(4 * e + 3)), {int(tw), ev, inner(tw, 0), second_half(t.prev(tw))});
      // The edge point's outgoing halfedge of lowest refined index, as refine_topology picks it.
      const Index lo = std::min({4 * c + 1, 4 * nc + 3, 4 * tw + 1, 4 * ntw + 3});
      m.set_halfedge_handle(VH(ev), om(lo >> 2, lo & 3));
    }
  });
  parallel_for(threads, nH, [&](Index begin, Index end) {
    for (Index h = begin; h < end; ++h) {
      const Index n = t.next(h);
      set_halfedge_links(m, HH(inner(h, 0)), {int(h), int(nV + nE + t.face(h)), inner(t.prev(h), 1), first_half(h)});
      set_halfedge_links(m, HH(inner(h, 1)), {int(n), int(nV + t.edge[h]), second_half(h), inner(n, 0)});
      // The refined quad's halfedge ends at its first corner, as add_face leaves it.
      m.set_halfedge_handle(Mesh::FaceHandle(int(h)), HH(second_half(t.prev(h))));
    }
  });
  // Each input vertex's outgoing halfedge of lowest refined index; each face point's.
  parallel_for(threads, nV, [&](Index begin, Index end) {
    for (Index v = begin; v < end; ++v)
      m.set_halfedge_handle(VH(int(v)), !ends.empty() && ends[std::size_t(v)] >= 0
                                            ? HH(int(4 * ends[std::size_t(v)] + 3))  // its boundary one
                                            : om(t.vertex_halfedge[v], 0));
  });
  parallel_for(threads, nF, [&](Index begin, Index end) {
    for (Index f = begin; f < end; ++f)
      m.set_halfedge_handle(VH(int(nV + nE + f)), om(t.first_halfedge(f), 2));
  });
  return m;
}

// Writes one point per vertex into a mesh made by the builders above.
void write_points(Mesh& m, const std::vector<std::array<double, 3>>& points) {
  static_assert(sizeof(Mesh::Point) == 3 * sizeof(double));
  double* xyz = m.property(m.points_pph()).data_vector().data()->data();
  for (std::size_t v = 0; v < points.size(); ++v)
    for (std::size_t k = 0; k < 3; ++k) xyz[3 * v + k] = points[v][k];
}

}  // namespace

Mesh mesh_from_topology(const PolyTopology& t, const std::vector<std::array<double, 3>>& points) {
  if (Index(points.size()) != t.vertex_count)
    throw std::logic_error("mesh_from_topology: one point per vertex is needed");
  Mesh m = topology_connectivity(t, 1);
  write_points(m, points);
  return m;
}

Mesh mesh_from_refinement(const PolyTopology& t, const std::vector<std::array<double, 3>>& points) {
  if (Index(points.size()) != t.vertex_count + t.edge_count + t.face_count())
    throw std::logic_error("mesh_from_refinement: one point per refined vertex is needed");
  Mesh m = refinement_connectivity(t, 1);
  write_points(m, points);
  return m;
}

namespace {

// Applies a planned level to `pts` straight into the points of `res` (its output mesh, made by
// the builders above); for homogeneous points the weights, one per output vertex (else empty).
template <class P>
std::vector<double> apply_into(Mesh& res, const PolyTopology& t, const PlannedLevel& planned,
                               const std::vector<P>& pts, int threads) {
  static_assert(sizeof(Mesh::Point) == 3 * sizeof(double));
  double* xyz = res.property(res.points_pph()).data_vector().data()->data();
  std::vector<double> weights;
  if constexpr (std::tuple_size_v<P> == 3) {
    apply_level<P>(t, planned, std::span<const P>(pts), threads, [xyz](Index r, const P& v) {
      for (std::size_t k = 0; k < 3; ++k) xyz[3 * r + Index(k)] = v[k];
    });
  } else {
    weights.resize(res.n_vertices());
    apply_level<P>(t, planned, std::span<const P>(pts), threads, [xyz, w = weights.data()](Index r, const P& v) {
      for (std::size_t k = 0; k < 3; ++k) xyz[3 * r + Index(k)] = v[k] / v[3];
      w[r] = v[3];
    });
  }
  return weights;
}

// The last level, written straight into the output mesh: odd degree on the refinement of the
// level's input (built by formula), even degree on the level's output topology; with its knot
// data: intervals only where they say something (a mesh without them means uniform knots),
// its degree and weights.
template <class P>
Mesh last_level(Prepared& pr, const std::vector<P>& pts, const QuadOptions& opt,
                bool input_had_intervals) {
  const bool odd = pr.degree % 2 == 1;
  PlannedLevel planned = plan_level_impl(pr.topology, pr.knots, pr.degree, *pr.rule, !odd, true);
  // The output stores its intervals when they are not all equal, or when the input stored its
  // own; both builders keep the level's edge numbering. The refinement is built with them.
  bool equal = planned.compact;
  if (!equal) {
    const std::vector<double>& iv = planned.level.output_intervals;
    equal = std::all_of(iv.begin(), iv.end(), [&](double h) { return h == iv[0]; });
  }
  const bool store = !equal || input_had_intervals;
  std::vector<double> intervals;
  if (odd && store) {
    const Index edges = 2 * pr.topology.edge_count + pr.topology.halfedge_count();
    if (planned.compact) {
      reserve_huge(intervals, std::size_t(edges));
      intervals.assign(std::size_t(edges), planned.uniform_part);
    } else {
      intervals = output_intervals(planned, edges);
    }
  }
  Mesh res = odd ? refinement_connectivity(pr.topology, opt.threads, store ? &intervals : nullptr)
                 : topology_connectivity(planned.level.output, opt.threads);
  const std::vector<double> weights = apply_into(res, pr.topology, planned, pts, opt.threads);
  if (!odd && store) {
    if (planned.compact)
      set_edge_intervals(res, planned.uniform_part);
    else
      set_edge_intervals(res, output_intervals(planned, Index(res.n_edges())));
  }
  if (odd && opt.ratio != 0.5) {
    // The direction of every strip, for the next level (even degree has only midpoints).
    // (Only the directions are stored: the mesh's own intervals, or 1 where it has none, do.)
    const PolyTopology out = refine_topology(pr.topology);
    set_strip_directions(res, out,
                         next_knots(pr.topology, pr.knots, refined_edge_points(pr.topology, pr.degree),
                                    out, edge_intervals(res), opt.ratio),
                         opt.ratio);
  }
  set_degree(res, pr.degree);
  if (!weights.empty()) set_weights(res, weights);
  return res;
}

// `levels` (at least 1) levels with walls (walls.hpp: boundaries under edge-only or
// edge-and-corner, sharp edges and vertices); the last written to a mesh with
// the sharpness its levels leave and the rules, so that it can be subdivided again.
template <class P>
Mesh subdivide_walled(Prepared& pr, std::vector<P> pts, const QuadOptions& opt,
                      bool input_had_intervals) {
  const walls::Rules rules = walls_rules(pr);
  std::vector<float> edge_sharp = std::move(pr.sharp.edge), vertex_sharp = std::move(pr.sharp.vertex);
  // One level's walls and plan, the sharpness moved on to what its output carries; the last
  // level's output mesh is built by formula from its input's topology, without its own.
  auto plan_next = [&](bool with_output) {
    walls::LevelWalls w = walls::classify(pr.topology, edge_sharp, vertex_sharp, rules);
    PlannedLevel planned = plan_level_impl(pr.topology, pr.knots, pr.degree, *pr.rule, with_output, true, &w);
    edge_sharp = std::move(w.child_edge_sharpness);
    vertex_sharp = std::move(w.child_vertex_sharpness);
    return planned;
  };
  for (int l = 0; l + 1 < opt.levels; ++l) {
    PlannedLevel planned = plan_next(true);
    const PolyTopology& out = planned.level.output;
    std::vector<P> next(static_cast<std::size_t>(out.vertex_count));
    apply_level<P>(pr.topology, planned, std::span<const P>(pts), opt.threads,
                   [&next](Index r, const P& v) { next[std::size_t(r)] = v; });
    pts = std::move(next);
    pr.knots = next_knots(pr.topology, pr.knots, refined_edge_points(pr.topology, pr.degree), out,
                          output_intervals(planned, out.edge_count), opt.ratio);
    pr.topology = std::move(planned.level.output);
  }
  PlannedLevel planned = plan_next(false);
  const Index out_edges = 2 * pr.topology.edge_count + pr.topology.halfedge_count();
  const std::vector<double>& iv = planned.level.output_intervals;  // empty when compact
  const bool equal = std::all_of(iv.begin(), iv.end(), [&](double h) { return h == iv[0]; });
  const bool store = !equal || input_had_intervals;
  std::vector<double> intervals, kept;
  if (store) intervals = output_intervals(planned, out_edges);
  if (store && opt.ratio != 0.5) kept = intervals;
  Mesh res = refinement_connectivity(pr.topology, opt.threads, store ? &intervals : nullptr);
  const std::vector<double> weights = apply_into(res, pr.topology, planned, pts, opt.threads);
  if (opt.ratio != 0.5) {  // the direction of every strip, for the next level
    const PolyTopology out = refine_topology(pr.topology);
    set_strip_directions(res, out,
                         next_knots(pr.topology, pr.knots, refined_edge_points(pr.topology, pr.degree),
                                    out, store ? std::move(kept) : edge_intervals(res), opt.ratio),
                         opt.ratio);
  }
  set_degree(res, pr.degree);
  if (!weights.empty()) set_weights(res, weights);
  SharpFeatures sharp;
  sharp.edge = std::move(edge_sharp);
  sharp.vertex = std::move(vertex_sharp);
  sharp.boundary = pr.boundary_rule;
  sharp.crease_method = rules.crease_method;
  sharp.triangles = rules.triangles;
  write_sharp_features(res, std::move(sharp));
  return res;
}

template <class P>
Mesh subdivide_points(Prepared& pr, std::vector<P> pts, const QuadOptions& opt,
                      bool input_had_intervals) {
  pts = run_levels(pr, std::move(pts), opt.levels - 1, opt.ratio, opt.threads);
  return last_level(pr, pts, opt, input_had_intervals);
}

}  // namespace

Mesh subdivide_quad_mesh(const Mesh& mesh, const QuadOptions& opt) {
  if (opt.levels < 0) throw InputError("levels must not be negative");
  Prepared pr = prepare(mesh, opt);
  const std::vector<double> weights = vertex_weights(mesh);
  for (std::size_t i = 0; i < weights.size(); ++i)
    if (!(weights[i] > 0) || !std::isfinite(weights[i]))
      throw MeshElementError(MeshElementError::Element::vertex, int(i),
                             "vertex " + std::to_string(i) + ": weight " + std::to_string(weights[i]) +
                             " is not a positive finite number");
  if (opt.levels == 0) return mesh;
  const bool had_intervals = OpenMesh::hasProperty<OpenMesh::EdgeHandle, double>(
      const_cast<Mesh&>(mesh), kQuadIntervalProperty);
  // A boundary or a zero interval: charted levels; else the planned stages.
  const bool charted_levels = charted::needed(pr.knots, pr.boundary);
  // Prvalues, so that the result is built in place: OpenMesh's kernels have no move
  // constructor, and a named mesh returned beside another return statement is copied.
  if (weights.empty()) {
    std::vector<std::array<double, 3>> pts;
    reserve_huge(pts, mesh.n_vertices());
    pts.resize(mesh.n_vertices());
    for (auto v : mesh.vertices()) {
      const auto& q = mesh.point(v);
      pts[std::size_t(v.idx())] = {q[0], q[1], q[2]};
    }
    if (pr.creased) return subdivide_walled(pr, std::move(pts), opt, had_intervals);
    if (charted_levels) return subdivide_charted(pr, std::move(pts), opt);
    return subdivide_points(pr, std::move(pts), opt, had_intervals);
  }
  std::vector<std::array<double, 4>> pts;
  reserve_huge(pts, mesh.n_vertices());
  pts.resize(mesh.n_vertices());
  for (auto v : mesh.vertices()) {
    const auto& q = mesh.point(v);
    const double w = weights[std::size_t(v.idx())];
    pts[std::size_t(v.idx())] = {w * q[0], w * q[1], w * q[2], w};
  }
  if (pr.creased) return subdivide_walled(pr, std::move(pts), opt, had_intervals);
  if (charted_levels) return subdivide_charted(pr, std::move(pts), opt);
  return subdivide_points(pr, std::move(pts), opt, had_intervals);
}

}  // namespace nurbsub
