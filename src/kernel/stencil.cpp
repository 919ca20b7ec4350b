#include "nurbsub/kernel/stencil.hpp"

#include <algorithm>
#include <stdexcept>

#include "nurbsub/kernel/stencil_kernels.hpp"

namespace nurbsub {

namespace {

// The level's combined rows, as combined_terms computes them (the same operations in the same
// order, so the same bits) but with every intermediate combination stored in one flat arena
// instead of a vector per point: about five times faster, which matters on small grids where
// planning is a third of a level.
struct Term {
  Index source;
  double weight;
};
struct Span {
  std::size_t begin = 0, size = 0;
};

// The composition's working memory. compile_stencil keeps one per thread between calls:
// allocated afresh, its first touch (page faults, zeroing) took about a third of planning a
// 256-point direction of degree 7. (It holds a few MB at most: 16 bytes per term of every
// stage's rows.)
struct Composed {
  std::vector<Term> arena;
  std::vector<Span> rows;
  std::vector<Term> scratch, merged;
  std::vector<Span> next;
};

// Fills `c` (its vectors cleared, their capacity kept): c.rows are the composed rows, spans of
// c.arena.
void compose_rows(const LevelPlan& plan, Composed& c) {
  std::vector<Term>& arena = c.arena;
  std::vector<Term>& scratch = c.scratch;
  std::vector<Term>& merged = c.merged;
  arena.clear();
  const Index n0 = plan.input_points();
  // Room for every stage's rows, each at most as long as the bound on combination sizes.
  {
    std::size_t total = std::size_t(n0), bound = 1;
    for (const Stage& st : plan.stages) {
      std::size_t width = 1;
      for (Index r = 0; r < st.output_size(); ++r)
        width = std::max(width, std::size_t(st.row_start[std::size_t(r) + 1] - st.row_start[std::size_t(r)]));
      bound += width - 1;
      total += std::size_t(st.output_size()) * bound;
    }
    arena.reserve(total);
  }
  std::vector<Span>& cur = c.rows;
  std::vector<Span>& next = c.next;
  cur.assign(static_cast<std::size_t>(n0), Span{});
  for (Index i = 0; i < n0; ++i) {
    cur[std::size_t(i)] = {arena.size(), 1};
    arena.push_back({i, 1.0});
  }
  // acc = w0 * in[s0]; acc = acc (+) wk * in[sk], merged by source like PointOps<Combination>.
  auto combine = [&](const Stage& st, Index row, const std::vector<Span>& in) -> Span {
    auto src = st.sources(row);
    auto w = st.weights(row);
    scratch.clear();
    const Span first = in[std::size_t(src[0])];
    for (std::size_t t = 0; t < first.size; ++t) {
      Term x = arena[first.begin + t];
      x.weight *= w[0];
      scratch.push_back(x);
    }
    for (std::size_t k = 1; k < src.size(); ++k) {
      const Span p = in[std::size_t(src[k])];
      const double wk = w[k];
      merged.clear();
      std::size_t a = 0, b = 0;
      while (a < scratch.size() || b < p.size) {
        if (b == p.size || (a < scratch.size() && scratch[a].source < arena[p.begin + b].source)) {
          merged.push_back(scratch[a++]);
        } else if (a == scratch.size() || arena[p.begin + b].source < scratch[a].source) {
          merged.push_back({arena[p.begin + b].source, wk * arena[p.begin + b].weight});
          ++b;
        } else {
          merged.push_back({scratch[a].source, scratch[a].weight + wk * arena[p.begin + b].weight});
          ++a;
          ++b;
        }
      }
      scratch.swap(merged);
    }
    Span out{arena.size(), scratch.size()};
    arena.insert(arena.end(), scratch.begin(), scratch.end());
    return out;
  };
  for (const Stage& st : plan.stages) {
    if (Index(cur.size()) != st.input_size) throw std::logic_error("compile_stencil: stage sizes do not chain");
    if (st.in_place) {
      // Rows see the rows before them already replaced; the array keeps its size.
      for (Index r = 0; r < st.output_size(); ++r) {
        const Span v = combine(st, r, cur);
        cur[std::size_t(r)] = v;
      }
    } else {
      next.assign(std::size_t(st.output_size()), Span{});
      for (Index r = 0; r < st.output_size(); ++r) next[std::size_t(r)] = combine(st, r, cur);
      cur.swap(next);
    }
  }
  // Zero terms dropped, as combined_terms does.
  for (Span& sp : cur) {
    std::size_t kept = 0;
    for (std::size_t t = 0; t < sp.size; ++t)
      if (arena[sp.begin + t].weight != 0.0) arena[sp.begin + kept++] = arena[sp.begin + t];
    sp.size = kept;
  }
}

}  // namespace

Stencil compile_stencil(const LevelPlan& plan) {
  thread_local Composed c;
  compose_rows(plan, c);
  Stencil st;
  st.input_size = plan.input_points();
  st.output_size = Index(c.rows.size());
  for (const Span& r : c.rows) st.width = std::max(st.width, Index(r.size));
  st.source.assign(std::size_t(st.output_size * st.width), 0);
  st.weight.assign(std::size_t(st.output_size * st.width), 0.0);
  for (Index i = 0; i < st.output_size; ++i) {
    const Span r = c.rows[std::size_t(i)];
    if (r.size == 0) continue;  // no term at all: source 0, weight 0
    for (Index k = 0; k < st.width; ++k) {
      // Padding repeats the last source with weight zero, keeping reads local.
      const Term& t = c.arena[r.begin + std::size_t(std::min<Index>(k, Index(r.size) - 1))];
      st.source[std::size_t(i * st.width + k)] = t.source;
      if (k < Index(r.size)) st.weight[std::size_t(i * st.width + k)] = t.weight;
    }
  }
  compute_band(st);
  return st;
}

void compute_band(Stencil& st) {
  const Index W = st.width, n = st.output_size;
  st.band_first.assign(std::size_t(n), 0);
  st.band_weight.clear();
  st.band_width = 0;
  st.band_begin = st.band_end = 0;
  if (n == 0 || W == 0) return;
  // A row is banded when its nonzero terms have increasing sources spanning at most 2W points
  // (a wider span would make the band mostly zeros).
  std::vector<Index> lo(static_cast<std::size_t>(n)), hi(static_cast<std::size_t>(n));
  std::vector<char> ok(std::size_t(n), 0);
  for (Index i = 0; i < n; ++i) {
    Index first = -1, last = -1;
    bool inc = true;
    for (Index k = 0; k < W; ++k) {
      const std::size_t t = std::size_t(i * W + k);
      if (st.weight[t] == 0.0) continue;
      const Index s = st.source[t];
      if (first < 0) first = s;
      else if (s <= last) inc = false;
      last = s;
    }
    if (first < 0) first = last = std::min<Index>(st.source[std::size_t(i * W)], st.input_size - 1);
    ok[std::size_t(i)] = inc && first >= 0 && last < st.input_size && last - first + 1 <= 2 * W;
    lo[std::size_t(i)] = first;
    hi[std::size_t(i)] = last;
  }
  // The longest run of banded rows.
  Index best_b = 0, best_e = 0;
  for (Index i = 0; i < n;) {
    if (!ok[std::size_t(i)]) {
      ++i;
      continue;
    }
    Index j = i;
    while (j < n && ok[std::size_t(j)]) ++j;
    if (j - i > best_e - best_b) best_b = i, best_e = j;
    i = j;
  }
  if (best_e == best_b) return;
  Index bw = 0;
  for (Index i = best_b; i < best_e; ++i) bw = std::max(bw, hi[std::size_t(i)] - lo[std::size_t(i)] + 1);
  // Rows start where their first term is, but never so late that the band leaves the input.
  st.band_width = bw;
  st.band_weight.assign(std::size_t(n * bw), 0.0);
  for (Index i = best_b; i < best_e; ++i) {
    Index f = std::min(lo[std::size_t(i)], st.input_size - bw);
    if (f < 0) {  // fewer input points than the band is wide: keep the general form
      st.band_first.clear();
      st.band_weight.clear();
      st.band_width = 0;
      return;
    }
    st.band_first[std::size_t(i)] = f;
    for (Index k = 0; k < W; ++k) {
      const std::size_t t = std::size_t(i * W + k);
      if (st.weight[t] != 0.0) st.band_weight[std::size_t(i * bw + st.source[t] - f)] = st.weight[t];
    }
  }
  st.band_begin = best_b;
  st.band_end = best_e;
}

void apply_stencil(const Stencil& st, const double* in, Index in_stride, double* out,
                   Index out_stride, Index dim) {
  apply_stencil_rows(st, in, in_stride, out, out_stride, dim, 0, st.output_size);
}

void apply_stencil_rows(const Stencil& st, const double* in, Index in_stride, double* out,
                        Index out_stride, Index dim, Index first, Index last) {
  first = std::max<Index>(first, 0);
  last = std::min(last, st.output_size);
  if (first >= last) return;
  if (dim > kernels::kMaxPointDim) {
    // Long points (whole grid rows): each output is a combination of a few long vectors.
    std::vector<const double*> rows;
    std::vector<double> w;
    for (Index i = first; i < last; ++i) {
      rows.clear();
      w.clear();
      for (Index k = 0; k < st.width; ++k) {
        const std::size_t t = std::size_t(i * st.width + k);
        if (st.weight[t] == 0.0) continue;
        rows.push_back(in + st.source[t] * in_stride);
        w.push_back(st.weight[t]);
      }
      kernels::combine_rows(rows.data(), w.data(), Index(rows.size()), out + i * out_stride, dim);
    }
    return;
  }
  // Short points: banded rows through the specialised kernels, the others term by term.
  Index b0 = first, b1 = first;
  if (st.banded()) {
    b0 = std::clamp(st.band_begin, first, last);
    b1 = std::clamp(st.band_end, b0, last);
  }
  kernels::general_points(st, in, in_stride, out, out_stride, dim, first, b0);
  if (b1 > b0)
    kernels::banded_points(st.band_first.data(), st.band_weight.data(), st.band_width, in,
                           in_stride, st.input_size, out, out_stride, dim, b0, b1);
  kernels::general_points(st, in, in_stride, out, out_stride, dim, b1, last);
}

}  // namespace nurbsub
