#pragma once
// A level's stages composed into one fixed-width table: output point i = sum_k weight[i][k] *
// input[source[i][k]]. This is the fast path used for surfaces: it is computed once per direction
// and applied to every row (or, along the other direction, to whole rows at once).
#include <vector>

#include "nurbsub/kernel/level.hpp"

namespace nurbsub {

struct Stencil {
  Index input_size = 0;
  Index output_size = 0;
  Index width = 0;              // terms per row (rows padded with zero weights)
  std::vector<Index> source;    // output_size * width
  std::vector<double> weight;   // output_size * width

  // Banded form of the same rows, filled by compile_stencil (optional: a Stencil built by hand
  // without it is applied through source/weight). Rows band_begin .. band_end-1 read contiguous
  // input points: row i uses points band_first[i] .. band_first[i] + band_width - 1 with weights
  // band_weight[i * band_width + k] (zeros where the row has no term). Rows outside the range
  // (the seam of a periodic direction, whose sources wrap around) use source/weight.
  Index band_width = 0;
  Index band_begin = 0, band_end = 0;
  std::vector<Index> band_first;    // output_size (meaningful inside the band range)
  std::vector<double> band_weight;  // output_size * band_width
  bool banded() const {
    return band_end > band_begin && Index(band_first.size()) == output_size &&
           Index(band_weight.size()) == output_size * band_width;
  }
};

Stencil compile_stencil(const LevelPlan& plan);

// Fills the banded form of a stencil from source/weight (compile_stencil does this).
void compute_band(Stencil& st);

// Points are blocks of `dim` doubles; point p of the input starts at in + p * in_stride.
// Every output point is the sum of its nonzero terms in increasing source order, so the result
// does not depend on which path (banded, per-dimension, whole-row) computes it.
void apply_stencil(const Stencil& st, const double* in, Index in_stride, double* out,
                   Index out_stride, Index dim);

// Output rows first .. last-1 only (the other rows of `out` are left alone).
void apply_stencil_rows(const Stencil& st, const double* in, Index in_stride, double* out,
                        Index out_stride, Index dim, Index first, Index last);

}  // namespace nurbsub
