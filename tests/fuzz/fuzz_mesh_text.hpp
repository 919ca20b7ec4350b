#pragma once
// The body of the OBJ, OFF and PLY mesh fuzz targets: parse, build the mesh, recover the surface with
// its knot data (or, for quad knot data and meshes that are not grids, encode the knot data
// again and take the quad-mesh path), and subdivide it when small. Anything malformed must be an
// InputError.
#include <cstdint>
#include <string>
#include <string_view>

#include "nurbsub/kernel/errors.hpp"
#include "nurbsub/formats/knot_codec.hpp"
#include "nurbsub/mesh/knot_properties.hpp"
#include "nurbsub/quad/quad_level.hpp"
#include "formats/mesh_text.hpp"

namespace nurbsub::fuzz {

template <class Parse>
int mesh_text_one_input(const std::uint8_t* data, std::size_t size, Parse parse, const std::string& name) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    MeshText soup = parse(text, name);
    Mesh mesh = build_mesh(soup, name);
    if (knot_kind(mesh) == KnotKind::quad) {
      // Quad knot data: it encodes again (or is refused), and a small mesh subdivides.
      (void)encode_knot_comment(mesh);
      if (mesh.n_faces() < 500) (void)subdivide_quad_mesh(mesh, {});
      return 0;
    }
    try {
      Surface s = mesh_to_surface(mesh);
      if (s.points.nu * s.points.nv < 4000) subdivide(s);
    } catch (const InputError&) {
      // Not a grid: the quad-mesh path takes it or refuses it.
      if (mesh.n_faces() < 500) (void)subdivide_quad_mesh(mesh, {});
    }
  } catch (const InputError&) {
  }
  return 0;
}

}  // namespace nurbsub::fuzz
