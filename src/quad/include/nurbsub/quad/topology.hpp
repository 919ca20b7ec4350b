#pragma once
// Connectivity of a closed polygon mesh as flat arrays, and its strips of quads.
//
// Halfedges are numbered face by face: the halfedges of face f are face_start[f] ..
// face_start[f + 1] - 1 in the face's winding, halfedge h running from corner from[h] to the
// next corner. A mesh made by refine_topology has only quads and no face_start: halfedge
// 4 f + i is corner i of face f. Geometry is never looked at.
#include <cstdint>
#include <vector>

#include "nurbsub/kernel/knots.hpp"

namespace nurbsub {

// The arrays hold 32-bit indices, as OpenMesh's handles do: half the memory and cache traffic
// of Index on the large meshes the level runs on. The accessors return Index.
using TopoIndex = std::int32_t;
inline constexpr Index kMaxTopoIndex = Index(INT32_MAX);

struct PolyTopology {
  Index vertex_count = 0;
  Index edge_count = 0;
  // Empty when every face is a quad and halfedge 4 f + i is corner i of face f.
  std::vector<TopoIndex> face_start;
  std::vector<TopoIndex> from;             // per halfedge: its first vertex (a corner of its face)
  std::vector<TopoIndex> twin;             // per halfedge: the opposite halfedge (-1: boundary)
  std::vector<TopoIndex> edge;             // per halfedge: its edge
  std::vector<TopoIndex> edge_halfedge;    // per edge: its canonical halfedge
  std::vector<TopoIndex> vertex_halfedge;  // per vertex: one outgoing halfedge
  std::vector<int> valence;            // per vertex: number of edges at it

  bool all_quads() const { return face_start.empty(); }
  Index halfedge_count() const { return Index(from.size()); }
  Index face_count() const {
    return all_quads() ? Index(from.size()) / 4 : Index(face_start.size()) - 1;
  }
  Index face_size(Index f) const { return all_quads() ? 4 : face_start[f + 1] - face_start[f]; }
  Index first_halfedge(Index f) const { return all_quads() ? 4 * f : face_start[f]; }
  // Face of a halfedge: kept per halfedge for general meshes (face_of), by formula for quads.
  std::vector<TopoIndex> face_of;
  Index face(Index h) const { return all_quads() ? h / 4 : face_of[h]; }
  Index next(Index h) const {
    if (all_quads()) return (h & ~Index(3)) | ((h + 1) & 3);
    const Index f = face_of[h];
    return h + 1 == face_start[f + 1] ? face_start[f] : h + 1;
  }
  Index prev(Index h) const {
    if (all_quads()) return (h & ~Index(3)) | ((h + 3) & 3);
    const Index f = face_of[h];
    return h == face_start[f] ? face_start[f + 1] - 1 : h - 1;
  }
  Index to(Index h) const { return from[next(h)]; }
  // The next outgoing halfedge around from[h] (against the faces' winding).
  Index rotate(Index h) const { return twin[prev(h)]; }
  bool canonical(Index h) const { return edge_halfedge[edge[h]] == h; }
};

// Strips of quads: edges related by "opposite in a quad" (union-find). Each edge's canonical
// halfedge either runs along its strip's orientation or against it (`flipped`); a strip that
// cannot be oriented consistently (a Moebius band) is marked non-orientable. Edges of
// non-quad faces only join the strips of their quads.
struct Strips {
  Index count = 0;
  std::vector<Index> of_edge;      // strip of each edge, 0 .. count - 1, numbered by first edge
  std::vector<char> flipped;       // per edge: canonical halfedge runs against the strip
  std::vector<char> orientable;    // per strip
  std::vector<Index> first_edge;   // per strip: its edge of lowest index
};
Strips find_strips(const PolyTopology& t);

// One level of linear subdivision: vertex v stays v, edge e gets vertex vertex_count + e, face
// f gets vertex vertex_count + edge_count + f, and halfedge h of the input becomes quad h of
// the output, with corners (from[h], E of h, F of its face, E of prev(h)). Edges: the half of
// edge e at the first vertex of its canonical halfedge is 2 e, the other half 2 e + 1, the
// inner edge from E of h to F is 2 edge_count + h.
PolyTopology refine_topology(const PolyTopology& t);

// The dual of a closed mesh: vertex g is face g, face v lists the faces around vertex v in
// rotation order (the same orientation as the faces), edge e crosses edge e.
PolyTopology dual_topology(const PolyTopology& t);

}  // namespace nurbsub
