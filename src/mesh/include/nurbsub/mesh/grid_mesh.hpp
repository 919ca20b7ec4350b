#pragma once
// Recovering the rows and columns of a structured quad grid from mesh connectivity alone:
// an open rectangle (a disk), a tube (an annulus, periodic in one direction) or a torus
// (periodic in both). Geometry is never looked at.
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "nurbsub/kernel/errors.hpp"
#include "nurbsub/kernel/knots.hpp"
#include "nurbsub/mesh/mesh_types.hpp"
#include "nurbsub/surface/surface.hpp"

namespace nurbsub {

// An input error about one element of a mesh. File readers catch it to add the file name and
// the line that defines the element; it is an InputError everywhere else.
struct MeshElementError : InputError {
  enum class Element { vertex, face };
  MeshElementError(Element e, int element_index, const std::string& what)
      : InputError(what), element(e), index(element_index) {}
  Element element;
  int index;
};

// Which vertices are grid nodes (0, 0) and (1, 0) (vertex indices). Together with the faces'
// winding this fixes the u/v assignment and, for periodic directions, the seam.
struct GridOrientation {
  int origin = -1;  // vertex of node (0, 0)
  int u_next = -1;  // vertex of node (1, 0)
  bool operator==(const GridOrientation&) const = default;
};

struct GridTopology {
  Index nu = 0, nv = 0;
  bool periodic_u = false, periodic_v = false;
  // True when every face reads (i,j), (i+1,j), (i+1,j+1), (i,j+1) in the mesh's winding, i.e.
  // face normals point along du x dv; false when the faces run the other way round.
  bool faces_follow_uv = true;
  // Vertex of each grid node, row-major (j fastest); each periodic node appears once. Empty for
  // a mesh made by build_grid_mesh, whose node (i, j) is vertex i * nv + j.
  std::vector<Mesh::VertexHandle> nodes;
  // The edge from node (i, j) to (i + 1, j) (i < cells_u()) and from (i, j) to (i, j + 1)
  // (j < cells_v()), at i * nv + j; empty when the layout of build_grid_mesh gives them.
  std::vector<Mesh::EdgeHandle> u_edges, v_edges;

  Mesh::VertexHandle node(Index i, Index j) const {
    return nodes.empty() ? Mesh::VertexHandle(int(i * nv + j)) : nodes[std::size_t(i * nv + j)];
  }
  Mesh::EdgeHandle u_edge(Index i, Index j) const {
    return u_edges.empty() ? Mesh::EdgeHandle(int(row_start(i) + 2 * j))
                           : u_edges[std::size_t(i * nv + j)];
  }
  Mesh::EdgeHandle v_edge(Index i, Index j) const {
    if (!v_edges.empty()) return v_edges[std::size_t(i * nv + j)];
    return Mesh::EdgeHandle(int(row_start(i) + (i < cells_u() ? 2 * j + 1 : j)));
  }
  // Number of quads along u and along v.
  Index cells_u() const { return periodic_u ? nu : nu - 1; }
  Index cells_v() const { return periodic_v ? nv : nv - 1; }
  GridOrientation orientation() const {
    return {node(0, 0).idx(), node(1, 0).idx()};
  }

 private:
  // build_grid_mesh numbers the edges row by row, u and v edges of a node side by side.
  Index row_start(Index i) const { return i * (nv + cells_v()); }
};

// A new mesh on the grid's points, connectivity written directly (no add_face): vertex
// i * nv + j is point (i, j) (missing coordinates are zero), faces (i,j), (i+1,j), (i+1,j+1),
// (i,j+1) ordered by i then j, wrapping around in periodic directions. `topology`, if given,
// receives the grid (nodes and edges by formula). `add_properties`, if given, adds properties
// to the empty mesh, so that they are allocated with the mesh's own arrays (huge pages; set
// their values afterwards). Throws InputError for more than 3 coordinates, fewer than 2 points
// in an open direction or fewer than 3 in a periodic one.
Mesh build_grid_mesh(const Grid& points, bool periodic_u, bool periodic_v,
                     GridTopology* topology = nullptr,
                     const std::function<void(Mesh&)>& add_properties = {});

// The same, its nu x nv points written by `write_points` straight into the mesh's points array
// (3 doubles per point, row-major), e.g. by apply_tensor_into.
Mesh build_grid_mesh(Index nu, Index nv, bool periodic_u, bool periodic_v,
                     const std::function<void(GridView)>& write_points,
                     GridTopology* topology = nullptr,
                     const std::function<void(Mesh&)>& add_properties = {});

// Recovers the grid. Without a hint the choice is canonical (it only depends on vertex indices
// and the faces' winding):
// - rectangle: node (0, 0) is the corner (valence-2 vertex) of lowest index and node (1, 0) the
//   vertex after it in its face, so faces read (i,j), (i+1,j), (i+1,j+1), (i,j+1);
// - tube: u is the periodic direction; node (0, 0) is the boundary vertex of lowest index and
//   node (1, 0) its boundary neighbour for which the faces read as above;
// - torus: node (0, 0) is vertex 0, node (0, 1) its neighbour of lowest index, and node (1, 0)
//   follows from the winding as above.
// With a hint, nodes (0, 0) and (1, 0) are the given vertices; node (0, 1) comes from the face on
// the halfedge (0,0) -> (1,0) if it has one, else from the face on the opposite halfedge.
// Throws MeshElementError naming the face or vertex when the mesh is not one structured grid
// (a non-quad face, an extraordinary vertex, a hole, several components, an isolated or
// non-manifold vertex, grid lines that do not close up), InputError for a bad hint.
// How much of a mesh's halfedge links recover_grid checks before it follows them.
enum class LinkCheck {
  full,     // all of them: OpenMesh's .om reader trusts the file, which may hold anything
  trusted,  // none: the mesh was just built with add_face or by this library (consistent by
            // construction); element counts, valences and the grid itself are still checked
};

// Checks every halfedge link of a mesh OpenMesh did not build (a .om file's connectivity, read
// as it is stored) before any circulator follows them: handles in range, no edge from a vertex
// to itself, each halfedge's successor starting where it ends, in the same face and with it as
// its predecessor, each face's loop and each vertex's fan of outgoing halfedges closing up
// over all of them, vertex and face halfedges their own. Throws InputError naming the
// halfedge, vertex or face.
void check_links(const Mesh& mesh);

GridTopology recover_grid(const Mesh& mesh, std::optional<GridOrientation> hint = std::nullopt,
                          LinkCheck links = LinkCheck::full);

// The face whose corners include a, b (an edge) and c; invalid if there is none.
Mesh::FaceHandle face_with(const Mesh& mesh, Mesh::VertexHandle a, Mesh::VertexHandle b,
                           Mesh::VertexHandle c);

}  // namespace nurbsub
