#pragma once
// OpenMesh's .om format, version 2.2 (the one OpenMesh 9 writes), read and written here
// (internal to the mesh layer). OpenMesh's own code goes element by element through streams
// and asserts on damaged files; this moves each chunk's array in one piece, checks every
// count, size and index instead, and reads the file once.
//
// The layout (OpenMesh's OMFormat.hh): a 16-byte header ("OM", mesh kind, version, then the
// vertex, face and edge counts as uint32), then chunks, each a 16-bit chunk header (entity,
// type, scalar kind, dimension, integer size) and its data, up to a sentinel chunk. Topology is
// stored as it is in memory: per halfedge its next halfedge, to-vertex and face; per vertex
// and face its halfedge; integers as 8, 16 or 32 bits, whatever the edge count needs. Named
// properties ("custom" chunks) carry their name, their type's name and their byte count.
#include <cstdio>
#include <string>

#include "nurbsub/mesh/mesh_types.hpp"

namespace nurbsub {

// Writes the same bytes as OpenMesh::IO::write_mesh(m, ".om") with default options: points,
// topology, then every persistent named property (vertex, face, edge, halfedge, mesh, in the
// mesh's order; names like "v:points" are OpenMesh's own and skipped). The mesh must be
// compact. IoError if writing fails.
void write_om_chunks(std::FILE* out, const Mesh& m);

enum class OmRead { done, unsupported };

// Reads a .om file into `out`, a fresh mesh: the same mesh OpenMesh's reader gives (handles,
// connectivity, points), with the nurbsub properties persistent and other named properties
// of types OpenMesh knows created as OpenMesh does; normals, colours, texture coordinates and
// status are passed over, as OpenMesh's reader does unless asked for them. Returns
// `unsupported`, with `out` to be discarded, for versions before 2.2, which it leaves to
// OpenMesh's reader (once their counts are found to fit the file's size). Throws InputError
// ("path: ...") for a file that is not a .om file, is newer, truncated or inconsistent
// (sizes, counts, indices out of range, a chunk missing, twice or of unknown kind, no end
// marker), IoError if it cannot be read. Links between elements are in range, but whether
// they fit together is for check_links (grid_mesh.hpp), which read_mesh runs on the result.
OmRead read_om_chunks(const std::string& path, Mesh& out);

}  // namespace nurbsub
