#include "regular_tiles.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "nurbsub/kernel/level.hpp"
#include "nurbsub/kernel/memory.hpp"
#include "grid_steps.hpp"

namespace nurbsub::tiles {

UniformRows uniform_rows(int degree) {
  if (degree < 1 || degree % 2 == 0)
    throw std::logic_error("tiles::uniform_rows: odd degrees only, not " + std::to_string(degree));
  // A periodic direction long enough that the middle rows do not wrap around.
  const Index n = 4 * Index(degree) + 8, i = n / 2;
  const auto rows = combined_terms(plan_level(Direction::uniform(degree, n, true)));
  if (Index(rows.size()) != 2 * n)
    throw std::logic_error("tiles::uniform_rows: a periodic level of " + std::to_string(n) +
                           " points gave " + std::to_string(rows.size()));
  UniformRows ur;
  for (const auto& [src, w] : rows[std::size_t(2 * i)]) {
    ur.even_offset.push_back(int(src - i));
    ur.even_weight.push_back(w);
  }
  for (const auto& [src, w] : rows[std::size_t(2 * i + 1)]) {
    ur.odd_offset.push_back(int(src - i));
    ur.odd_weight.push_back(w);
  }
  // Refined points 2 i read from i + even offsets, 2 i + 1 from i + odd offsets, for i over a
  // tile's vertices (odd ones: all but the last): the halo is the largest step outside.
  for (int o : ur.even_offset) ur.reach = std::max(ur.reach, std::abs(o));
  for (int o : ur.odd_offset) ur.reach = std::max({ur.reach, -o, o - 1});
  // The old point stays at the middle of its row (symmetry), which is what the offsets assume.
  if (ur.even_offset.empty() || ur.even_offset.front() != -ur.even_offset.back() ||
      ur.odd_offset.empty() || ur.odd_offset.front() != 1 - ur.odd_offset.back())
    throw std::logic_error("tiles::uniform_rows: the periodic level's rows are not centred");
  return ur;
}

Plan plan(const PolyTopology& t, int degree, const std::vector<char>* blocked) {
  Plan p;
  if (!t.all_quads() || degree % 2 == 0) return p;
  p.rows = uniform_rows(degree);
  const Index r = p.rows.reach;
  const Index nV = t.vertex_count, nE = t.edge_count, nF = t.face_count();
  // 0: free; 1: in a tile; 2: in no tile (an EV is within reach of any tile holding it).
  std::vector<char> state;
  reserve_huge(state, std::size_t(nF));
  state.assign(std::size_t(nF), 0);
  reserve_huge(p.quads, std::size_t(nF));
  const double spread = double(kMaxTileSize + 2 * r + 1) / kMaxTileSize;
  reserve_huge(p.vertices, std::size_t(1.05 * spread * spread * double(nF)) + 64);
  std::vector<TopoIndex> bottoms, taken;
  // A step between quads that may leave the mesh (-1, only with a boundary), and stays off it.
  auto step = [](Index h, auto f) { return h < 0 ? Index(-1) : Index(f(h)); };
  std::vector<Index> rows;
  // A quad is held as its bottom halfedge; right and up are grid_steps' u and v.
  // Gathers the grid of a tile of k x k quads whose lower-left quad has bottom halfedge b0 (its
  // vertices, halo included, appended to p.vertices; its quads to bottoms) and takes its quads;
  // false, with nothing kept, when a vertex of the grid is not regular or a quad of the tile is
  // taken or met twice (a small closed region can wrap a tile onto itself).
  auto try_tile = [&](Index b0, Index k) {
    const Index w = k + 2 * r + 1;
    const std::size_t first = p.vertices.size();
    p.vertices.resize(first + std::size_t(w * w));
    TopoIndex* vtx = p.vertices.data() + first;
    bottoms.resize(std::size_t(k * k));
    taken.clear();
    auto vertex = [&](Index x, Index y, Index h) {
      if (h < 0) return false;  // off the mesh
      const TopoIndex v = t.from[std::size_t(h)];
      vtx[y * w + x] = v;
      return t.valence[std::size_t(v)] == 4 && !(blocked && (*blocked)[std::size_t(v)]);
    };
    // The first quad of every row of the grid, then the rows side by side, column by column
    // (independent walks, whose loads overlap). Quad (x, y) gives vertex (x, y); the last
    // column also vertex (x + 1, y), the last row vertex (x, y + 1).
    Index corner = b0;
    for (Index s = 0; s < r; ++s)
      corner = step(step(corner, [&](Index h) { return down_u(t, h); }), [&](Index h) { return down_v(t, h); });
    rows.resize(std::size_t(w - 1));
    rows[0] = corner;
    for (Index y = 1; y + 1 < w; ++y)
      rows[std::size_t(y)] = step(rows[std::size_t(y - 1)], [&](Index h) { return up_v(t, h); });
    bool ok = true;
    for (Index x = 0; x + 1 < w && ok; ++x)
      for (Index y = 0; y + 1 < w && ok; ++y) {
        Index& b = rows[std::size_t(y)];
        ok = vertex(x, y, b);
        if (x + 2 == w) ok = ok && vertex(x + 1, y, t.next(b));
        if (y + 2 == w) {
          ok = ok && vertex(x, y + 1, t.prev(b));
          if (x + 2 == w) ok = ok && vertex(x + 1, y + 1, t.next(t.next(b)));
        }
        if (!ok) break;
        if (ok && x >= r && x < r + k && y >= r && y < r + k) {
          char& st = state[std::size_t(b / 4)];
          ok = st == 0;
          if (ok) {
            st = 1;
            taken.push_back(TopoIndex(b));
            bottoms[std::size_t((y - r) * k + x - r)] = TopoIndex(b);
          }
        }
        if (x + 2 < w) b = step(b, [&](Index h) { return up_u(t, h); });
      }
    // In a regular region the walk comes back to b0.
    ok = ok && bottoms.front() == b0;
    if (!ok) {
      p.vertices.resize(first);
      for (TopoIndex b : taken) state[std::size_t(b / 4)] = 0;
      return false;
    }
    p.tiles.push_back({k, Index(first), Index(p.quads.size())});
    p.quads.insert(p.quads.end(), bottoms.begin(), bottoms.end());
    return true;
  };
  // Regular regions are cut along a lattice of kMaxTileSize x kMaxTileSize cells, grown from a
  // free quad in its own frame to the four sides of each cell; a cell that is not a tile whole
  // (an EV within reach, or quads taken where the lattice meets itself out of step) is split in
  // four, down to single quads.
  std::vector<TopoIndex> cells, parts;
  std::vector<Index> sizes;
  for (Index f = 0; f < nF; ++f) {
    if (state[std::size_t(f)] != 0) continue;
    cells.assign(1, TopoIndex(4 * f));
    for (std::size_t c = 0; c < cells.size(); ++c) {
      const Index b0 = cells[c];
      if (state[std::size_t(b0 / 4)] != 0) continue;
      parts.assign(1, TopoIndex(b0));
      sizes.assign(1, kMaxTileSize);
      while (!parts.empty()) {
        const Index b = parts.back(), k = sizes.back();
        parts.pop_back();
        sizes.pop_back();
        if (try_tile(b, k)) continue;
        if (k == 1) {
          if (state[std::size_t(b / 4)] == 0) state[std::size_t(b / 4)] = 2;
          continue;
        }
        const Index h = k / 2;
        Index right = b, up = b;
        for (Index s = 0; s < h; ++s) {
          right = step(right, [&](Index x) { return up_u(t, x); });
          up = step(up, [&](Index x) { return up_v(t, x); });
        }
        Index diagonal = right;
        for (Index s = 0; s < h; ++s) diagonal = step(diagonal, [&](Index x) { return up_v(t, x); });
        for (Index q : {b, right, up, diagonal}) {
          if (q < 0) continue;
          parts.push_back(TopoIndex(q));
          sizes.push_back(h);
        }
      }
      Index right = b0, up = b0, left = b0, down = b0;
      for (Index s = 0; s < kMaxTileSize; ++s) {
        right = step(right, [&](Index x) { return up_u(t, x); });
        up = step(up, [&](Index x) { return up_v(t, x); });
        left = step(left, [&](Index x) { return down_u(t, x); });
        down = step(down, [&](Index x) { return down_v(t, x); });
      }
      for (Index q : {right, up, left, down})
        if (q >= 0 && state[std::size_t(q / 4)] == 0) cells.push_back(TopoIndex(q));
    }
  }
  // In the order of their first quads, so that neighbouring tiles of a mesh numbered with
  // some locality write near each other.
  std::sort(p.tiles.begin(), p.tiles.end(), [&p](const Tile& a, const Tile& b) {
    return p.quads[std::size_t(a.first_quad)] < p.quads[std::size_t(b.first_quad)];
  });
  // Every refined point is owned by one face (see above): the points of tiled faces are the
  // tiles'.
  reserve_huge(p.owned, std::size_t(nV + nE + nF));
  p.owned.assign(std::size_t(nV + nE + nF), 0);
  for (Index v = 0; v < nV; ++v)
    p.owned[std::size_t(v)] = state[std::size_t(t.face(t.vertex_halfedge[std::size_t(v)]))] == 1;
  for (Index e = 0; e < nE; ++e)
    p.owned[std::size_t(nV + e)] = state[std::size_t(t.face(t.edge_halfedge[std::size_t(e)]))] == 1;
  for (Index f = 0; f < nF; ++f) p.owned[std::size_t(nV + nE + f)] = state[std::size_t(f)] == 1;
  return p;
}

}  // namespace nurbsub::tiles
