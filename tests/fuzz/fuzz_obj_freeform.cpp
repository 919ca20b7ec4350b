// libFuzzer target: the OBJ free-form reader.
#include <cstdint>
#include <string>

#include "nurbsub/formats/obj_freeform.hpp"
#include "nurbsub/kernel/errors.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace nurbsub;
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    Model m = read_obj_freeform(text, "fuzz.obj");
    if (dimension(m) <= 3) read_obj_freeform(write_obj_freeform(m), "fuzz-again.obj");
  } catch (const InputError&) {
  }
  return 0;
}
