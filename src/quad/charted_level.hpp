#pragma once
// One level on a quad mesh with boundary, or with zero intervals (multiple knots): the
// "charted" level of docs/quad-meshes.md. Every refined point whose surroundings are a regular
// grid patch (clipped by the boundary) gets the tensor product of the curve kernel's rows on
// the patch's local knot vectors (clamped on the boundary side, zero intervals not split, as
// the grid path computes them); the points near an extraordinary vertex or a face that is not
// a quad get the per-face rows of the closed planner (point_rules.hpp), which must not reach
// the boundary or a zero interval (else the level is refused, naming the vertex or face).
#include <algorithm>
#include <array>
#include <span>
#include <utility>
#include <vector>

#include "nurbsub/kernel/stage.hpp"
#include "nurbsub/mesh/grid_mesh.hpp"
#include "nurbsub/mesh/mesh_types.hpp"
#include "nurbsub/quad/ev_rule.hpp"
#include "nurbsub/quad/quad_mesh.hpp"
#include "nurbsub/quad/topology.hpp"

namespace nurbsub::charted {

bool has_boundary(const PolyTopology& t);

// A strip along a clamped boundary whose interval is not 0 (the level's refusal, named by its
// first vertex): a mesh without knot data gets it when its default ends do not fit it.
struct ClampedStripError : MeshElementError {
  using MeshElementError::MeshElementError;
};

// Asks the rule to check() every valence other than 4 among the vertices (those marked in
// `skip` left out: boundary vertices are regular with 3 or 2 edges) and every face size.
void check_rule(const PolyTopology& t, int degree, const EvRule& rule,
                const std::vector<char>* skip = nullptr);

// Whether a level takes this path: the mesh has a boundary or some interval is zero.
bool needed(const PolyTopology& t, const EdgeKnots& knots);
bool needed(const EdgeKnots& knots, bool boundary);  // has_boundary(t) known

// Default intervals of a mesh with boundary and no knot data: 1 everywhere except the
// (d - 1) / 2 strips running along each boundary, which get 0 (clamped ends, as the grid
// path's defaults).
std::vector<double> clamped_intervals(const PolyTopology& t, int degree);

struct Level {
  // The output (quads) over output vertices 0 .. n - 1: the input's vertices first (same
  // indices), then a point per edge of nonzero interval, then a point per face split both ways.
  // Numbered as topology_from_mesh numbers the mesh that adding its faces one by one with
  // add_face makes (edges in order of first use, each face from its first corner).
  PolyTopology output;
  std::vector<double> output_intervals;  // per output edge
  std::vector<Index> edge_point;         // per input edge: its output vertex, -1 if not split
};

// Receives a level's rows, from the input's vertices to the output's: begin(n) first, then
// row(r, terms) once for each output vertex r (its terms by source, none of weight 0), in no
// particular order, from several threads at a time (for distinct rows) when the level is
// planned with more than one.
class RowSink {
 public:
  virtual ~RowSink() = default;
  virtual void begin(Index rows) = 0;
  virtual void row(Index r, std::span<const std::pair<Index, double>> terms) = 0;
};

// Plans one level, its rows handed to `rows`. Throws InputError (MeshElementError naming an
// input vertex or face, where one is at fault) for even degree with boundary, a boundary vertex
// of valence above 3, an extraordinary vertex or non-quad face closer to the boundary (or to a
// zero interval) than the degree's stencils reach, and what the rule refuses. The rows of the
// regular patches are split among `threads` threads (the rule is only called from the calling
// thread); each row is the same for any number of them.
Level plan(const PolyTopology& t, const EdgeKnots& knots, int degree, const EvRule& rule, RowSink& rows,
           int threads = 1);

// The same with the rows as one stage, "charted", in order.
Level plan(const PolyTopology& t, const EdgeKnots& knots, int degree, const EvRule& rule, Stage& stage);


}  // namespace nurbsub::charted
