// The crease rules (crease_rules.hpp). The arithmetic on sharpness is single precision and in
// the order OpenSubdiv's Sdc::Crease does it (its values decide levels and blend weights, so a
// different rounding would be a different surface).
#include "nurbsub/quad/crease_rules.hpp"

namespace nurbsub::crease {

VertexRule vertex_rule(float vertex_sharpness, int sharp_edges) {
  if (is_sharp(vertex_sharpness) || sharp_edges > 2) return VertexRule::corner;
  if (sharp_edges == 2) return VertexRule::crease;
  return sharp_edges == 1 ? VertexRule::dart : VertexRule::smooth;
}

VertexRule vertex_rule(float vertex_sharpness, std::span<const float> edge_sharpness) {
  int sharp = 0;
  for (float s : edge_sharpness) sharp += is_sharp(s) ? 1 : 0;
  return vertex_rule(vertex_sharpness, sharp);
}

float decrement(float s) {
  if (is_infinite(s)) return kInfiniteSharpness;
  return s > 1.0f ? s - 1.0f : 0.0f;
}

void child_sharpness_at_vertex(CreaseMethod method, std::span<const float> parent,
                               std::span<float> child) {
  const std::size_t n = parent.size();
  if (method == CreaseMethod::uniform || n < 2) {
    for (std::size_t i = 0; i < n; ++i) child[i] = decrement(parent[i]);
    return;
  }
  // Chaikin: each semi-sharp edge moves a quarter of the way to the mean of the other
  // semi-sharp edges at the vertex before it loses a level.
  float sum = 0.0f;
  int count = 0;
  for (float s : parent)
    if (is_semi_sharp(s)) {
      sum += s;
      ++count;
    }
  for (std::size_t i = 0; i < n; ++i) {
    const float p = parent[i];
    if (count == 0 || !is_semi_sharp(p)) {
      child[i] = count == 0 ? p : is_infinite(p) ? kInfiniteSharpness : 0.0f;
    } else if (count == 1) {
      child[i] = decrement(p);
    } else {
      const float others = (sum - p) / float(count - 1);
      const float c = (0.75f * p + 0.25f * others) - 1.0f;
      child[i] = is_sharp(c) ? c : 0.0f;
    }
  }
}

float transition_weight(CreaseMethod method, float parent_vertex, float child_vertex,
                        std::span<const float> parent, std::span<const float> child) {
  int count = 0;
  float sum = 0.0f;
  if (is_sharp(parent_vertex) && is_smooth(child_vertex)) {
    count = 1;
    sum = parent_vertex;
  }
  for (std::size_t i = 0; i < parent.size(); ++i) {
    // Uniform: an edge turns smooth exactly when it is sharp for at most this level.
    const bool turns = method == CreaseMethod::uniform
                           ? is_sharp(parent[i]) && parent[i] <= 1.0f
                           : is_sharp(parent[i]) && is_smooth(child[i]);
    if (turns) {
      sum += parent[i];
      ++count;
    }
  }
  if (count == 0) return 0.0f;
  const float w = sum / float(count);
  return w > 1.0f ? 1.0f : w;
}

}  // namespace nurbsub::crease
