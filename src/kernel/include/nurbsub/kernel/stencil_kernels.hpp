#pragma once
// Inner loops of apply_stencil and of the tensor-product pass (internal to the library).
// Every output is the left-to-right sum of its terms, w0 * p0 + w1 * p1 + ..., with no fused
// multiply-add, so the vector paths (selected at run time) give the same bits as the plain ones.
#include "nurbsub/kernel/stencil.hpp"

namespace nurbsub::kernels {

// Points with more coordinates than this are treated as long rows (combine_rows).
inline constexpr Index kMaxPointDim = 16;

// out[x] = sum_k w[k] * rows[k][x] for x < len; `out` may not overlap any row.
void combine_rows(const double* const* rows, const double* w, Index terms, double* out, Index len);
// The same with non-temporal stores where the processor has them (for outputs much larger than
// the caches: the output is not read into the cache before being written). Call stream_fence()
// after the last one, before other threads read the output.
void combine_rows_streaming(const double* const* rows, const double* w, Index terms, double* out,
                            Index len);
void stream_fence();

// Banded rows first .. last-1: out point i = sum_k band_weight[i * bw + k] * in point
// band_first[i] + k. The input has `in_points` points.
void banded_points(const Index* band_first, const double* band_weight, Index bw, const double* in,
                   Index in_stride, Index in_points, double* out, Index out_stride, Index dim,
                   Index first, Index last);

// Rows first .. last-1 from the general table (nonzero terms only, in table order).
void general_points(const Stencil& st, const double* in, Index in_stride, double* out,
                    Index out_stride, Index dim, Index first, Index last);

}  // namespace nurbsub::kernels
