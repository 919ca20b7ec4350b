// libFuzzer target: the PLY mesh reader (ASCII and binary) with knot data, through to the surface
// or quad mesh it describes.
#include "fuzz_mesh_text.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return nurbsub::fuzz::mesh_text_one_input(data, size, nurbsub::parse_ply, "fuzz.ply");
}
