#pragma once
// Sharp lines of one level ("walls": boundary edges and sharp edges) and the rows of the refined
// points on them, for the per-face planner (quad_level.cpp; docs/quad-meshes.md, "Boundaries,
// creases and corners"). In each smoothing stage a point on a wall is smoothed along the wall
// only, by the curve rule of its line (a crease vertex along its two sharp edges, the point of a
// sharp edge along that edge), a corner keeps its place, and every other point takes its
// per-face rule, its knot windows mirrored where they cross a wall. Semi-sharp features that
// end within the level blend the sharp rows with the smooth ones by OpenSubdiv's fractional
// weights. At degree 3 this is exactly Catmull-Clark with DeRose, Kass and Truong's crease rules
// (OpenSubdiv's); at odd degree d the boundary and crease curves are the degree-d B-spline
// curves of their polygons. Everything is a formula of topology and sharpness: no points.
#include <array>
#include <vector>

#include "nurbsub/quad/crease_rules.hpp"
#include "nurbsub/quad/ev_rule.hpp"
#include "nurbsub/quad/quad_mesh.hpp"
#include "nurbsub/quad/topology.hpp"
#include "point_rules.hpp"

namespace nurbsub::walls {

struct Rules {
  BoundaryRule boundary = BoundaryRule::edge_only;  // edge-only or edge-and-corner
  CreaseMethod crease_method = CreaseMethod::uniform;
  TriangleRule triangles = TriangleRule::catmark;
};

// What one vertex point does in the smoothing stages: its rule and, for a crease, the two
// edges it follows (input edge indices).
struct VertexPlan {
  crease::VertexRule rule = crease::VertexRule::smooth;
  std::array<Index, 2> along{-1, -1};
};

// A vertex with a sharp edge or a sharpness of its own: its rule, the rule it blends with when a
// feature ends within the level (`child`, the same as `parent` otherwise) and the parent's
// weight in that blend.
struct FeatureVertex {
  VertexPlan parent, child;
  float weight = 1.0f;
};

struct LevelWalls {
  Rules rules;
  // Per input edge: whether it is a wall in this level (a boundary edge, or sharpness > 0), and
  // the weight of its sharp row for its edge point: 1 sharp, 0 smooth, else the blend (the
  // edge's sharpness, as OpenSubdiv blends an edge that turns smooth within the level).
  std::vector<char> edge_wall;
  std::vector<float> edge_weight;
  // Per input edge: whether knot windows are mirrored there (a wall of weight 1; the boundary).
  std::vector<char> edge_mirror;
  // Per input vertex: its entry in `features`, or -1 for a smooth vertex (no sharp edge, no
  // sharpness).
  std::vector<TopoIndex> feature_of;
  std::vector<FeatureVertex> features;
  // Per refined point (refine_topology's numbering): whether it takes wall rows alone (a point
  // of a wall edge, a crease or corner vertex that does not blend with its smooth rule), so a
  // source that takes no EV multiplier and a vertex the EV rule is not asked about.
  std::vector<char> on_wall;
  // The sharpness the level's output carries (refine_topology's numbering): each half of a
  // sharp edge one level less (Chaikin: mixed at its vertex first), inner edges and new
  // vertices smooth, each old vertex's own sharpness one level less; the halves of boundary
  // edges 0 (the rule makes them sharp again at every level, whatever they were given), and the
  // corners edge-and-corner makes keep the sharpness they were given. Empty when all of it is 0.
  std::vector<float> child_edge_sharpness, child_vertex_sharpness;

  const VertexPlan& parent(Index v) const {
    static const VertexPlan smooth;
    const TopoIndex k = feature_of[std::size_t(v)];
    return k < 0 ? smooth : features[std::size_t(k)].parent;
  }
};

// The walls of a level on `t` from the sharpness as given (`edge`, `vertex`: per input edge and
// vertex, empty: all smooth): boundary edges and, with edge-and-corner, boundary vertices of two
// edges are made infinitely sharp here. Throws InputError for a boundary under clamped.
LevelWalls classify(const PolyTopology& t, const std::vector<float>& edge,
                    const std::vector<float>& vertex, const Rules& rules);

// Whether refined point p takes wall rows (wall_rows) rather than the per-face rule alone.
bool takes_wall_rows(const PolyTopology& t, const LevelWalls& w, Index p);

// The rows of refined point p at stages 0 .. m (and a copy for the rule's final stage, if it
// has one), for a point for which takes_wall_rows holds; `nb` is its neighbourhood when it is
// interior (a blend with its per-face rows needs it).
void wall_rows(const PolyTopology& t, const per_face::RefinedIntervals<double>& ri,
               const EdgeKnots& knots, const LevelWalls& w, const EvRule& rule, Index p,
               per_face::Neighbourhood& nb, per_face::PointScratch<double>& sc,
               std::vector<Row>& rows);

// Degree 3, TriangleRule::smooth: replaces the smoothing row of the point of an interior edge
// that is not a wall and has a triangle on a side by OpenSubdiv's TRI_SUB_SMOOTH mask; returns
// whether it did.
bool smooth_triangle_row(const PolyTopology& t, const LevelWalls& w, Index p, Row& row);

}  // namespace nurbsub::walls
