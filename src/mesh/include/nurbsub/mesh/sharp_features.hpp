#pragma once
// Sharp features of a mesh, with the meaning OpenSubdiv's Sdc gives them (and Blender and USD
// through it): how the boundary is subdivided, per-edge crease sharpness and per-vertex corner
// sharpness, how semi-sharp creases decrease, and the rule for triangles. docs/quad-meshes.md,
// "Boundaries, creases and corners", states the rules; docs/formats-mesh.md where each file
// format keeps them.
//
// OpenMesh properties (all persistent, so .om stores them):
// - EDGE "nurbsub:sharpness" (float): 0 smooth, s > 0 sharp for s levels, kInfiniteSharpness
//   (10) or more infinitely sharp. Absent: every edge smooth.
// - VERTEX "nurbsub:corner" (float): the vertex's own sharpness, with the same scale.
// - MESH "nurbsub:boundary" (int, BoundaryRule), "nurbsub:crease_method" (int, CreaseMethod),
//   "nurbsub:triangles" (int, TriangleRule). Absent: see boundary_rule_of (quad_mesh.hpp).
// Sharpness is single precision, as in OpenSubdiv, USD and Blender, so that a value read from
// a file decides the same levels and fractional weights there and here; the weights computed
// from it are double.
#include <optional>
#include <string>
#include <vector>

#include "nurbsub/mesh/mesh_types.hpp"

namespace nurbsub {

// How the boundary of an open mesh is subdivided.
enum class BoundaryRule {
  clamped = 0,          // B-spline ends: full-multiplicity knots on the boundary strips
  edge_only = 1,        // boundary edges infinitely sharp (OpenSubdiv VTX_BOUNDARY_EDGE_ONLY)
  edge_and_corner = 2,  // and every boundary vertex of two edges a corner (..._EDGE_AND_CORNER)
};
// How a semi-sharp edge's children get their sharpness: s - 1 (OpenSubdiv CREASE_UNIFORM), or
// mixed with the other semi-sharp edges at each end first (CREASE_CHAIKIN).
enum class CreaseMethod { uniform = 0, chaikin = 1 };
// Degree 3: the edge points next to triangles (OpenSubdiv TRI_SUB_CATMARK or TRI_SUB_SMOOTH).
enum class TriangleRule { catmark = 0, smooth = 1 };

inline constexpr float kInfiniteSharpness = 10.0f;

inline constexpr const char* kSharpnessProperty = "nurbsub:sharpness";
inline constexpr const char* kCornerProperty = "nurbsub:corner";
inline constexpr const char* kBoundaryRuleProperty = "nurbsub:boundary";
inline constexpr const char* kCreaseMethodProperty = "nurbsub:crease_method";
inline constexpr const char* kTriangleRuleProperty = "nurbsub:triangles";

// "clamped", "edge-only", "edge-and-corner"; "uniform", "chaikin"; "catmark", "smooth".
std::string to_string(BoundaryRule r);
std::string to_string(CreaseMethod m);
std::string to_string(TriangleRule r);
// The names above; nullopt for anything else.
std::optional<BoundaryRule> boundary_rule_from_string(const std::string& s);
std::optional<CreaseMethod> crease_method_from_string(const std::string& s);
std::optional<TriangleRule> triangle_rule_from_string(const std::string& s);

// What a mesh stores of the above.
struct SharpFeatures {
  std::vector<float> edge;    // per edge (OpenMesh index); empty: all smooth
  std::vector<float> vertex;  // per vertex; empty: all smooth
  std::optional<BoundaryRule> boundary;
  CreaseMethod crease_method = CreaseMethod::uniform;
  TriangleRule triangles = TriangleRule::catmark;
  // Whether some edge or vertex is sharp.
  bool any_sharp() const;
};

// Reads the properties; throws InputError naming the edge (as its two vertices) or vertex
// whose sharpness is negative or NaN, or a stored rule that is out of range.
SharpFeatures read_sharp_features(const Mesh& mesh);
// The boundary rule the mesh stores, if any (InputError when out of range).
std::optional<BoundaryRule> stored_boundary_rule(const Mesh& mesh);
// Writes them, replacing what the mesh had: the per-element properties only when some value
// is not 0, the boundary when set, the other rules when not the default.
void write_sharp_features(Mesh& mesh, SharpFeatures f);
// Removes every property above.
void remove_sharp_features(Mesh& mesh);

}  // namespace nurbsub
