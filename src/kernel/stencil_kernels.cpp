#include "nurbsub/kernel/stencil_kernels.hpp"

#include <algorithm>
#include <cstdint>

// Portable builds (x86-64 baseline, any other architecture), faster where the processor
// allows. On x86-64 with GCC:
// - the hot loops (banded points of 3 or 4 coordinates, streaming row combinations) have
//   explicit AVX2 versions, chosen at run time (__builtin_cpu_supports), next to the plain ones;
// - the other loops are compiled twice, for the baseline (SSE2) and for AVX2, and the loader
//   picks one (function multiversioning, target_clones).
// No FMA anywhere (and -ffp-contract=off for this file): every path performs the same roundings
// in the same order, so all of them give the same bits.
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && !defined(NURBSUB_NO_CLONES)
#define NURBSUB_X86_DISPATCH 1
#include <immintrin.h>
#else
#define NURBSUB_X86_DISPATCH 0
#endif
#if NURBSUB_X86_DISPATCH && !defined(__AVX2__)
#define NURBSUB_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define NURBSUB_CLONES
#endif
#if defined(__GNUC__)
#define NURBSUB_INLINE [[gnu::always_inline]] inline
#else
#define NURBSUB_INLINE inline
#endif

namespace nurbsub::kernels {

namespace {

// Input points are read in order from memory: ask for them this many bytes ahead (worth about
// 25% of the row pass on large grids here). A prefetch never faults, even past the end.
constexpr std::uintptr_t kPrefetchAhead = 1536;
NURBSUB_INLINE const char* ahead(const double* p) {
  return reinterpret_cast<const char*>(reinterpret_cast<std::uintptr_t>(p) + kPrefetchAhead);
}

// out[x] = sum_k c[k] * r[k][x] for x in [from, to), the terms in order: the roundings that
// every vector path repeats, and the scalar ends of the vector paths.
template <int T>
NURBSUB_INLINE void combine_span(const double* const* r, const double* c, double* __restrict out,
                                 Index from, Index to) {
  for (Index x = from; x < to; ++x) {
    double a = c[0] * r[0][x];
    for (int k = 1; k < T; ++k) a += c[k] * r[k][x];
    out[x] = a;
  }
}

template <int T>
NURBSUB_INLINE void combine_fixed(const double* const* rows, const double* w, double* __restrict out,
                                  Index len) {
  const double* r[T];
  double c[T];
  for (int k = 0; k < T; ++k) r[k] = rows[k], c[k] = w[k];
  combine_span<T>(r, c, out, 0, len);
}

// Any number of terms: blocks of the output accumulate in a small local buffer.
NURBSUB_INLINE void combine_any(const double* const* rows, const double* w, Index terms,
                                double* __restrict out, Index len) {
  constexpr Index B = 512;
  double acc[B];
  for (Index x0 = 0; x0 < len; x0 += B) {
    const Index n = std::min(B, len - x0);
    const double* r0 = rows[0] + x0;
    for (Index x = 0; x < n; ++x) acc[x] = w[0] * r0[x];
    for (Index k = 1; k < terms; ++k) {
      const double* rk = rows[k] + x0;
      const double ck = w[k];
      for (Index x = 0; x < n; ++x) acc[x] += ck * rk[x];
    }
    std::copy(acc, acc + n, out + x0);
  }
}

// Banded points of D coordinates, band width BW (0: run-time width), contiguous input points
// when IS (input stride) is D.
template <int D, int BW>
NURBSUB_INLINE void banded_fixed(const Index* band_first, const double* band_weight, Index bw_rt,
                                 const double* in, Index in_stride, double* out, Index out_stride,
                                 Index first, Index last) {
  const Index bw = BW > 0 ? BW : bw_rt;
  for (Index i = first; i < last; ++i) {
    const double* p = in + band_first[i] * in_stride;
    const double* w = band_weight + i * bw;
#if defined(__GNUC__)
    __builtin_prefetch(ahead(p));
#endif
    double a[D];
    for (int c = 0; c < D; ++c) a[c] = w[0] * p[c];
    for (Index k = 1; k < bw; ++k) {
      const double* q = p + k * in_stride;
      const double wk = w[k];
      for (int c = 0; c < D; ++c) a[c] += wk * q[c];
    }
    double* o = out + i * out_stride;
    for (int c = 0; c < D; ++c) o[c] = a[c];
  }
}

template <int D>
NURBSUB_INLINE void banded_dim(const Index* band_first, const double* band_weight, Index bw,
                               const double* in, Index in_stride, double* out, Index out_stride,
                               Index first, Index last) {
#define NURBSUB_BW(N)                                                                        \
  case N:                                                                                    \
    if (in_stride == D && out_stride == D)                                                   \
      banded_fixed<D, N>(band_first, band_weight, bw, in, D, out, D, first, last);           \
    else                                                                                     \
      banded_fixed<D, N>(band_first, band_weight, bw, in, in_stride, out, out_stride, first, \
                         last);                                                              \
    return;
  switch (bw) {
    NURBSUB_BW(1)
    NURBSUB_BW(2)
    NURBSUB_BW(3)
    NURBSUB_BW(4)
    NURBSUB_BW(5)
    NURBSUB_BW(6)
    NURBSUB_BW(7)
    NURBSUB_BW(8)
    default:
      banded_fixed<D, 0>(band_first, band_weight, bw, in, in_stride, out, out_stride, first, last);
  }
#undef NURBSUB_BW
}

#if NURBSUB_X86_DISPATCH
bool have_avx2() {
  static const bool yes = [] {
    __builtin_cpu_init();
    return __builtin_cpu_supports("avx2") != 0;
  }();
  return yes;
}

// Streaming (non-temporal) stores: the output goes to memory without being read first.
template <int T>
__attribute__((target("avx2"))) void combine_stream_avx2(const double* const* rows, const double* w,
                                                         double* out, Index len) {
  const double* r[T];
  double c[T];
  __m256d cv[T];
  for (int k = 0; k < T; ++k) r[k] = rows[k], c[k] = w[k], cv[k] = _mm256_set1_pd(w[k]);
  if (reinterpret_cast<std::uintptr_t>(out) % 8 != 0) {
    combine_span<T>(r, c, out, 0, len);
    return;
  }
  // Scalar up to the first 32-byte boundary of the output, streamed vectors, scalar tail.
  Index x = std::min<Index>(len, Index((32 - reinterpret_cast<std::uintptr_t>(out) % 32) % 32 / 8));
  combine_span<T>(r, c, out, 0, x);
  for (; x + 4 <= len; x += 4) {
    __m256d a = _mm256_mul_pd(cv[0], _mm256_loadu_pd(r[0] + x));
    for (int k = 1; k < T; ++k) a = _mm256_add_pd(a, _mm256_mul_pd(cv[k], _mm256_loadu_pd(r[k] + x)));
    _mm256_stream_pd(out + x, a);
  }
  combine_span<T>(r, c, out, x, len);
}

template <int T>
void combine_stream_sse2(const double* const* rows, const double* w, double* out, Index len) {
  const double* r[T];
  double c[T];
  __m128d cv[T];
  for (int k = 0; k < T; ++k) r[k] = rows[k], c[k] = w[k], cv[k] = _mm_set1_pd(w[k]);
  if (reinterpret_cast<std::uintptr_t>(out) % 8 != 0) {
    combine_span<T>(r, c, out, 0, len);
    return;
  }
  // Scalar up to the first 16-byte boundary of the output, streamed vectors, scalar tail.
  Index x = std::min<Index>(len, Index(reinterpret_cast<std::uintptr_t>(out) % 16 / 8));
  combine_span<T>(r, c, out, 0, x);
  for (; x + 2 <= len; x += 2) {
    __m128d a = _mm_mul_pd(cv[0], _mm_loadu_pd(r[0] + x));
    for (int k = 1; k < T; ++k) a = _mm_add_pd(a, _mm_mul_pd(cv[k], _mm_loadu_pd(r[k] + x)));
    _mm_stream_pd(out + x, a);
  }
  combine_span<T>(r, c, out, x, len);
}

// Banded points of 3 or 4 coordinates, contiguous in and out, one 4-wide vector per point.
// For 3 coordinates the vector reads one double past the point (so the band must end before
// the last input point) and writes one past it (overwritten by the next point, so the last
// row of the range is left to the scalar code).
template <int D, int BW>
__attribute__((target("avx2"))) Index banded_avx2(const Index* band_first, const double* band_weight,
                                                  Index bw_rt, const double* in, Index in_points,
                                                  double* out, Index first, Index last) {
  static_assert(D == 3 || D == 4);
  const Index bw = BW > 0 ? BW : bw_rt;
  const Index end = D == 3 ? last - 1 : last;
  Index i = first;
  for (; i < end; ++i) {
    const Index f = band_first[i];
    if (D == 3 && f + bw >= in_points) break;
    const double* p = in + f * D;
    const double* w = band_weight + i * bw;
    _mm_prefetch(ahead(p), _MM_HINT_T0);
    __m256d a = _mm256_mul_pd(_mm256_broadcast_sd(w), _mm256_loadu_pd(p));
    for (Index k = 1; k < bw; ++k)
      a = _mm256_add_pd(a, _mm256_mul_pd(_mm256_broadcast_sd(w + k), _mm256_loadu_pd(p + k * D)));
    _mm256_storeu_pd(out + i * D, a);
  }
  return i;  // rows from here on are left to the caller
}

template <int D>
Index banded_avx2_any(const Index* band_first, const double* band_weight, Index bw, const double* in,
                      Index in_points, double* out, Index first, Index last) {
  switch (bw) {
    case 2: return banded_avx2<D, 2>(band_first, band_weight, bw, in, in_points, out, first, last);
    case 3: return banded_avx2<D, 3>(band_first, band_weight, bw, in, in_points, out, first, last);
    case 4: return banded_avx2<D, 4>(band_first, band_weight, bw, in, in_points, out, first, last);
    case 5: return banded_avx2<D, 5>(band_first, band_weight, bw, in, in_points, out, first, last);
    case 6: return banded_avx2<D, 6>(band_first, band_weight, bw, in, in_points, out, first, last);
    default: return banded_avx2<D, 0>(band_first, band_weight, bw, in, in_points, out, first, last);
  }
}

template <int T>
void combine_stream(const double* const* rows, const double* w, double* out, Index len) {
  if (have_avx2())
    combine_stream_avx2<T>(rows, w, out, len);
  else
    combine_stream_sse2<T>(rows, w, out, len);
}
#endif

}  // namespace

void stream_fence() {
#if NURBSUB_X86_DISPATCH
  _mm_sfence();
#endif
}

void combine_rows_streaming(const double* const* rows, const double* w, Index terms, double* out,
                            Index len) {
#if NURBSUB_X86_DISPATCH
  switch (terms) {
    case 1: combine_stream<1>(rows, w, out, len); return;
    case 2: combine_stream<2>(rows, w, out, len); return;
    case 3: combine_stream<3>(rows, w, out, len); return;
    case 4: combine_stream<4>(rows, w, out, len); return;
    case 5: combine_stream<5>(rows, w, out, len); return;
    case 6: combine_stream<6>(rows, w, out, len); return;
    case 7: combine_stream<7>(rows, w, out, len); return;
    case 8: combine_stream<8>(rows, w, out, len); return;
    default: break;
  }
#endif
  combine_rows(rows, w, terms, out, len);
}

NURBSUB_CLONES
void combine_rows(const double* const* rows, const double* w, Index terms, double* out, Index len) {
  switch (terms) {
    case 0: std::fill(out, out + len, 0.0); return;
    case 1: combine_fixed<1>(rows, w, out, len); return;
    case 2: combine_fixed<2>(rows, w, out, len); return;
    case 3: combine_fixed<3>(rows, w, out, len); return;
    case 4: combine_fixed<4>(rows, w, out, len); return;
    case 5: combine_fixed<5>(rows, w, out, len); return;
    case 6: combine_fixed<6>(rows, w, out, len); return;
    case 7: combine_fixed<7>(rows, w, out, len); return;
    case 8: combine_fixed<8>(rows, w, out, len); return;
    default: combine_any(rows, w, terms, out, len);
  }
}

NURBSUB_CLONES
void banded_points_plain(const Index* band_first, const double* band_weight, Index bw,
                         const double* in, Index in_stride, double* out, Index out_stride,
                         Index dim, Index first, Index last) {
  switch (dim) {
    case 1: banded_dim<1>(band_first, band_weight, bw, in, in_stride, out, out_stride, first, last); return;
    case 2: banded_dim<2>(band_first, band_weight, bw, in, in_stride, out, out_stride, first, last); return;
    case 3: banded_dim<3>(band_first, band_weight, bw, in, in_stride, out, out_stride, first, last); return;
    case 4: banded_dim<4>(band_first, band_weight, bw, in, in_stride, out, out_stride, first, last); return;
    default: break;
  }
  for (Index i = first; i < last; ++i) {
    const double* p = in + band_first[i] * in_stride;
    const double* w = band_weight + i * bw;
    double* o = out + i * out_stride;
    for (Index c = 0; c < dim; ++c) o[c] = w[0] * p[c];
    for (Index k = 1; k < bw; ++k)
      for (Index c = 0; c < dim; ++c) o[c] += w[k] * p[k * in_stride + c];
  }
}

void banded_points(const Index* band_first, const double* band_weight, Index bw, const double* in,
                   Index in_stride, Index in_points, double* out, Index out_stride, Index dim,
                   Index first, Index last) {
#if NURBSUB_X86_DISPATCH
  if (have_avx2() && (dim == 3 || dim == 4) && in_stride == dim && out_stride == dim && bw > 1) {
    first = dim == 3 ? banded_avx2_any<3>(band_first, band_weight, bw, in, in_points, out, first, last)
                     : banded_avx2_any<4>(band_first, band_weight, bw, in, in_points, out, first, last);
  }
#endif
  (void)in_points;
  banded_points_plain(band_first, band_weight, bw, in, in_stride, out, out_stride, dim, first, last);
}

void general_points(const Stencil& st, const double* in, Index in_stride, double* out,
                    Index out_stride, Index dim, Index first, Index last) {
  const Index W = st.width;
  for (Index i = first; i < last; ++i) {
    const Index* src = st.source.data() + i * W;
    const double* w = st.weight.data() + i * W;
    double* o = out + i * out_stride;
    bool started = false;
    for (Index k = 0; k < W; ++k) {
      if (w[k] == 0.0) continue;
      const double* p = in + src[k] * in_stride;
      const double wk = w[k];
      if (!started)
        for (Index c = 0; c < dim; ++c) o[c] = wk * p[c];
      else
        for (Index c = 0; c < dim; ++c) o[c] += wk * p[c];
      started = true;
    }
    if (!started)
      for (Index c = 0; c < dim; ++c) o[c] = 0.0;
  }
}

}  // namespace nurbsub::kernels
