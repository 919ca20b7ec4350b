#pragma once
// The mesh of a polygon soup with its connectivity written directly (internal to the mesh
// layer): one pass pairs the directed edges, one checks every vertex's fan, one writes
// OpenMesh's arrays. Much faster than one add_face per face, for the soups it takes. Also the
// mesh builders' shared helpers: sizing a fresh mesh, silencing OpenMesh's error stream.
#include <bit>
#include <cstddef>
#include <vector>

#include <OpenMesh/Core/System/omstream.hh>

#include "nurbsub/kernel/knots.hpp"
#include "nurbsub/mesh/mesh_types.hpp"

namespace nurbsub {

// Fills `out`, a fresh mesh, with the soup's mesh: vertex k at points[k], face f on
// corners[face_starts[f] .. face_starts[f + 1]) (so face_starts has one entry more than there
// are faces, the first 0 and the last corners.size()); the points are moved into it (`points`
// is left empty) when it returns true. The result is the very mesh that
// adding the vertices and then the faces one by one in order with add_face gives: same vertex
// and face handles, same edge and halfedge numbering, same halfedge of every vertex and face,
// isolated vertices left without a halfedge.
//
// It only takes soups that make a manifold, consistently oriented mesh, and returns false,
// leaving `out` untouched, for anything else: a face with fewer than 3 corners or a repeated
// vertex, a vertex index out of range, a directed edge used twice (an edge with three or more
// faces, or two faces whose orientations disagree), a vertex whose faces do not form one
// single fan (a closed one, or an open one with one boundary gap), two faces on the same
// vertices, sizes beyond OpenMesh's int handles. The caller then builds the mesh face by face,
// which reports the fault (or accepts what add_face accepts beyond this); `points` is then
// untouched too.
// Sizes a fresh mesh's arrays, and those of the properties it already has, to these counts,
// asking for huge pages before any of them is first touched: on a large mesh the first touch
// of its memory is most of the cost of building it.
void size_fresh_mesh(Mesh& m, std::size_t n_vertices, std::size_t n_edges, std::size_t n_faces);
// The same, with the edge property `name` (doubles, made if the mesh has none) holding
// `values`, one per edge, moved in: written once, where sizing the property with the mesh would
// first write its default value on every edge.
void size_fresh_mesh(Mesh& m, std::size_t n_vertices, std::size_t n_edges, std::size_t n_faces,
                     const char* name, std::vector<double>&& values);

bool build_manifold_mesh(std::vector<Mesh::Point>& points, const std::vector<Index>& face_starts,
                         const std::vector<int>& corners, Mesh& out);

// All the links of one halfedge (handle indices, -1 for none), for builders that know every
// link by formula and write the halfedges in memory order: set_next_halfedge_handle also
// writes the next halfedge's prev link, which lies elsewhere in a large mesh.
struct HalfedgeLinks {
  int face, vertex, next, prev;  // its face, the vertex it points to, the next and previous in its face
};

// True when OpenMesh stores a halfedge as HalfedgeLinks does (checked through its own accessors,
// once); set_halfedge_links needs it.
bool halfedge_links_match_openmesh();

// Writes halfedge h's four links in one store.
inline void set_halfedge_links(Mesh& m, Mesh::HalfedgeHandle h, const HalfedgeLinks& links) {
  m.halfedge(h) = std::bit_cast<Mesh::Halfedge>(links);
}

// OpenMesh's error stream silenced for a scope, its state restored on every exit: OpenMesh
// reports there what our own messages say better (a failed add_face), or what is no error for
// us (a property type it cannot create).
class QuietOpenMeshErrors {
 public:
  QuietOpenMeshErrors() : was_enabled_(omerr().is_enabled()) { omerr().disable(); }
  ~QuietOpenMeshErrors() {
    if (was_enabled_) omerr().enable();
  }
  QuietOpenMeshErrors(const QuietOpenMeshErrors&) = delete;
  QuietOpenMeshErrors& operator=(const QuietOpenMeshErrors&) = delete;

 private:
  bool was_enabled_;
};

}  // namespace nurbsub
