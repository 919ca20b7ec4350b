#pragma once
// Test meshes for the quad layer (closed quad meshes with and without extraordinary vertices,
// polygon meshes) built from plain face lists, a nearest-point matcher that compares two
// point sets without relying on either side's numbering, and the checks the quad tests share
// (the message of a refusal, two meshes' links element for element).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "nurbsub/kernel/errors.hpp"
#include "nurbsub/quad/quad_level.hpp"
#include "nurbsub/surface/surface.hpp"
#include "nurbsub/quad/quad_mesh.hpp"

namespace nurbsub::test {

using P3 = std::array<double, 3>;
constexpr double kPi = 3.14159265358979323846;

// The message of the InputError (or UsageError, prefixed "usage: ") that f throws;
// "(no error)" if it throws none.
template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  } catch (const UsageError& e) {
    return std::string("usage: ") + e.what();
  }
  return "(no error)";
}

// Every link of mesh a (each halfedge's vertex, next, prev and face; each face's and vertex's
// halfedge) equals mesh b's.
inline void expect_same_links(const Mesh& a, const Mesh& b) {
  ASSERT_EQ(a.n_halfedges(), b.n_halfedges());
  ASSERT_EQ(a.n_vertices(), b.n_vertices());
  ASSERT_EQ(a.n_faces(), b.n_faces());
  for (auto h : b.halfedges()) {
    ASSERT_EQ(a.to_vertex_handle(h), b.to_vertex_handle(h)) << h.idx();
    ASSERT_EQ(a.next_halfedge_handle(h), b.next_halfedge_handle(h)) << h.idx();
    ASSERT_EQ(a.prev_halfedge_handle(h), b.prev_halfedge_handle(h)) << h.idx();
    ASSERT_EQ(a.face_handle(h), b.face_handle(h)) << h.idx();
  }
  for (auto f : b.faces()) ASSERT_EQ(a.halfedge_handle(f), b.halfedge_handle(f)) << f.idx();
  for (auto v : b.vertices()) ASSERT_EQ(a.halfedge_handle(v), b.halfedge_handle(v)) << v.idx();
}

struct Poly {
  std::vector<P3> points;
  std::vector<std::vector<int>> faces;
};

// Uniform in [0, 1), the same on every platform.
inline double unit(std::mt19937_64& rng) { return double(rng() >> 11) * 0x1.0p-53; }

inline void jitter(Poly& m, std::uint64_t seed, double amount) {
  std::mt19937_64 rng(seed);
  for (auto& p : m.points)
    for (auto& c : p) c += amount * (unit(rng) - 0.5);
}

// A torus grid nu x nv: vertex i * nv + j, face (i,j) (i+1,j) (i+1,j+1) (i,j+1).
inline Poly torus(int nu, int nv, std::uint64_t seed) {
  Poly m;
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      const double a = 2 * kPi * i / nu, b = 2 * kPi * j / nv;
      m.points.push_back({(3 + std::cos(b)) * std::cos(a), (3 + std::cos(b)) * std::sin(a),
                          std::sin(b)});
    }
  auto id = [&](int i, int j) { return ((i % nu + nu) % nu) * nv + (j % nv + nv) % nv; };
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) m.faces.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)});
  jitter(m, seed, 0.5);
  return m;
}

inline Poly cube(std::uint64_t seed) {
  Poly m;
  for (int i = 0; i < 8; ++i) m.points.push_back({double(i & 1), double((i >> 1) & 1), double((i >> 2) & 1)});
  m.faces = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  jitter(m, seed, 0.3);
  return m;
}

// The surface of a set of unit voxels in a plane layer (cells (x, y), z in [0, 1]): each face
// between a filled and an empty cell, outward. A ring of 8 voxels is a genus-1 quad mesh with
// vertices of valence 3, 4 and 5.
inline Poly voxel_surface(const std::vector<std::array<int, 2>>& cells, std::uint64_t seed) {
  std::set<std::array<int, 3>> filled;
  for (auto c : cells) filled.insert({c[0], c[1], 0});
  Poly m;
  std::vector<std::array<int, 3>> keys;
  auto vid = [&](int x, int y, int z) {
    const std::array<int, 3> k{x, y, z};
    auto it = std::find(keys.begin(), keys.end(), k);
    if (it != keys.end()) return int(it - keys.begin());
    keys.push_back(k);
    m.points.push_back({double(x), double(y), double(z)});
    return int(keys.size()) - 1;
  };
  for (const auto& c : filled) {
    const int x = c[0], y = c[1], z = c[2];
    auto empty = [&](int dx, int dy, int dz) { return !filled.count({x + dx, y + dy, z + dz}); };
    // Corners listed counter-clockwise seen from outside.
    if (empty(0, 0, -1)) m.faces.push_back({vid(x, y, z), vid(x, y + 1, z), vid(x + 1, y + 1, z), vid(x + 1, y, z)});
    if (empty(0, 0, 1)) m.faces.push_back({vid(x, y, z + 1), vid(x + 1, y, z + 1), vid(x + 1, y + 1, z + 1), vid(x, y + 1, z + 1)});
    if (empty(-1, 0, 0)) m.faces.push_back({vid(x, y, z), vid(x, y, z + 1), vid(x, y + 1, z + 1), vid(x, y + 1, z)});
    if (empty(1, 0, 0)) m.faces.push_back({vid(x + 1, y, z), vid(x + 1, y + 1, z), vid(x + 1, y + 1, z + 1), vid(x + 1, y, z + 1)});
    if (empty(0, -1, 0)) m.faces.push_back({vid(x, y, z), vid(x + 1, y, z), vid(x + 1, y, z + 1), vid(x, y, z + 1)});
    if (empty(0, 1, 0)) m.faces.push_back({vid(x, y + 1, z), vid(x, y + 1, z + 1), vid(x + 1, y + 1, z + 1), vid(x + 1, y + 1, z)});
  }
  jitter(m, seed, 0.3);
  return m;
}

inline Poly cube_ring(std::uint64_t seed) {
  return voxel_surface({{0, 0}, {1, 0}, {2, 0}, {0, 1}, {2, 1}, {0, 2}, {1, 2}, {2, 2}}, seed);
}

// A spinning top: a cylinder of 2n vertices around and `rings` rings, each end capped by a pole
// of valence n with n quads (pole, r_2i, r_2i+1, r_2i+2); the odd cap-ring vertices have
// valence 3. Valences: n (two poles), 3 and 4.
inline Poly spinning_top(int n, int rings, std::uint64_t seed) {
  Poly m;
  const int k = 2 * n;
  for (int r = 0; r < rings; ++r)
    for (int i = 0; i < k; ++i) {
      const double a = 2 * kPi * i / k;
      m.points.push_back({std::cos(a), std::sin(a), double(r) - 0.5 * (rings - 1)});
    }
  auto id = [&](int r, int i) { return r * k + (i % k + k) % k; };
  for (int r = 0; r + 1 < rings; ++r)
    for (int i = 0; i < k; ++i) m.faces.push_back({id(r, i), id(r, i + 1), id(r + 1, i + 1), id(r + 1, i)});
  const int bottom = int(m.points.size());
  m.points.push_back({0, 0, -0.5 * (rings - 1) - 0.8});
  const int top = int(m.points.size());
  m.points.push_back({0, 0, 0.5 * (rings - 1) + 0.8});
  for (int i = 0; i < n; ++i) {
    m.faces.push_back({bottom, id(0, 2 * i + 2), id(0, 2 * i + 1), id(0, 2 * i)});
    m.faces.push_back({top, id(rings - 1, 2 * i), id(rings - 1, 2 * i + 1), id(rings - 1, 2 * i + 2)});
  }
  jitter(m, seed, 0.2);
  return m;
}

// A pentagonal prism, twisted a little: two pentagons and five quads (faces that are not quads).
inline Poly pentagonal_prism() {
  Poly prism;
  for (int z = 0; z < 2; ++z)
    for (int k = 0; k < 5; ++k)
      prism.points.push_back({std::cos(1.3 * k), std::sin(1.3 * k + 0.1 * z), double(z)});
  prism.faces = {{4, 3, 2, 1, 0}, {5, 6, 7, 8, 9}};
  for (int k = 0; k < 5; ++k) prism.faces.push_back({k, (k + 1) % 5, 5 + (k + 1) % 5, 5 + k});
  return prism;
}

inline Mesh to_mesh(const Poly& p) { return mesh_from_polygons(p.points, p.faces); }

inline std::vector<P3> points_of(const Mesh& m) {
  std::vector<P3> out;
  for (auto v : m.vertices()) out.push_back({m.point(v)[0], m.point(v)[1], m.point(v)[2]});
  return out;
}

// A grid surface's control points, row by row (i, then j).
inline std::vector<P3> grid_points(const Surface& s) {
  std::vector<P3> out;
  for (Index i = 0; i < s.points.nu; ++i)
    for (Index j = 0; j < s.points.nv; ++j)
      out.push_back({s.points.point(i, j)[0], s.points.point(i, j)[1], s.points.point(i, j)[2]});
  return out;
}

inline double dist(const P3& a, const P3& b) {
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
}

inline double bbox_diagonal(const std::vector<P3>& pts) {
  P3 lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
  for (const auto& p : pts)
    for (std::size_t k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], p[k]);
      hi[k] = std::max(hi[k], p[k]);
    }
  return dist(lo, hi);
}

// The size that rounding errors scale with: the bounding box's diagonal, or the largest
// coordinate where the mesh lies far from the origin (a sum of n terms in another order
// differs by a few units in the last place of its terms, not of the box).
inline double rounding_scale(const std::vector<P3>& pts) {
  double m = bbox_diagonal(pts);
  for (const auto& p : pts)
    for (double c : p) m = std::max(m, std::abs(c));
  return m;
}

// Matches every point of `a` to its nearest point of `b`. Succeeds when the sizes agree, the
// map is a bijection and every distance is within `tol`; returns the largest distance (or
// +inf with a reason).
struct MatchResult {
  bool ok = false;
  std::string why;
  double max_dist = 0;
  std::vector<int> b_of_a;
};
inline MatchResult match_points(const std::vector<P3>& a, const std::vector<P3>& b, double tol) {
  MatchResult r;
  if (a.size() != b.size()) {
    r.why = "sizes differ: " + std::to_string(a.size()) + " and " + std::to_string(b.size());
    return r;
  }
  std::vector<int> used(b.size(), 0);
  for (std::size_t i = 0; i < a.size(); ++i) {
    double best = 1e300;
    int bj = -1;
    for (std::size_t j = 0; j < b.size(); ++j) {
      const double dd = dist(a[i], b[j]);
      if (dd < best) {
        best = dd;
        bj = int(j);
      }
    }
    r.b_of_a.push_back(bj);
    r.max_dist = std::max(r.max_dist, best);
    if (best > tol) {
      r.why = "point " + std::to_string(i) + " is " + std::to_string(best) + " from its nearest";
      return r;
    }
    if (used[std::size_t(bj)]++) {
      r.why = "two points matched to " + std::to_string(bj);
      return r;
    }
  }
  r.ok = true;
  return r;
}

}  // namespace nurbsub::test
