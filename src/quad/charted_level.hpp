#pragma once
// One level on a quad mesh with boundary, or with zero intervals (multiple knots): the
// "charted" level of docs/quad-meshes.md. Every refined point whose surroundings are a regular
// grid patch (clipped by the boundary) gets the tensor product of the curve kernel's rows on
// the patch's local knot vectors (clamped on the boundary side, zero intervals not split, as
// the grid path computes them); the points near an extraordinary vertex or a face that is not
// a quad get the per-face rows of the closed planner (point_rules.hpp), which must not reach
// the boundary or a zero interval (else the level is refused, naming the vertex or face).
#include <map>
#include <utility>
#include <vector>

#include "nurbsub/kernel/stage.hpp"
#include "nurbsub/quad/ev_rule.hpp"
#include "nurbsub/quad/quad_mesh.hpp"
#include "nurbsub/quad/topology.hpp"

namespace nurbsub::charted {

bool has_boundary(const PolyTopology& t);

// Asks the rule to check() every valence other than 4 among the vertices (those marked in
// `skip` left out: boundary vertices are regular with 3 or 2 edges) and every face size.
void check_rule(const PolyTopology& t, int degree, const EvRule& rule,
                const std::vector<char>* skip = nullptr);

// Whether a level takes this path: the mesh has a boundary or some interval is zero.
bool needed(const PolyTopology& t, const EdgeKnots& knots);

// Default intervals of a mesh with boundary and no knot data: 1 everywhere except the
// (d - 1) / 2 strips running along each boundary, which get 0 (clamped ends, as the grid
// path's defaults).
std::vector<double> clamped_intervals(const PolyTopology& t, int degree);

struct Level {
  // One stage: the level's whole rows, from the input's vertices to the output's.
  Stage stage;
  // The output polygons (quads) over output vertices 0 .. stage.output_size() - 1: the input's
  // vertices first (same indices), then a point per edge of nonzero interval, then a point per
  // face split both ways.
  std::vector<std::vector<int>> faces;
  // Interval of each output edge, by its two vertices (smaller first).
  std::map<std::pair<int, int>, double> interval;
};

// Plans one level. Throws InputError for even degree with boundary, a boundary vertex of
// valence above 3, an extraordinary vertex or non-quad face closer to the boundary (or to a
// zero interval) than the degree's stencils reach, and what the rule refuses.
Level plan(const PolyTopology& t, const EdgeKnots& knots, int degree, const EvRule& rule);

// The output intervals in the edge order of `out` (the topology of the output polygons).
std::vector<double> output_intervals(const Level& level, const PolyTopology& out);

}  // namespace nurbsub::charted
