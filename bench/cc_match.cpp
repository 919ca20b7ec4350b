#include "cc_match.hpp"

#include <algorithm>
#include <cmath>

namespace bench {

CcMesh cc_mesh_of(const nurbsub::Mesh& m) {
  CcMesh c;
  c.pos.reserve(m.n_vertices());
  for (auto v : m.vertices()) {
    const auto& p = m.point(v);
    c.pos.push_back({p[0], p[1], p[2]});
    for (auto w : m.vv_range(v)) c.nbr.push_back(w.idx());
    c.nbr_start.push_back(int(c.nbr.size()));
  }
  return c;
}

std::string place_cc(Index n, const CcMesh& m, std::vector<double>& theirs) {
  const Index N = n * n, V = Index(m.pos.size());
  if (V != 4 * N) return "vertex count " + std::to_string(V) + ", expected " + std::to_string(4 * N);
  theirs.assign(std::size_t(3 * V), NAN);
  std::vector<int> hits(std::size_t(V), 0);
  auto put = [&](Index i, Index j, Index v) {
    i = (i + 2 * n) % (2 * n);
    j = (j + 2 * n) % (2 * n);
    std::copy(m.pos[std::size_t(v)].begin(), m.pos[std::size_t(v)].end(), theirs.data() + (i * 2 * n + j) * 3);
    ++hits[std::size_t(v)];
  };
  auto nbrs = [&](Index v) {
    return std::pair{m.nbr.data() + m.nbr_start[std::size_t(v)], m.nbr.data() + m.nbr_start[std::size_t(v) + 1]};
  };
  // The original endpoints of each edge point (-1: not an edge point).
  std::vector<std::array<int, 2>> ends(std::size_t(V), {-1, -1});
  for (Index v = 0; v < N; ++v) {
    put(2 * (v / n), 2 * (v % n), v);
    auto [b, e] = nbrs(v);
    for (const int* p = b; p != e; ++p) {
      const int x = *p;
      if (x < N) return "original vertices are adjacent: not a Catmull-Clark refinement";
      auto [xb, xe] = nbrs(x);
      int w = -1;
      for (const int* q = xb; q != xe; ++q)
        if (*q < N && *q != v) w = *q;
      if (w < 0) return "edge point without a second original neighbour";
      ends[std::size_t(x)] = {int(std::min<Index>(v, w)), int(std::max<Index>(v, w))};
      const Index i = v / n, j = v % n, wi = w / n, wj = w % n;
      if (wi == (i + 1) % n && wj == j) put(2 * i + 1, 2 * j, x);
      else if (wi == i && wj == (j + 1) % n) put(2 * i, 2 * j + 1, x);
    }
  }
  for (Index f = N; f < V; ++f) {
    if (ends[std::size_t(f)][0] >= 0) continue;  // an edge point
    std::vector<int> corners;
    auto [b, e] = nbrs(f);
    for (const int* p = b; p != e; ++p)
      for (int c : ends[std::size_t(*p)])
        if (c >= 0) corners.push_back(c);
    auto has = [&](Index i, Index j) {
      const int c = int(((i + n) % n) * n + (j + n) % n);
      return std::find(corners.begin(), corners.end(), c) != corners.end();
    };
    bool placed = false;
    for (int c : corners) {
      const Index i = c / n, j = c % n;
      if (has(i + 1, j) && has(i, j + 1) && has(i + 1, j + 1)) {
        put(2 * i + 1, 2 * j + 1, f);
        placed = true;
        break;
      }
    }
    if (!placed) return "face point whose corners are not a face";
  }
  for (int h : hits)
    if (h != 1) return "vertices not matched one to one";
  return "";
}

std::string match_cc(Index n, const nurbsub::Grid& ours, const CcMesh& m, bool& ok) {
  ok = false;
  if (ours.nu != 2 * n || ours.nv != 2 * n) return "our grid is not 2n x 2n";
  std::vector<double> theirs;
  if (std::string why = place_cc(n, m, theirs); !why.empty()) return why;
  const double d = relative_difference(ours.coords, theirs);
  ok = d <= 1e-12;
  return "matched by topology, " + format_difference(d) + " (limit 1e-12)";
}

}  // namespace bench
