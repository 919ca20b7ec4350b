#pragma once
// A stage of one subdivision level as a weight table: each output row lists which points of the
// previous array it combines and with what weights. Tables are built from knots alone and are
// applied to any point type, so researchers can inspect, export, replace or apply any stage.
#include <array>
#include <cassert>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "nurbsub/kernel/knots.hpp"

namespace nurbsub {

struct Stage {
  std::string name;       // "refine", "smooth 1", "output", ...
  Index input_size = 0;   // length of the array the rows read
  // In-place stages read and write one array: rows are applied in increasing order and a row
  // sees the values that earlier rows have written (the paper's Section 3.2). Then the output
  // has input_size rows.
  bool in_place = false;
  std::vector<Index> row_start{0};  // CSR: row r uses terms row_start[r] .. row_start[r+1]-1
  std::vector<Index> source;
  std::vector<double> weight;

  Index output_size() const { return Index(row_start.size()) - 1; }
  std::span<const Index> sources(Index row) const {
    return {source.data() + row_start[row], std::size_t(row_start[row + 1] - row_start[row])};
  }
  std::span<const double> weights(Index row) const {
    return {weight.data() + row_start[row], std::size_t(row_start[row + 1] - row_start[row])};
  }
  // Appends a row; terms with equal sources are kept apart (the table shows the rule as written).
  void add_row(std::initializer_list<std::pair<Index, double>> terms) {
    for (auto [s, w] : terms) {
      source.push_back(s);
      weight.push_back(w);
    }
    row_start.push_back(Index(source.size()));
  }
  void add_copy(Index s) { add_row({{s, 1.0}}); }
};

// How a point type is scaled and accumulated. The default needs `w * p` and `p += w * p`
// (Eigen vectors, OpenMesh VectorT, plain double); specialise for other types.
template <class P>
struct PointOps {
  static P scaled(double w, const P& p) { return P(w * p); }
  static void add_scaled(P& acc, double w, const P& p) { acc += w * p; }
};

template <class T, std::size_t N>
struct PointOps<std::array<T, N>> {
  using P = std::array<T, N>;
  static P scaled(double w, const P& p) {
    P r;
    for (std::size_t i = 0; i < N; ++i) r[i] = T(w * p[i]);
    return r;
  }
  static void add_scaled(P& acc, double w, const P& p) {
    for (std::size_t i = 0; i < N; ++i) acc[i] += T(w * p[i]);
  }
};

template <class P, class Ops = PointOps<P>>
P combine_row(const Stage& s, Index row, std::span<const P> in) {
  auto src = s.sources(row);
  auto w = s.weights(row);
  assert(!src.empty());
  P acc = Ops::scaled(w[0], in[src[0]]);
  for (std::size_t k = 1; k < src.size(); ++k) Ops::add_scaled(acc, w[k], in[src[k]]);
  return acc;
}

// Applies one stage. Returns the stage's output array.
template <class P, class Ops = PointOps<P>>
std::vector<P> apply_stage(const Stage& s, std::span<const P> in) {
  assert(Index(in.size()) == s.input_size);
  if (s.in_place) {
    std::vector<P> buf(in.begin(), in.end());
    for (Index r = 0; r < s.output_size(); ++r) {
      P v = combine_row<P, Ops>(s, r, std::span<const P>(buf));
      buf[r] = std::move(v);
    }
    return buf;
  }
  std::vector<P> out;
  out.reserve(s.output_size());
  for (Index r = 0; r < s.output_size(); ++r) out.push_back(combine_row<P, Ops>(s, r, in));
  return out;
}

// Applies stages in sequence.
template <class P, class Ops = PointOps<P>>
std::vector<P> apply_stages(std::span<const Stage> stages, std::span<const P> in) {
  std::vector<P> cur(in.begin(), in.end());
  for (const Stage& s : stages) cur = apply_stage<P, Ops>(s, std::span<const P>(cur));
  return cur;
}

}  // namespace nurbsub
