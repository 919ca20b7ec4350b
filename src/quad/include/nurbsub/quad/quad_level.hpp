#pragma once
// One level of non-uniform refine-and-smooth on a polygon mesh with extraordinary
// vertices (Cashman, Augsdoerfer, Dodgson, Sabin 2009, as restated in docs/spec/quad-meshes.md
// §2): linear subdivision, then per stage and per refined point a normalised sum of
// per-quad contributions whose weights come from knot windows walked around the mesh. The
// stages are weight tables (Stage) built from topology and knots alone, applied to any point
// type with apply_stages.
#include <Eigen/SparseCore>
#include <memory>
#include <optional>

#include "nurbsub/kernel/stage.hpp"
#include "nurbsub/mesh/mesh_types.hpp"
#include "nurbsub/mesh/sharp_features.hpp"
#include "nurbsub/quad/ev_rule.hpp"
#include "nurbsub/quad/quad_mesh.hpp"
#include "nurbsub/quad/topology.hpp"

namespace nurbsub {

struct QuadOptions {
  int levels = 1;
  int degree = 0;                         // 0: the mesh's "nurbsub:degree", else 3
  std::shared_ptr<const EvRule> ev_rule = nullptr;  // null: default_ev_rule(degree)
  double ratio = 0.5;                     // new knot of strips without a "nurbsub:ratio"
  int threads = 1;                        // the result is the same for any number
  // How the boundary is subdivided; nullopt: boundary_rule_of the mesh (quad_mesh.hpp). With
  // edge-only or edge-and-corner, and on any mesh with sharp edges or vertices
  // (sharp_features.hpp), the odd-degree levels take the rules for sharp features of
  // docs/quad-meshes.md ("Boundaries, creases and corners"), at degree 3 exactly OpenSubdiv's.
  std::optional<BoundaryRule> boundary = std::nullopt;
};

struct QuadLevel {
  int degree = 3;
  PolyTopology output;                  // odd degree: refine_topology(input), all quads;
                                        // even degree: its dual
  std::vector<double> output_intervals;  // per output edge
  // Applied in order to the input's points (one per input vertex) give one point per output
  // vertex: "refine" (reads the input points), "smooth 1" .. "smooth m", and the rule's
  // "final" stage if it has one.
  std::vector<Stage> stages;
};

// Plans one level. Odd degree: the per-face rules with the EV rule's multipliers; the output
// is refine_topology(input). Even degree: uniform knots only, by the dual scheme (linear
// subdivision, then d - 1 centroid averages; docs/spec/quad-meshes.md §4), the output on the
// dual of the refined mesh (n-gon faces around extraordinary vertices); the EV rule is only
// asked to check(). Non-uniform even degree is refused: not published (Section 5). A mesh with
// boundary or a zero interval (odd degree only) gets one stage of whole rows and an output
// whose zero-interval strips are not split (docs/quad-meshes.md, "Meshes with boundary").
// Throws InputError for what cannot be done (named) or what the rule refuses.
QuadLevel plan_quad_level(const PolyTopology& input, const EdgeKnots& knots, int degree,
                          const EvRule& rule);

// The same from a mesh, its knot properties (read_edge_knots, with the options' degree, rule and
// ratio) and its sharp features: a mesh that takes walls (a boundary under edge-only or
// edge-and-corner, sharp edges or vertices) gets the walled level, in full tables, as
// subdivide_quad_mesh computes it.
QuadLevel plan_quad_level(const Mesh& mesh, const QuadOptions& opt = {});

// The whole level as one sparse matrix: output points = M * input points.
Eigen::SparseMatrix<double, Eigen::RowMajor> quad_level_matrix(const QuadLevel& level);

// opt.levels levels; the result carries its intervals ("nurbsub:interval"), its degree,
// its boundary rule and sharp features (each sharpness one level less per level) and, for
// rational input, its weights, so it can be subdivided again (one level at a time gives what
// several at once give). Rational data (a
// "nurbsub:weight" property) are subdivided as (w x, w y, w z, w). Throws InputError naming
// the element for unusable input.
Mesh subdivide_quad_mesh(const Mesh& mesh, const QuadOptions& opt = {});

// A mesh on `t` (closed or with boundary) with the given points: vertex i = point i, face f =
// face f, edge e = edge e (its halfedge 0 the canonical one), each face listed from its first
// corner.
Mesh mesh_from_topology(const PolyTopology& t, const std::vector<std::array<double, 3>>& points);

// The same as mesh_from_topology(refine_topology(t), points) (t closed or with boundary),
// written from `t` by formula without building the refined topology.
Mesh mesh_from_refinement(const PolyTopology& t, const std::vector<std::array<double, 3>>& points);

}  // namespace nurbsub
