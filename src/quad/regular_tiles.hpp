#pragma once
// The regular regions of a compact level as tiles on the grid path's stencils (internal).
//
// With uniform knots and odd degree, a refined point whose whole stencil lies in a regular part
// of the mesh (quads only, every vertex of valence 4, no extraordinary vertex within the
// stencil's reach) is exactly uniform tensor-product knot insertion, and no EV rule changes it
// (rules see only rows with an EV among their targets or sources). Such parts are cut into
// square tiles of at most kMaxTileSize quads: each tile's quads with a halo of `reach` vertices
// around them are gathered into a small grid by walking the topology once, refined along one
// direction and then the other with the uniform rows of the kernel's periodic level (the grid
// path's stencils), and the refined points the tile owns are written out. Every refined point is
// owned by one face: a face point by its face, an edge point by the face of the edge's canonical
// halfedge, a vertex point by the face of the vertex's halfedge. The points that no tile owns
// (around EVs and where tiles do not fit) are left to the level's per-point rows.
#include <array>
#include <cstdint>
#include <tuple>
#include <vector>

#include "nurbsub/quad/topology.hpp"
#include "parallel.hpp"

namespace nurbsub::tiles {

inline constexpr int kMaxTileSize = 16;

// One direction's uniform refinement of degree d as rows by offset: the refined point 2 i (the
// old point i) is sum_k even_weight[k] * point(i + even_offset[k]), the refined point 2 i + 1
// (the new knot between i and i + 1) is sum_k odd_weight[k] * point(i + odd_offset[k]).
struct UniformRows {
  std::vector<int> even_offset, odd_offset;
  std::vector<double> even_weight, odd_weight;
  int reach = 0;  // vertices beyond a tile's own that its refined points read
};
// From the kernel's plan of a periodic direction with uniform intervals (odd degree).
UniformRows uniform_rows(int degree);

struct Tile {
  Index size;          // quads along each side, halo excluded
  Index first_vertex;  // in Plan::vertices
  Index first_quad;    // in Plan::quads
};

struct Plan {
  UniformRows rows;
  std::vector<Tile> tiles;
  // Per tile, row by row: the (size + 2 reach + 1)^2 vertices of its gathered grid, and its
  // size^2 quads, as their bottom halfedges (the side from the quad's lower-left corner to its
  // lower-right one).
  std::vector<TopoIndex> vertices;
  std::vector<TopoIndex> quads;
  std::vector<char> owned;  // per refined point: a tile writes it
};

// Tiles for one level of t at odd degree d; an empty plan when it has a face that is not a
// quad. `blocked` (per vertex, optional): vertices no tile's grid may hold (on walls: boundaries
// and sharp lines, whose points take other rows); t must be closed without it.
Plan plan(const PolyTopology& t, int degree, const std::vector<char>* blocked = nullptr);

// dst[q] = sum_k weight[k] * src[q + step * offset[k]] for q in [0, n): one refinement row
// applied to a run of points stored as flat doubles (step: doubles between neighbours).
inline void combine_run(const double* src, Index step, const std::vector<int>& offset,
                        const std::vector<double>& weight, double* dst, Index n) {
  const double* s0 = src + step * offset[0];
  for (Index q = 0; q < n; ++q) dst[q] = weight[0] * s0[q];
  for (std::size_t k = 1; k < offset.size(); ++k) {
    const double* sk = src + step * offset[k];
    const double wk = weight[k];
    for (Index q = 0; q < n; ++q) dst[q] += wk * sk[q];
  }
}

// Writes every point a tile owns: sink(refined index, value), from the input points `in` (one
// per vertex of t; P is std::array<double, D>). Tiles are split among `threads` threads; each
// point is computed the same way whatever their number.
template <class P, class Sink>
void apply(const PolyTopology& t, const Plan& plan, const P* in, int threads, Sink& sink) {
  constexpr Index D = Index(std::tuple_size_v<P>);
  static_assert(sizeof(P) == D * sizeof(double), "points are blocks of doubles");
  const UniformRows& ur = plan.rows;
  const Index r = ur.reach;
  const Index nV = t.vertex_count, F0 = nV + t.edge_count;
  const Index n_tiles = Index(plan.tiles.size());
  auto part = [&](int, Index begin, Index end) {
    const Index wmax = kMaxTileSize + 2 * r + 1, omax = 2 * kMaxTileSize + 1;
    std::vector<P> grid(std::size_t(wmax * wmax)), across(std::size_t(omax * wmax));
    std::vector<P> out(std::size_t(omax * omax));
    auto even = std::vector<P>(std::size_t(wmax)), odd = even;
    auto flat = [](auto& v) { return v.data()->data(); };
    for (Index ti = begin; ti < end; ++ti) {
      const Tile& tile = plan.tiles[std::size_t(ti)];
      const Index k = tile.size, w = k + 2 * r + 1, o = 2 * k + 1;
      const TopoIndex* vtx = plan.vertices.data() + tile.first_vertex;
      for (Index i = 0; i < w * w; ++i) grid[std::size_t(i)] = in[vtx[i]];
      // Along the rows: across(y, X) for every gathered row y and refined column X of the
      // tile (X = 2 i: old point i, X = 2 i + 1: the new one after it).
      for (Index y = 0; y < w; ++y) {
        const double* row = flat(grid) + (y * w + r) * D;
        combine_run(row, D, ur.even_offset, ur.even_weight, flat(even), (k + 1) * D);
        combine_run(row, D, ur.odd_offset, ur.odd_weight, flat(odd), k * D);
        P* dst = across.data() + y * o;
        for (Index i = 0; i < k; ++i) {
          dst[2 * i] = even[std::size_t(i)];
          dst[2 * i + 1] = odd[std::size_t(i)];
        }
        dst[2 * k] = even[std::size_t(k)];
      }
      // Along the columns, whole refined rows at once.
      for (Index Y = 0; Y < o; ++Y) {
        const bool is_odd = Y & 1;
        combine_run(flat(across) + (Y / 2 + r) * o * D, o * D,
                    is_odd ? ur.odd_offset : ur.even_offset, is_odd ? ur.odd_weight : ur.even_weight,
                    flat(out) + Y * o * D, o * D);
      }
      // The owned points: quad (i, j) has its face point at (2 i + 1, 2 j + 1); its side s starts
      // at corner s (lower-left, lower-right, upper-right, upper-left) and has its edge point
      // halfway. Points inside the tile are its own (an inner edge is the bottom or left side of
      // one quad, an inner vertex the lower-left corner of one); on its border the owner is the
      // face of the edge's canonical halfedge or of the vertex's halfedge (see above).
      static constexpr int corner_x[4] = {0, 1, 1, 0}, corner_y[4] = {0, 0, 1, 1};
      static constexpr int mid_x[4] = {1, 2, 1, 0}, mid_y[4] = {0, 1, 2, 1};
      const TopoIndex* quad = plan.quads.data() + tile.first_quad;
      for (Index j = 0; j < k; ++j)
        for (Index i = 0; i < k; ++i) {
          const Index b = quad[j * k + i], base = b & ~Index(3);
          const P* at = out.data() + 2 * j * o + 2 * i;
          sink(F0 + b / 4, at[o + 1]);
          const bool border = i == 0 || j == 0 || i + 1 == k || j + 1 == k;
          for (int s = 0; s < 4; ++s) {
            const Index h = base | ((b + s) & 3);
            const bool inner_side = (s == 0 && j > 0) || (s == 3 && i > 0);
            const bool outer_side = (s == 0 && j == 0) || (s == 1 && i + 1 == k) ||
                                    (s == 2 && j + 1 == k) || (s == 3 && i == 0);
            if (inner_side || outer_side) {
              const Index e = t.edge[std::size_t(h)];
              if (inner_side || t.edge_halfedge[std::size_t(e)] == h)
                sink(nV + e, at[mid_y[s] * o + mid_x[s]]);
            }
            const Index x = i + corner_x[s], y = j + corner_y[s];
            const bool inner_corner = s == 0 && i > 0 && j > 0;
            if (inner_corner || (border && (x == 0 || y == 0 || x == k || y == k))) {
              const Index v = vtx[(y + r) * w + x + r];
              if (inner_corner || t.vertex_halfedge[std::size_t(v)] == h)
                sink(v, at[2 * corner_y[s] * o + 2 * corner_x[s]]);
            }
          }
        }
    }
  };
  for_parts(n_tiles < 64 ? 1 : threads, n_tiles, part);
}

}  // namespace nurbsub::tiles
