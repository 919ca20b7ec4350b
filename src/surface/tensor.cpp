// The fused tensor-product pass (apply_tensor).
//
// Output row i (along u) is sum_k wu[i][k] * M[s_k], where M[r] is input row r after the v pass.
// The rows M[r] that output rows need are computed on demand into a small cache (a few rows,
// least recently used first out), so each input row is read about once, the intermediate grid
// is never stored, and each output row is written once, by one streaming pass over a few rows
// that sit in cache. Output rows are shared among threads in contiguous blocks; each thread has
// its own cache (a block boundary recomputes a few intermediate rows).
#include <algorithm>
#include <cstdint>
#include <exception>
#include <stdexcept>
#include <thread>
#include <vector>

#include "nurbsub/kernel/memory.hpp"
#include "nurbsub/kernel/stencil_kernels.hpp"
#include "nurbsub/surface/surface.hpp"

namespace nurbsub {

namespace {

// Outputs above this size are written with streaming stores: they would not stay in cache, and
// the stores then skip reading every output line first. Measured on the reference machine
// (docs/performance.md): 25 MB outputs are 25% faster with ordinary stores, 37 MB ones 25%
// faster streamed, 100 MB ones 40%.
constexpr double kStreamBytes = 32e6;

// The nonzero terms of each output row along u, in table order.
struct RowTerms {
  std::vector<Index> start{0};
  std::vector<Index> source;
  std::vector<double> weight;
  Index max_terms = 0;
};

RowTerms row_terms(const Stencil& su) {
  RowTerms t;
  const Index W = su.width;
  for (Index i = 0; i < su.output_size; ++i) {
    for (Index k = 0; k < W; ++k) {
      const std::size_t e = std::size_t(i * W + k);
      if (su.weight[e] == 0.0) continue;
      t.source.push_back(su.source[e]);
      t.weight.push_back(su.weight[e]);
    }
    t.start.push_back(Index(t.source.size()));
    t.max_terms = std::max(t.max_terms, t.start.back() - t.start[t.start.size() - 2]);
  }
  return t;
}

class MidCache {
 public:
  MidCache(const Stencil& sv, ConstGridView in, Index slots)
      : sv_(sv), in_(in), len_(sv.output_size * in.dim),
        // Rows padded to a multiple of 8 doubles (64 bytes) so that rows start on cache lines
        // relative to each other.
        pitch_((len_ + 7) / 8 * 8),
        buf_(std::size_t(pitch_ * slots) + 8),
        tag_(std::size_t(slots), -1),
        used_(std::size_t(slots), 0) {
    base_ = buf_.data();
    // Align the first row to 64 bytes.
    auto addr = reinterpret_cast<std::uintptr_t>(base_);
    base_ += ((64 - addr % 64) % 64) / sizeof(double);
  }

  // Starts a new output row: rows fetched from now on stay until the next call.
  void next_row() { ++clock_; }

  // Intermediate row r (computed unless it is in the cache).
  const double* get(Index r) {
    const Index n = Index(tag_.size());
    for (Index s = 0; s < n; ++s)
      if (tag_[std::size_t(s)] == r) {
        used_[std::size_t(s)] = clock_;
        return slot(s);
      }
    // Least recently used slot not used by the current output row.
    Index victim = -1;
    for (Index s = 0; s < n; ++s) {
      if (used_[std::size_t(s)] == clock_) continue;
      if (victim < 0 || used_[std::size_t(s)] < used_[std::size_t(victim)]) victim = s;
    }
    if (victim < 0) throw std::logic_error("apply_tensor: row cache too small");
    double* dst = slot(victim);
    apply_stencil(sv_, in_.point(r, 0), in_.dim, dst, in_.dim, in_.dim);
    tag_[std::size_t(victim)] = r;
    used_[std::size_t(victim)] = clock_;
    return dst;
  }

 private:
  double* slot(Index s) { return base_ + s * pitch_; }

  const Stencil& sv_;
  ConstGridView in_;
  Index len_, pitch_;
  std::vector<double> buf_;
  double* base_ = nullptr;
  std::vector<Index> tag_;
  std::vector<std::uint64_t> used_;
  std::uint64_t clock_ = 1;
};

void tensor_rows(const Stencil& sv, const RowTerms& terms, ConstGridView in, GridView out,
                 Index first, Index last, bool streaming) {
  if (first >= last) return;
  MidCache cache(sv, in, terms.max_terms + 1);
  const Index nv = out.nv, dim = out.dim;
  std::vector<const double*> rows(static_cast<std::size_t>(std::max<Index>(terms.max_terms, 1)));
  // (Measured and dropped: computing rows piece by piece, so that reading the input and
  // writing the output alternate finely, and prefetching the next input row while a row
  // streams out. On large grids both are slower: the memory system is already saturated.)
  for (Index i = first; i < last; ++i) {
    cache.next_row();
    const Index b = terms.start[std::size_t(i)], e = terms.start[std::size_t(i) + 1];
    for (Index k = b; k < e; ++k) rows[std::size_t(k - b)] = cache.get(terms.source[std::size_t(k)]);
    if (streaming)
      kernels::combine_rows_streaming(rows.data(), terms.weight.data() + b, e - b, out.point(i, 0), nv * dim);
    else
      kernels::combine_rows(rows.data(), terms.weight.data() + b, e - b, out.point(i, 0), nv * dim);
  }
  if (streaming) kernels::stream_fence();  // the streamed stores are done before the join
}

}  // namespace

void apply_tensor(const Stencil& su, const Stencil& sv, const Grid& in, Grid& out, int threads) {
  if (&in == &out) throw std::invalid_argument("apply_tensor: the output grid is the input grid");
  if (su.input_size != in.nu || sv.input_size != in.nv)
    throw std::invalid_argument("apply_tensor: the stencils do not fit the grid");
  const Index nu = su.output_size, nv = sv.output_size;
  if (out.nu != nu || out.nv != nv || out.dim != in.dim ||
      out.coords.size() != std::size_t(nu * nv * in.dim)) {
    if (out.coords.size() == std::size_t(nu * nv * in.dim)) {
      out.nu = nu, out.nv = nv, out.dim = in.dim;  // same storage, other shape
    } else {
      out = Grid();  // release first: the old and the new output never coexist
      out.nu = nu, out.nv = nv, out.dim = in.dim;
      const std::size_t count = std::size_t(nu * nv * in.dim);
      out.coords.reserve(count);
      advise_huge_pages(out.coords.data(), count * sizeof(double));
      out.coords.resize(count);
    }
  }
  apply_tensor_into(su, sv, view(in), view(out), threads);
}

void apply_tensor_into(const Stencil& su, const Stencil& sv, ConstGridView in, GridView out,
                       int threads) {
  if (su.input_size != in.nu || sv.input_size != in.nv)
    throw std::invalid_argument("apply_tensor: the stencils do not fit the grid");
  const Index nu = su.output_size, nv = sv.output_size;
  if (out.nu != nu || out.nv != nv || out.dim != in.dim)
    throw std::invalid_argument("apply_tensor: the output view does not fit the stencils");
  if (nu == 0 || nv == 0) return;
  const RowTerms terms = row_terms(su);
  const bool streaming = double(nu * nv * in.dim) * sizeof(double) > kStreamBytes;
  const Index t = std::clamp<Index>(threads, 1, nu);
  if (t == 1) {
    tensor_rows(sv, terms, in, out, 0, nu, streaming);
    return;
  }
  std::vector<std::thread> pool;
  std::vector<std::exception_ptr> errors(static_cast<std::size_t>(t));
  for (Index k = 1; k < t; ++k)
    pool.emplace_back([&, k] {
      try {
        tensor_rows(sv, terms, in, out, nu * k / t, nu * (k + 1) / t, streaming);
      } catch (...) {
        errors[std::size_t(k)] = std::current_exception();
      }
    });
  try {
    tensor_rows(sv, terms, in, out, 0, nu / t, streaming);
  } catch (...) {
    errors[0] = std::current_exception();
  }
  for (auto& th : pool) th.join();
  for (auto& e : errors)
    if (e) std::rethrow_exception(e);
}

Grid apply_tensor(const Stencil& su, const Stencil& sv, const Grid& in, int threads) {
  Grid out;
  apply_tensor(su, sv, in, out, threads);
  return out;
}

}  // namespace nurbsub
