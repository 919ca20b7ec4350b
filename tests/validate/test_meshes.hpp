#pragma once
// Meshes shared by the validate tests (validate_tests.cpp, scan_oracle_tests.cpp).
#include <cmath>
#include <numbers>
#include <vector>

#include "nurbsub/mesh/mesh_types.hpp"

namespace nurbsub::test_meshes {

using VH = Mesh::VertexHandle;

// nx by ny quads on [0,nx] x [0,ny] in z = 0. Vertex (i,j) has id j*(nx+1)+i, face (i,j) id j*nx+i.
inline Mesh make_grid(int nx, int ny) {
  Mesh m;
  std::vector<VH> v;
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) v.push_back(m.add_vertex(Mesh::Point(i, j, 0)));
  auto at = [&](int i, int j) { return v[static_cast<std::size_t>(j * (nx + 1) + i)]; };
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) m.add_face({at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)});
  return m;
}

// Periodic in u (nu segments around the z axis); rows j = 0..nv open (tube) or periodic (torus).
inline Mesh make_periodic(int nu, int nv, bool torus) {
  Mesh m;
  const int rows = torus ? nv : nv + 1;
  std::vector<VH> v;
  for (int j = 0; j < rows; ++j)
    for (int i = 0; i < nu; ++i) {
      const double a = 2 * std::numbers::pi * i / nu;
      if (torus) {
        const double b = 2 * std::numbers::pi * j / nv;
        const double r = 2 + 0.5 * std::cos(b);
        v.push_back(m.add_vertex(Mesh::Point(r * std::cos(a), r * std::sin(a), 0.5 * std::sin(b))));
      } else {
        v.push_back(m.add_vertex(Mesh::Point(std::cos(a), std::sin(a), j)));
      }
    }
  auto at = [&](int i, int j) { return v[static_cast<std::size_t>((j % rows) * nu + (i % nu))]; };
  for (int j = 0; j < nv; ++j)
    for (int i = 0; i < nu; ++i) m.add_face({at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)});
  return m;
}

// Two quads sharing only vertex 2 (the point (1,1)).
inline Mesh make_bowtie_quads() {
  Mesh m;
  VH a = m.add_vertex(Mesh::Point(0, 0, 0)), b = m.add_vertex(Mesh::Point(1, 0, 0));
  VH c = m.add_vertex(Mesh::Point(1, 1, 0)), d = m.add_vertex(Mesh::Point(0, 1, 0));
  VH e = m.add_vertex(Mesh::Point(2, 1, 0)), f = m.add_vertex(Mesh::Point(2, 2, 0));
  VH g = m.add_vertex(Mesh::Point(1, 2, 0));
  m.add_face({a, b, c, d});
  m.add_face({c, e, f, g});
  return m;
}

}  // namespace nurbsub::test_meshes
