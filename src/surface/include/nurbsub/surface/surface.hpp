#pragma once
// Tensor-product surfaces: the curve kernel along every row, then every column. Weights are
// computed once per direction (a Stencil) and applied to all rows; along u whole rows are
// combined at once, which streams through memory.
#include <vector>

#include "nurbsub/kernel/curve.hpp"
#include "nurbsub/kernel/stencil.hpp"

namespace nurbsub {

// Control grid: point (i, j) has index i along u and j along v, stored row-major (j fastest).
struct Grid {
  Index nu = 0, nv = 0;
  int dim = 0;
  std::vector<double> coords;  // nu * nv * dim

  Grid() = default;
  Grid(Index u, Index v, int d) : nu(u), nv(v), dim(d), coords(std::size_t(u * v * d), 0.0) {}
  double* point(Index i, Index j) { return coords.data() + (i * nv + j) * dim; }
  const double* point(Index i, Index j) const { return coords.data() + (i * nv + j) * dim; }
};

// A grid stored elsewhere, row-major with `dim` doubles per point (an OpenMesh points array is
// one with dim 3). The views do not own their data.
struct ConstGridView {
  Index nu = 0, nv = 0;
  int dim = 0;
  const double* data = nullptr;
  const double* point(Index i, Index j) const { return data + (i * nv + j) * dim; }
};
struct GridView {
  Index nu = 0, nv = 0;
  int dim = 0;
  double* data = nullptr;
  double* point(Index i, Index j) const { return data + (i * nv + j) * dim; }
};
inline ConstGridView view(const Grid& g) { return {g.nu, g.nv, g.dim, g.coords.data()}; }
inline GridView view(Grid& g) { return {g.nu, g.nv, g.dim, g.coords.data()}; }

struct Surface {
  Direction u, v;
  Grid points;
  std::vector<double> weights;  // empty: polynomial; else nu * nv positive weights, row-major
  bool rational() const { return !weights.empty(); }
};

void validate(const Surface& s, const std::string& what = "surface",
              bool check_multiplicity = true);
// The same checks on a surface whose points are stored elsewhere.
void validate(const Direction& u, const Direction& v, ConstGridView points,
              const std::vector<double>& weights, const std::string& what,
              bool check_multiplicity);

Grid to_homogeneous(const Grid& g, const std::vector<double>& w);
Grid from_homogeneous(const Grid& h, std::vector<double>& w_out);

// One level on a grid with precompiled stencils for both directions: along v within each row,
// then along u combining whole rows. The two passes are fused: each output row is written once,
// from a few intermediate rows kept in a small cache, so no intermediate grid is stored.
// `threads` > 1 shares the output rows among that many threads (at most one per output row),
// started and joined by the call (std::thread, some tens of microseconds: worth it from about a
// megabyte of output); the result is the same, bit for bit, for any number of threads. With 1
// (the default) no thread is started.
Grid apply_tensor(const Stencil& su, const Stencil& sv, const Grid& in, int threads = 1);

// The same into `out`, whose storage is reused when it already has the output's size (no
// allocation, no first touch of new memory); otherwise `out` is reallocated. `out` must not
// be `in`.
void apply_tensor(const Stencil& su, const Stencil& sv, const Grid& in, Grid& out,
                  int threads = 1);

// The same between views: `out` must have the output's shape and must not overlap `in`.
void apply_tensor_into(const Stencil& su, const Stencil& sv, ConstGridView in, GridView out,
                       int threads = 1);

// One level planned in both directions: plan_level, then compile_stencil, for u and for v.
// With threads > 1 the two directions are planned at the same time (v on a second thread):
// planning is a few percent of a level, which would otherwise run on one core while the
// tensor pass uses all of them.
struct TensorLevel {
  LevelPlan u, v;  // the plans; their `output` is the new knot data
  Stencil su, sv;  // their stencils, for apply_tensor
};
TensorLevel plan_tensor_level(const Direction& u, const Direction& v, const LevelOptions& opt = {},
                              int threads = 1);

// `opt.threads` is passed to plan_tensor_level and apply_tensor.
Surface subdivide(const Surface& s, const SubdivideOptions& opt = {});

}  // namespace nurbsub
