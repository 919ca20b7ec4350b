#include "sample_meshes.hpp"

#include <cmath>
#include <numbers>

#include "nurbsub/formats/mesh_files.hpp"
#include "nurbsub/mesh/sample.hpp"

namespace nurbsub::samples {

namespace {
Direction open_direction(int degree, std::vector<double> intervals, double origin) {
  Direction d;
  d.degree = degree;
  d.periodic = false;
  d.origin = origin;
  d.intervals = std::move(intervals);
  return d;
}
}  // namespace

Surface crease_grid() {
  Surface s;
  // Domain intervals 1, 0.75, 0, 1.25, 0.5: interval 5 (edge 3-4) is the double knot.
  s.u = open_direction(3, {0, 0, 0, 1, 0.75, 0, 1.25, 0.5, 0, 0, 0}, 0.0);
  s.v = open_direction(3, {0, 0, 0, 1, 2, 1, 1.5, 0, 0, 0}, 2.5);
  s.points = Grid(8, 7, 3);
  const double ridge[8] = {0.0, 0.6, 1.3, 2.0, 2.0, 1.2, 0.5, 0.1};
  for (Index i = 0; i < 8; ++i)
    for (Index j = 0; j < 7; ++j) {
      double* p = s.points.point(i, j);
      p[0] = 0.8 * double(i);
      p[1] = 0.7 * double(j);
      p[2] = ridge[i] * (0.8 + 0.2 * std::cos(0.9 * double(j))) + 0.15 * std::sin(1.3 * double(j));
    }
  return s;
}

Surface tube() {
  Surface s;
  s.u = Direction::uniform(3, 12, true);
  s.v = open_direction(3, {0, 0, 0, 1, 0.5, 2, 0, 0, 0}, 0.0);
  s.points = Grid(12, 6, 3);
  const double radius[6] = {1.0, 1.3, 0.8, 0.9, 1.4, 1.1};
  for (Index i = 0; i < 12; ++i)
    for (Index j = 0; j < 6; ++j) {
      const double a = 2 * std::numbers::pi * double(i) / 12;
      double* p = s.points.point(i, j);
      p[0] = 0.9 * double(j);
      p[1] = radius[j] * std::cos(a);
      p[2] = radius[j] * std::sin(a);
    }
  return s;
}

Surface torus() {
  Surface s;
  s.u = Direction::uniform(3, 16, true);
  s.v = Direction::uniform(3, 8, true);
  s.points = Grid(16, 8, 3);
  for (Index i = 0; i < 16; ++i)
    for (Index j = 0; j < 8; ++j) {
      const double a = 2 * std::numbers::pi * double(i) / 16;
      const double b = 2 * std::numbers::pi * double(j) / 8;
      const double r = 2.0 + 0.8 * std::cos(b);
      double* p = s.points.point(i, j);
      p[0] = r * std::cos(a);
      p[1] = r * std::sin(a);
      p[2] = 0.8 * std::sin(b);
    }
  return s;
}

Grid plain_grid() {
  Grid g(10, 6, 3);
  for (Index i = 0; i < 10; ++i)
    for (Index j = 0; j < 6; ++j) {
      double* p = g.point(i, j);
      p[0] = 0.5 * double(i);
      p[1] = 0.5 * double(j);
      p[2] = 0.4 * std::sin(0.7 * double(i)) * std::cos(0.9 * double(j));
    }
  return g;
}

Surface nurbs_cylinder() {
  Surface s;
  // Knots 0,0,0,1,1,2,2,3,3,4,4,4.
  s.u = open_direction(2, {0, 0, 1, 0, 1, 0, 1, 0, 1, 0, 0}, 0.0);
  s.v = open_direction(3, {0, 0, 0, 1, 0, 0, 0}, 0.0);
  const double circle[9][2] = {{1, 0},  {1, 1},   {0, 1},  {-1, 1}, {-1, 0},
                               {-1, -1}, {0, -1}, {1, -1}, {1, 0}};
  s.points = Grid(9, 4, 3);
  s.weights.resize(36);
  for (Index i = 0; i < 9; ++i)
    for (Index j = 0; j < 4; ++j) {
      double* p = s.points.point(i, j);
      p[0] = circle[i][0];
      p[1] = circle[i][1];
      p[2] = 2.0 * double(j) / 3.0;
      s.weights[std::size_t(i * 4 + j)] = i % 2 == 0 ? 1.0 : std::numbers::sqrt2 / 2;
    }
  return s;
}

void write_sample_meshes(const std::string& dir) {
  save_mesh_surface(dir + "/grid-crease.obj", crease_grid());
  save_mesh_surface(dir + "/tube.obj", tube());
  save_mesh_surface(dir + "/torus.off", torus());
  write_mesh(dir + "/plain-grid.obj", grid_to_plain_mesh(plain_grid(), false, false));
  save_mesh_surface(dir + "/nurbs-cylinder.obj", nurbs_cylinder());
}

}  // namespace nurbsub::samples
