#pragma once
// Curves: control points with knot data, optional rational weights, subdivided level by level
// by running the planned stages (the paper's algorithm, stage by stage, in the chosen variant).
#include <vector>

#include "nurbsub/kernel/level.hpp"

namespace nurbsub {

// Points as contiguous blocks of `dim` doubles.
struct PointArray {
  Index count = 0;
  int dim = 0;
  std::vector<double> coords;  // count * dim

  PointArray() = default;
  PointArray(Index n, int d) : count(n), dim(d), coords(std::size_t(n * d), 0.0) {}
  double* point(Index i) { return coords.data() + i * dim; }
  const double* point(Index i) const { return coords.data() + i * dim; }
};

struct Curve {
  Direction knots;
  PointArray points;
  std::vector<double> weights;  // empty: polynomial; else one positive weight per point
  bool rational() const { return !weights.empty(); }
};

struct SubdivideOptions {
  int levels = 1;
  LevelOptions level;
  // Surfaces: threads for planning (both directions at once) and for the tensor pass; the
  // result is the same, bit for bit. Curves: ignored. 1 starts no thread.
  int threads = 1;
};

// Throws InputError naming `what` and the element if the curve is inconsistent.
void validate(const Curve& c, const std::string& what = "curve", bool check_multiplicity = true);

// Rational data in homogeneous form (w x, w y, ..., w) and back.
// On raw blocks: `count` points of `dim` coordinates to `count` points of `dim + 1`, and back
// (`dim` is then the Euclidean dimension); shared by curves and surface grids.
void to_homogeneous(const double* in, Index count, int dim, const double* w, double* out);
void from_homogeneous(const double* in, Index count, int dim, double* out, double* w_out);
PointArray to_homogeneous(const PointArray& p, const std::vector<double>& w);
PointArray from_homogeneous(const PointArray& h, std::vector<double>& w_out);

// Applies a plan's stages to points, stage by stage.
PointArray apply_plan(const LevelPlan& plan, const PointArray& in);

Curve subdivide(const Curve& c, const SubdivideOptions& opt = {});

}  // namespace nurbsub
