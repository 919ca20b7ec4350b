#pragma once
// Quad meshes with knot data as OpenMesh properties, read into flat topology and per-edge knots.
//
// Properties (all persistent, so OpenMesh's .om format stores them):
// - EDGE "nurbsub:interval" (double): the knot interval of the edge's strip (absent: 1);
// - HALFEDGE "nurbsub:ratio" (double): where the strip's new knot sits, as a fraction of the
//   interval measured from the halfedge's first vertex (absent or NaN: the options' ratio,
//   0.5 by default); the two halfedges of an edge hold r and 1 - r;
// - MESH "nurbsub:degree" (int): the degree (odd for meshes with extraordinary vertices);
// - VERTEX "nurbsub:weight" (double): rational weights (absent: polynomial).
// Every edge of a strip must carry the bit-identical interval.
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "nurbsub/mesh/mesh_types.hpp"
#include "nurbsub/mesh/sharp_features.hpp"
#include "nurbsub/quad/topology.hpp"

namespace nurbsub {

inline constexpr const char* kQuadIntervalProperty = "nurbsub:interval";
inline constexpr const char* kQuadRatioProperty = "nurbsub:ratio";
inline constexpr const char* kQuadDegreeProperty = "nurbsub:degree";
inline constexpr const char* kQuadWeightProperty = "nurbsub:weight";

// The mesh's connectivity with OpenMesh's vertex and edge indices; halfedges face by face,
// each face starting at its first corner as fv_range lists it; each vertex's halfedge is its
// outgoing halfedge of lowest index (so a mesh written by mesh_from_topology reads back as the
// same topology). A boundary halfedge has twin -1. Throws InputError naming the element for an
// empty mesh, an isolated or non-manifold vertex, or a face with fewer than 3 sides.
PolyTopology topology_from_mesh(const Mesh& mesh);

// Knot data per edge: the interval and its split at the new knot. `left[e]` is the part at the
// first vertex of the edge's canonical halfedge, `right[e]` the rest (interval - left, as the
// curve kernel splits), so near(h) and far(h) below give the two parts seen from a halfedge.
struct EdgeKnots {
  std::vector<double> interval, left, right;
  // Per edge: whether its canonical halfedge runs along its strip's direction (the side a
  // ratio is measured from); empty when the knots were split at midpoints without strips.
  std::vector<char> along;
  double near(const PolyTopology& t, Index h) const {
    return t.canonical(h) ? left[t.edge[h]] : right[t.edge[h]];
  }
  double far(const PolyTopology& t, Index h) const {
    return t.canonical(h) ? right[t.edge[h]] : left[t.edge[h]];
  }
};

// Splits strip-constant intervals at a ratio per strip (measured along the strip's
// orientation; `strip_ratio` empty: `ratio` everywhere). A strip that is not orientable only
// takes 0.5. Throws InputError naming the strip's first edge otherwise.
EdgeKnots split_intervals(const PolyTopology& t, const Strips& s, std::vector<double> interval,
                          double ratio, const std::vector<double>& strip_ratio = {});

// The knots of a level's output `out` for the next level: `intervals` (per output edge) split
// at `ratio`, every strip of the output in the direction of the strip of the input `t` it was
// refined from (`parent`'s `along`): a piece of input edge e, between one of its vertices
// (output vertices below t.vertex_count are the input's) and its point `edge_point[e]` (-1:
// not split), runs along its strip as e does. Strips without such a piece (never split), and
// all of them when `parent` has no direction or `edge_point` is empty, take find_strips'.
EdgeKnots refined_knots(const PolyTopology& t, const EdgeKnots& parent,
                        const std::vector<Index>& edge_point, const PolyTopology& out,
                        std::vector<double> intervals, double ratio);

// Stores `knots`' direction on `mesh`, whose edges are those of `t` (same numbering): ratio r
// on each halfedge that runs along its strip, 1 - r on the other, so that reading the mesh
// back (read_edge_knots) splits every strip from the same side.
void set_strip_directions(Mesh& mesh, const PolyTopology& t, const EdgeKnots& knots, double r);

// Reads and checks the mesh's knot data: intervals finite, positive and equal along every
// strip (the error names the face and both edges), ratios inside (0, 1), consistent along each
// strip and 0.5 on a non-orientable one. A face that is not a quad needs all its edges to have
// one interval and the midpoint. Zero intervals (multiple knots) are accepted here; the level
// refuses them within reach of an extraordinary vertex (docs/quad-meshes.md). The
// strips are found only when ratios are stored or `default_ratio` is not the midpoint.
EdgeKnots read_edge_knots(const Mesh& mesh, const PolyTopology& t, double default_ratio = 0.5);

// The intervals a mesh without knot data has: 1 on every edge, except, on a mesh with boundary
// and odd degree d, the (d - 1) / 2 strips running along each boundary, which get 0 (clamped
// ends, as the grid path's defaults; docs/quad-meshes.md).
std::vector<double> default_edge_intervals(const PolyTopology& t, int degree);

// Refuses, for what the mesh is, a mesh with boundary whose default intervals (`iv`, as
// default_edge_intervals gives them) the odd-degree path cannot take: a face that is not a quad
// within the (d - 1) / 2 strips along the boundary (MeshElementError naming it), or a stretch
// of fewer than d quads from the boundary straight across to the boundary again (naming the
// vertex where it starts), which clamped ends leave without a knot span.
void check_default_clamping(const PolyTopology& t, const std::vector<double>& iv, int degree);

// The boundary rule of a job on `mesh` at `degree`: `requested` when given; else the one the
// mesh stores ("nurbsub:boundary"); else clamped for a mesh with knot data (files written
// before boundary rules existed meant it) or an even degree (whose dual scheme takes closed
// meshes only); else edge-only, the convention of OpenSubdiv, Blender and MeshLab.
BoundaryRule boundary_rule_of(const Mesh& mesh, std::optional<BoundaryRule> requested, int degree);

// The degree stored on the mesh, if any.
std::optional<int> stored_degree(const Mesh& mesh);

// Setters for the formats layer and for tests. Intervals: one per edge (OpenMesh index).
// Strip intervals: every edge of the strip through `edge` gets `h`.
void set_edge_intervals(Mesh& mesh, const std::vector<double>& per_edge);
// The same interval on every edge.
void set_edge_intervals(Mesh& mesh, double h);
void set_strip_interval(Mesh& mesh, Mesh::EdgeHandle edge, double h);
// Sets the ratio r on the halfedge (from its first vertex) and 1 - r on its opposite, for every
// edge of its strip, following the strip's orientation.
void set_strip_ratio(Mesh& mesh, Mesh::HalfedgeHandle halfedge, double r);
void set_degree(Mesh& mesh, int degree);
void set_weights(Mesh& mesh, const std::vector<double>& per_vertex);
// Per-edge intervals as stored (1 where absent), per-halfedge ratios (NaN where unset, empty
// when the mesh has no ratio property),
// weights (empty where absent).
std::vector<double> edge_intervals(const Mesh& mesh);
std::vector<double> halfedge_ratios(const Mesh& mesh);
std::vector<double> vertex_weights(const Mesh& mesh);
// Removes the quad knot properties (interval, ratio, degree, weight).
void remove_quad_knot_data(Mesh& mesh);

// Builds a mesh from plain polygons (vertex indices, 0-based), checking what OpenMesh's
// add_face would silently drop or reject: a coordinate that is not finite, an index out of
// range, a repeated corner, a face given twice (the same vertices, either way round), an edge
// used by more than two faces (non-manifold edge), two faces running the same way along an
// edge (named, with a note when the surface is not orientable at all), a vertex whose faces
// form more than one fan (non-manifold vertex). Throws InputError naming the face, edge
// (as its two vertex indices) or vertex.
Mesh mesh_from_polygons(const std::vector<std::array<double, 3>>& points,
                        const std::vector<std::vector<int>>& faces);

}  // namespace nurbsub
