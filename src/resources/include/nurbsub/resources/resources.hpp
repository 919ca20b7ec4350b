#pragma once
// What a subdivision job will need, and the path a mesh takes, from the input alone: the
// pipeline's resource check (run before anything is allocated) and its choice of path. Apart
// from the job itself (job.hpp, which validates with CGAL), so that the Python module, which
// links no validation, runs the very same check.
#include <optional>
#include <string>

#include "nurbsub/formats/documents.hpp"
#include "nurbsub/mesh/sharp_features.hpp"

namespace nurbsub {

// The path a mesh takes. grid: it has grid knot data, or it has no knot data, no sharp edges or
// corners (sharp_features.hpp), is a structured grid (recover_grid) and is either closed (a
// torus) or has the boundary rule clamped (boundary_rule_of with `defaults.boundary` and the
// defaults' degree; degrees that differ along u and v mean clamped unless asked otherwise): the
// grid path's tensor products have clamped open sides only. quad: everything else (quad knot
// data, extraordinary vertices, faces that are not quads, an open grid under edge-only or
// edge-and-corner, sharp features), through subdivide_quad_mesh.
enum class MeshPath { grid, quad };
MeshPath mesh_path(const Mesh& mesh, const MeshDefaults& defaults);
// The same for a document, using its grid when it has one (Document::grid) and keeping the grid
// it recovers for a mesh without knot data, so that the job does not recover it again.
MeshPath mesh_path(Document& doc, const MeshDefaults& defaults);

// The boundary rule a mesh without knot data is taken with, for mesh_path: boundary_rule_of at
// the defaults' degree (when the two degrees differ: 0, which means clamped unless requested or
// stored).
BoundaryRule default_boundary_rule(const Mesh& mesh, const MeshDefaults& defaults);

// Refuses, before any work, a mesh the quad-mesh path cannot take for a reason the pipeline
// knows better than the quad layer: under the boundary rule clamped, an extraordinary vertex on
// the boundary (the message names it and, for a mesh without knot data, why it is not a grid
// either), with the document's source and lines. Under edge-only and edge-and-corner the
// level takes boundary extraordinary vertices or names what it refuses.
void check_quad_input(const Document& input, const MeshDefaults& defaults);

// The degree of the quad-mesh path for a mesh: its stored degree, else the defaults' (which
// must be one degree: UsageError otherwise).
int quad_degree(const Mesh& mesh, const MeshDefaults& defaults);

struct ResourceEstimate {
  double points = 0;  // control points of the output
  double bytes = 0;   // memory of the job at its peak, about
};

// What the job will need, from the input's size alone (a mesh for the quad-mesh path at its own
// degree, else the defaults').
ResourceEstimate estimate_resources(const Document& input, int levels,
                                    const MeshDefaults& defaults = MeshDefaults{});

// Throws ResourceError, before anything is allocated, when `levels` levels of the input would
// make more control points than `max_points` (default: what fits in the memory available now);
// the message names the estimate and says how to change the limit. `path`: the mesh's path
// when the caller knows it (else found here); `defaults`: the degree of a mesh without one;
// `limit_name`: what the message tells the user to change.
void check_resources(const Document& input, int levels, std::optional<double> max_points,
                     const MeshDefaults& defaults, std::optional<MeshPath> path = std::nullopt,
                     const std::string& limit_name = "--max-points");

}  // namespace nurbsub
