// libFuzzer target: the JSON model reader. Anything malformed must be an InputError; what is
// accepted must write and read back to the same model, and subdivide.
#include <cstdint>
#include <string>

#include "nurbsub/formats/json_model.hpp"
#include "nurbsub/kernel/errors.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace nurbsub;
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    Model m = read_json_model(text, "fuzz.json");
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
