#pragma once
// The rules of sharp features at degree 3 as functions of sharpness and counts alone, with
// the semantics of OpenSubdiv's Sdc::Crease (DeRose, Kass, Truong 1998; docs/quad-meshes.md,
// "Boundaries, creases and corners"): no topology type and no points, so a level engine, the
// analysis layer or a rule written outside the library can share them. Sharpness is single
// precision and its arithmetic is done as OpenSubdiv does it, in float, so that the same file
// gives the same levels and fractional weights.
#include <span>

#include "nurbsub/mesh/sharp_features.hpp"

namespace nurbsub::crease {

inline bool is_smooth(float s) { return s <= 0.0f; }
inline bool is_sharp(float s) { return s > 0.0f; }
inline bool is_infinite(float s) { return s >= kInfiniteSharpness; }
inline bool is_semi_sharp(float s) { return s > 0.0f && s < kInfiniteSharpness; }

// The rule of a vertex point: smooth (no sharp edge), dart (one: smooth too), crease (two: the
// curve rule along them), corner (more, or a sharp vertex: the vertex stays).
enum class VertexRule { smooth, dart, crease, corner };
VertexRule vertex_rule(float vertex_sharpness, int sharp_edges);
// The same, counting the sharp edges among `edge_sharpness`.
VertexRule vertex_rule(float vertex_sharpness, std::span<const float> edge_sharpness);

// One level less: s - 1, 0 once that is not positive; infinite stays infinite.
float decrement(float s);

// The sharpness of the child edges at a vertex, one per edge of it (`parent`: its edges'
// sharpness in any order; `child` receives them in the same order). Uniform: decrement. Chaikin:
// a semi-sharp edge is first mixed as 3/4 of itself and 1/4 the mean of the vertex's other
// semi-sharp edges.
void child_sharpness_at_vertex(CreaseMethod method, std::span<const float> parent,
                               std::span<float> child);

// The weight of the parent's (sharper) mask when a vertex point changes rule over the level:
// the mean sharpness of what turns smooth (the vertex itself, and each edge sharp before and
// smooth after), at most 1. `child` is child_sharpness_at_vertex(parent).
float transition_weight(CreaseMethod method, float parent_vertex, float child_vertex,
                        std::span<const float> parent, std::span<const float> child);

}  // namespace nurbsub::crease
