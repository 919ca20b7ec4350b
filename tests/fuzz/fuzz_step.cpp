// libFuzzer target: the STEP reader (OCCT's parser, then nurbsub's reading of its B-spline
// entities). OCCT reads files by name, so each input goes to a file of this process's own.
// Anything malformed must be an InputError; a model that is read must write to STEP and read
// back (nurbsub's writer gives a file its reader takes).
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <string>

#include "nurbsub/formats/atomic_file.hpp"
#include "nurbsub/formats/cad.hpp"
#include "nurbsub/kernel/errors.hpp"

namespace {
std::string scratch(const char* what) {
  return "/tmp/nurbsub-fuzz-step-" + std::to_string(::getpid()) + "-" + what + ".step";
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace nurbsub;
  if (!cad_available()) return 0;
  const std::string in = scratch("in"), out = scratch("out");
  write_file_atomic(in, std::string_view(reinterpret_cast<const char*>(data), size));
  try {
    const std::vector<CadEntity> list = list_cad_entities(in);
    for (const CadEntity& e : list) {
      if (!e.supported) continue;
      const Model m = read_cad_model(in, e.index);
      if (point_count(m) > 4000) continue;
      if (dimension(m) <= 3) {
        write_cad_model(out, m);
        const Model back = read_cad_model(out);
        if (back.index() != m.index() || point_count(back) != point_count(m)) __builtin_trap();
      }
    }
  } catch (const InputError&) {
  } catch (const ValidationError&) {
  }
  std::remove(in.c_str());
  std::remove(out.c_str());
  return 0;
}
