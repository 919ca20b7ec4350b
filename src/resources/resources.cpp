#include "nurbsub/resources/resources.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <sstream>

#include "nurbsub/formats/knot_codec.hpp"
#include "nurbsub/kernel/errors.hpp"
#include "nurbsub/mesh/sharp_features.hpp"
#include "nurbsub/quad/quad_mesh.hpp"

namespace nurbsub {

namespace {

double available_memory_bytes() {
  const long pages = sysconf(_SC_AVPHYS_PAGES), page = sysconf(_SC_PAGESIZE);
  return pages > 0 && page > 0 ? double(pages) * double(page) : 8e9;
}

// OpenMesh holds about 200 bytes per vertex of a quad mesh (points, connectivity, status and the
// knot properties); the kernels keep about three arrays of homogeneous points besides.
constexpr double kMeshBytesPerVertex = 200;

// The quad-mesh path's scratch besides the meshes, per output point: a closed mesh's planned
// levels keep two stage buffers of homogeneous points and the level's flat 32-bit topology
// (about 100 bytes); a level with boundary or zero intervals (the charted level) plans whole
// rows (a bound: the 400,000-point cup of docs/quad-meshes.md peaks at 216 MB in all).
constexpr double kQuadBytesPerPoint = 100;
constexpr double kChartedBytesPerPoint = 600;

// `degree`: of the quad-mesh path (odd: F + chi points, even: the dual's F); 0 when unknown
// (then the larger).
ResourceEstimate estimate(const Document& input, int levels, std::optional<MeshPath> path, int degree) {
  ResourceEstimate e;
  const double growth = std::ldexp(1.0, levels);
  if (input.is_curve()) {
    const Curve& c = std::get<Curve>(input.content);
    e.points = double(c.points.count + c.knots.degree) * growth;
    e.bytes = e.points * 8 * (c.points.dim + 1) * 3;
  } else if (input.is_surface()) {
    const Surface& s = std::get<Surface>(input.content);
    e.points = double(s.points.nu + s.u.degree) * double(s.points.nv + s.v.degree) * growth * growth;
    e.bytes = e.points * (8 * (s.points.dim + 1) * 3 + kMeshBytesPerVertex);
  } else if (path == MeshPath::quad) {
    // The first level makes a quad of every corner of every face (as many as the halfedges
    // with a face), each later one four of every quad; a closed quad mesh has F + chi vertices
    // (V - E + F = chi and E = 2 F); the even-degree dual mesh has one per quad of the last
    // refinement, as many as the odd degree's faces.
    // With a boundary of B edges a quad mesh has F + chi + B / 2 vertices (4 F = 2 E - B), B
    // doubling each level: an upper bound there, as strips of interval 0 are not split.
    const Mesh& m = input.mesh();
    double corners = 0, boundary = 0;
    for (auto f : m.faces()) corners += double(m.valence(f));
    for (auto edge : m.edges()) boundary += m.is_boundary(edge) ? 1.0 : 0.0;
    const double chi = double(m.n_vertices()) - double(m.n_edges()) + double(m.n_faces());
    const double faces = levels == 0 ? double(m.n_faces()) : corners * std::ldexp(1.0, 2 * (levels - 1));
    const double odd = faces + chi + boundary * std::ldexp(1.0, levels) / 2, even = faces;
    e.points = levels == 0 ? double(m.n_vertices())
               : degree == 0 ? std::max(odd, even)
                             : degree % 2 == 1 ? odd : even;
    const std::vector<double> intervals = edge_intervals(m);
    const bool charted = boundary > 0 || std::find(intervals.begin(), intervals.end(), 0.0) != intervals.end();
    e.bytes = e.points * (8 * 3 + kMeshBytesPerVertex + (charted ? kChartedBytesPerPoint : kQuadBytesPerPoint)) +
              double(m.n_vertices()) * kMeshBytesPerVertex;
  } else {
    // Each level splits every quad into four: about four times the vertices.
    const Mesh& m = input.mesh();
    e.points = double(m.n_vertices() + m.n_faces() + m.n_edges()) * growth * growth / 4 +
               double(m.n_vertices());
    e.bytes = e.points * (8 * 3 + kMeshBytesPerVertex) + double(m.n_vertices()) * kMeshBytesPerVertex;
  }
  return e;
}

void check(const Document& input, int levels, std::optional<double> max_points,
           const MeshDefaults& defaults, std::optional<MeshPath> path, const std::string& limit_name) {
  if (levels < 0) throw UsageError("the number of levels must be 0 or more");
  const int degree =
      path == MeshPath::quad ? quad_degree(input.mesh(), defaults) : 0;
  const ResourceEstimate e = estimate(input, levels, path, degree);
  const double memory = available_memory_bytes();
  const double bytes_per_point = e.points > 0 ? e.bytes / e.points : 1;
  const double limit = max_points ? *max_points : memory / bytes_per_point;
  if (e.points <= limit) return;
  std::ostringstream msg;
  msg.precision(3);
  msg << levels << " level" << (levels == 1 ? "" : "s") << " would make about " << e.points
      << " control points (about " << e.bytes / 1e9 << " GB), above the limit of " << limit << " points";
  if (!max_points) msg << " set from the available memory (" << memory / 1e9 << " GB)";
  msg << "; use " << limit_name << " to change it";
  throw ResourceError(msg.str());
}


}  // namespace

namespace {

// mesh_path; `grid`, when given, receives the grid of a mesh without knot data that is one;
// `known`: that grid, when the reader found it already.
MeshPath path_of(const Mesh& m, const MeshDefaults& defaults, std::shared_ptr<const GridTopology>* grid,
                 const std::shared_ptr<const GridTopology>& known = nullptr) {
  switch (knot_kind(m)) {
    case KnotKind::grid:
      return MeshPath::grid;
    case KnotKind::quad:
      return MeshPath::quad;
    case KnotKind::none:
      break;
  }
  // Sharp edges or corners: the quad-mesh path's crease rules (the grid path has none).
  if (read_sharp_features(m).any_sharp()) return MeshPath::quad;
  // An open mesh under a rule other than clamped: the quad-mesh path (the grid path clamps).
  bool boundary = false;
  for (auto e : m.edges())
    if (m.is_boundary(e)) {
      boundary = true;
      break;
    }
  if (boundary && default_boundary_rule(m, defaults) != BoundaryRule::clamped) return MeshPath::quad;
  if (known) return MeshPath::grid;
  // Without knot data: a grid has quads only, valence 4 inside and at most 3 on the boundary
  // (one pass through the halfedge arrays, in memory order), and is one structured grid, which
  // recover_grid decides (a closed mesh of valence 4 can be a torus whose rows do not close).
  std::vector<std::uint8_t> sides(m.n_faces(), 0), edges(m.n_vertices(), 0), open(m.n_vertices(), 0);
  for (std::size_t h = 0; h < m.n_halfedges(); ++h) {
    const Mesh::HalfedgeHandle hh{int(h)};
    const auto f = m.face_handle(hh);
    const auto v = std::size_t(m.to_vertex_handle(hh).idx());
    if (f.is_valid()) {
      auto& n = sides[std::size_t(f.idx())];
      if (++n > 4) return MeshPath::quad;
    } else {
      open[v] = 1;
    }
    if (++edges[v] > 4) return MeshPath::quad;  // (each edge counts once at each end)
  }
  for (std::uint8_t n : sides)
    if (n != 4) return MeshPath::quad;
  for (std::size_t v = 0; v < edges.size(); ++v)
    if (open[v] ? edges[v] > 3 : edges[v] != 4) return MeshPath::quad;
  try {
    GridTopology g = recover_grid(m);
    if (grid) *grid = std::make_shared<const GridTopology>(std::move(g));
  } catch (const InputError&) {
    return MeshPath::quad;
  }
  return MeshPath::grid;
}

}  // namespace

BoundaryRule default_boundary_rule(const Mesh& mesh, const MeshDefaults& defaults) {
  const int degree = stored_degree(mesh) ? *stored_degree(mesh)
                     : defaults.degree_u == defaults.degree_v ? defaults.degree_u
                                                               : 0;
  return boundary_rule_of(mesh, defaults.boundary, degree);
}

MeshPath mesh_path(const Mesh& m, const MeshDefaults& defaults) { return path_of(m, defaults, nullptr); }

MeshPath mesh_path(Document& doc, const MeshDefaults& defaults) {
  if (doc.grid && knot_kind(doc.mesh()) != KnotKind::none) return MeshPath::grid;
  return path_of(doc.mesh(), defaults, &doc.grid, doc.grid);
}

void check_quad_input(const Document& input, const MeshDefaults& defaults) {
  const Mesh& m = input.mesh();
  // Under edge-only and edge-and-corner the boundary is a crease, and the level takes an
  // extraordinary vertex on it (degree 3) or names what it refuses.
  if (default_boundary_rule(m, defaults) != BoundaryRule::clamped) return;
  // Clamped: an extraordinary vertex on the boundary (a boundary vertex of a quad mesh is
  // regular with 3 edges, or 2 at a corner): named before any work. Extraordinary vertices near
  // the boundary are refused by the level itself, which knows how far its stencils reach.
  for (auto v : m.vertices())
    if (m.is_boundary(v) && m.valence(v) > 3) {
      std::ostringstream msg;
      msg << input.source << ": vertex " << v.idx() << " is extraordinary (" << m.valence(v)
          << " edges) and on the boundary: extraordinary vertices on a boundary are not "
             "covered by the published rules (see docs/quad-meshes.md)";
      if (knot_kind(m) == KnotKind::none) {
        try {
          (void)recover_grid(m);
        } catch (const InputError& g) {
          msg << "; nor is the mesh a structured grid (" << located(input, g).what() << ")";
        }
      }
      throw InputError(msg.str());
    }
}

int quad_degree(const Mesh& mesh, const MeshDefaults& defaults) {
  if (const std::optional<int> d = stored_degree(mesh)) return *d;
  if (defaults.degree_u != defaults.degree_v)
    throw UsageError("a mesh that is not a grid has one degree, not " + std::to_string(defaults.degree_u) +
                     " x " + std::to_string(defaults.degree_v) + " (use --degree)");
  return defaults.degree_u;
}

ResourceEstimate estimate_resources(const Document& input, int levels, const MeshDefaults& defaults) {
  // A mesh for the quad-mesh path: its own degree, else the defaults'.
  std::optional<MeshPath> path;
  if (input.is_mesh()) path = mesh_path(input.mesh(), defaults);
  return estimate(input, levels, path, path == MeshPath::quad ? quad_degree(input.mesh(), defaults) : 0);
}

void check_resources(const Document& input, int levels, std::optional<double> max_points,
                     const MeshDefaults& defaults, std::optional<MeshPath> path,
                     const std::string& limit_name) {
  if (input.is_mesh() && !path) path = mesh_path(input.mesh(), defaults);
  check(input, levels, max_points, defaults, path, limit_name);
}

}  // namespace nurbsub
