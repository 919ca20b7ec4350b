#pragma once
// Mesh files, by extension (case-insensitive):
// - .obj, .off: own reader and writer (shortest round-trip numbers, so coordinates and intervals
//   read back bit-exact); knot data in a "# nurbsub-knots {JSON}" comment line, after the last
//   face (docs/formats-mesh.md).
// - .om: OpenMesh's native format (version 2.2, as OpenMesh 9 writes it), read and written by
//   own code (mesh_om.hpp; files of older versions go through OpenMesh's reader, in a child
//   process); the knot data are persistent properties.
// - .ply: for viewers (x, y, z as double, faces as `list uchar int`, binary little-endian by
//   default), knot data in a "comment nurbsub-knots {JSON}" header line; own reader (ASCII and
//   binary), as OpenMesh's PLY reader goes through single precision.
#include <cstdio>
#include <string>
#include <string_view>

#include "nurbsub/mesh/knot_properties.hpp"

namespace nurbsub {

enum class MeshFormat { obj, off, om, ply };

// The format named by the path's extension; UsageError for any other.
MeshFormat mesh_format(const std::string& path);

// Reads a mesh with its knot properties. IoError if the file cannot be read, InputError
// ("path:line: ...") if it is malformed.
Mesh read_mesh(const std::string& path);

// Writes atomically: to a temporary file in the same directory, renamed over `path` once
// complete (removed on failure). IoError if it cannot be written.
void write_mesh(const std::string& path, const Mesh& mesh);

// Writers to an open stream (for atomic writes by the caller). The mesh must have no deleted
// elements. IoError if writing fails. `grid`, if given, is the mesh's grid (as for
// encode_knot_comment), so that the knot comment is encoded without recovering it.
void write_mesh_obj(std::FILE* out, const Mesh& mesh, const GridTopology* grid = nullptr);
void write_mesh_off(std::FILE* out, const Mesh& mesh, const GridTopology* grid = nullptr);
void write_mesh_ply(std::FILE* out, const Mesh& mesh, bool binary = true,
                    const GridTopology* grid = nullptr);
void write_mesh_om(std::FILE* out, const Mesh& mesh);
void write_mesh(std::FILE* out, MeshFormat format, const Mesh& mesh,
                const GridTopology* grid = nullptr);

// A grid surface from a mesh file: read_mesh then mesh_to_surface, errors naming the file and
// the line (OBJ, OFF, ASCII PLY) or the element (.om, binary PLY) at fault.
Surface load_mesh_surface(const std::string& path, const MeshDefaults& defaults = {});

// surface_to_mesh then write_mesh.
void save_mesh_surface(const std::string& path, const Surface& s);

}  // namespace nurbsub
