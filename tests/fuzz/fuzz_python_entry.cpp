// libFuzzer target: the C++ path of the Python module's subdivide_mesh and write_mesh
// (python/src/mesh.cpp), on (points, faces, intervals, degree, levels) decoded from the bytes:
// the face-list checks (mesh_from_polygons, the JSON mesh reader's builder), the choice of path
// (mesh_path), the pipeline's resource check (check_resources), and the level of either path
// (subdivide_quad_mesh after check_quad_input, or set_knot_data and subdivide_mesh). Points may
// be non-finite, faces may repeat vertices, index out of range (negative too), be empty or short,
// fan out or duplicate each other; intervals may be zero, negative or non-finite. Anything
// refused must be one of the library's errors (nurbsub::Error); a result must have finite points.
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <vector>

#include "nurbsub/kernel/errors.hpp"
#include "nurbsub/mesh/knot_properties.hpp"
#include "nurbsub/quad/quad_level.hpp"
#include "nurbsub/quad/quad_mesh.hpp"
#include "nurbsub/resources/resources.hpp"

namespace {

struct Bytes {
  const std::uint8_t* data;
  std::size_t size, at = 0;
  unsigned next() { return at < size ? data[at++] : 0u; }
};

double coordinate(unsigned b) {
  if (b == 0xff) return std::numeric_limits<double>::quiet_NaN();
  if (b == 0xfe) return std::numeric_limits<double>::infinity();
  return (double(b) - 128.0) / 16.0;
}

double interval(unsigned b) {
  switch (b) {
    case 0: return 0.0;
    case 1: return -1.0;
    case 2: return std::numeric_limits<double>::quiet_NaN();
    case 3: return std::numeric_limits<double>::infinity();
    default: return double(b) / 32.0;
  }
}

void require_finite(const nurbsub::Mesh& m) {
  for (auto v : m.vertices())
    for (int c = 0; c < 3; ++c)
      if (!std::isfinite(m.point(v)[c])) std::abort();
}

// The quad-mesh path: one interval per strip (as set_interval_rows sets them).
void quad_path(nurbsub::Document& doc, Bytes& in, int degree, int levels, bool intervals) {
  using namespace nurbsub;
  Mesh& mesh = *std::get<MeshPtr>(doc.content);
  if (intervals) {
    const Strips strips = find_strips(topology_from_mesh(mesh));
    std::vector<double> per_strip(std::size_t(strips.count));
    for (double& h : per_strip) h = interval(in.next());
    std::vector<double> per_edge(mesh.n_edges());
    for (std::size_t e = 0; e < per_edge.size(); ++e) per_edge[e] = per_strip[std::size_t(strips.of_edge[e])];
    set_edge_intervals(mesh, per_edge);
  }
  QuadOptions opt;
  opt.levels = levels;
  opt.degree = degree;
  MeshDefaults defaults;
  defaults.degree_u = defaults.degree_v = degree;
  check_quad_input(doc, defaults);
  check_resources(doc, levels, 2e4, defaults, MeshPath::quad);
  require_finite(subdivide_quad_mesh(mesh, opt));
}

// The grid path: the grid's full interval vectors, then the mesh layer's levels.
void grid_path(nurbsub::Document& doc, Bytes& in, int degree, int levels, bool intervals) {
  using namespace nurbsub;
  Mesh& mesh = *std::get<MeshPtr>(doc.content);
  const GridTopology grid = *doc.grid;
  Direction u = Direction::uniform(degree, grid.nu, grid.periodic_u, true);
  Direction v = Direction::uniform(degree, grid.nv, grid.periodic_v, true);
  if (intervals)
    for (Direction* d : {&u, &v})
      for (double& h : d->intervals) h = interval(in.next());
  validate(u, "intervals along u");
  validate(v, "intervals along v");
  set_knot_data(mesh, grid, u, v, {});
  doc.grid.reset();
  MeshDefaults defaults;
  defaults.degree_u = defaults.degree_v = degree;
  check_resources(doc, levels, 2e4, defaults, MeshPath::grid);
  SubdivideOptions opt;
  opt.levels = levels;
  require_finite(subdivide_mesh(mesh, opt, defaults));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace nurbsub;
  Bytes in{data, size};
  const unsigned head = in.next();
  const int degree = 1 + int(head % 7), levels = int((head >> 3) % 4);
  const bool intervals = (head & 0x80) != 0;
  const int n = int(in.next() % 24);
  std::vector<std::array<double, 3>> points(static_cast<std::size_t>(n));
  for (auto& p : points)
    for (double& x : p) x = coordinate(in.next());
  std::vector<std::vector<int>> faces(in.next() % 24);
  for (auto& f : faces) {
    f.resize(in.next() % 7);
    for (int& c : f) c = int(in.next() % unsigned(n + 4)) - 2;  // -2 .. n + 1
  }
  try {
    Document doc{Format::om, MeshPtr(new Mesh(mesh_from_polygons(points, faces))), "fuzz"};
    MeshDefaults defaults;
    defaults.degree_u = defaults.degree_v = degree;
    if (mesh_path(doc, defaults) == MeshPath::quad)
      quad_path(doc, in, degree, levels, intervals);
    else
      grid_path(doc, in, degree, levels, intervals);
  } catch (const Error&) {
    // refused with one of the library's messages
  }
  return 0;
}
