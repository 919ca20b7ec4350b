#pragma once
// One level of Catmull-Clark with boundaries, creases and corners: the degree-3 rules of
// docs/quad-meshes.md ("Boundaries, creases and corners"), which are OpenSubdiv's (Sdc's
// Catmark scheme with its crease rules). The weights come from topology and sharpness alone
// (crease_rules.hpp); the points are only ever combined by the stages' appliers.
#include <vector>

#include "nurbsub/kernel/stage.hpp"
#include "nurbsub/mesh/sharp_features.hpp"
#include "nurbsub/quad/topology.hpp"

namespace nurbsub::creased {

struct Rules {
  BoundaryRule boundary = BoundaryRule::edge_only;  // edge-only or edge-and-corner
  CreaseMethod crease_method = CreaseMethod::uniform;
  TriangleRule triangles = TriangleRule::catmark;
};

// The sharpness a level gives the elements of its output (refine_topology(t)'s numbering): each
// half of a sharp edge one level less (Chaikin: mixed at its vertex first), inner edges and new
// vertices smooth, each old vertex's own sharpness one level less. Boundary edges and the
// corners edge-and-corner makes are left as they were given (0 unless set), as the rules make
// them sharp again at every level.
struct ChildSharpness {
  std::vector<float> edge, vertex;
};

struct Level {
  // "face points": the input's points, then a point per face (its centroid); "crease rules":
  // from those, the output's points in refine_topology(t)'s order (vertex points, edge points,
  // face points).
  std::vector<Stage> stages;
  ChildSharpness child;
};

// Plans one level on `t` (closed or with boundary, any polygons). `edge` and `vertex`: the
// sharpness per edge and vertex of t as given (empty: all smooth); boundary edges and, with
// edge-and-corner, boundary vertices of two edges are made infinitely sharp here. Throws
// InputError for a boundary under BoundaryRule::clamped (not these rules).
Level plan(const PolyTopology& t, const std::vector<float>& edge, const std::vector<float>& vertex,
           const Rules& rules);

}  // namespace nurbsub::creased
