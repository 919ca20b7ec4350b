// libFuzzer target: the JSON model reader (curves, surfaces and the JSON mesh model). Anything
// malformed must be an InputError; what is accepted must write and read back to the same model,
// and subdivide.
#include <cstdint>
#include <string>

#include "nurbsub/formats/json_mesh.hpp"
#include "nurbsub/formats/json_model.hpp"
#include "nurbsub/kernel/errors.hpp"
#include "nurbsub/quad/quad_level.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace nurbsub;
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    JsonDocument doc = read_json_document(text, "fuzz.json");
    if (doc.mesh) {
      // The JSON mesh model: what is accepted writes and reads back to the same text, and a
      // small mesh subdivides (or is refused with an InputError).
      const std::string again = write_json_mesh(*doc.mesh);
      JsonDocument doc2 = read_json_document(again, "fuzz-again.json");
      if (!doc2.mesh || write_json_mesh(*doc2.mesh) != again) __builtin_trap();
      if (doc.mesh->n_faces() < 500) (void)subdivide_quad_mesh(*doc.mesh, {});
      return 0;
    }
    Model m = std::move(*doc.model);
    const std::string again = write_json_model(m);
    Model m2 = read_json_model(again, "fuzz-again.json");
    if (write_json_model(m2) != again) __builtin_trap();  // round trip is exact
    if (point_count(m) < 2000) {
      SubdivideOptions opt;
      if (is_curve(m)) subdivide(std::get<Curve>(m), opt);
      else subdivide(std::get<Surface>(m), opt);
    }
  } catch (const InputError&) {
  } catch (const ValidationError&) {
  }
  return 0;
}
