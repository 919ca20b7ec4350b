// STEP and IGES in a build without OCCT (NURBSUB_WITH_OCCT off): every call says so.
#include "nurbsub/formats/cad.hpp"
#include "nurbsub/kernel/errors.hpp"

namespace nurbsub {

namespace {
[[noreturn]] void unavailable(const std::string& path) {
  throw UsageError(path + ": this build of nurbsub has no STEP/IGES support (it was built without "
                          "OCCT: install libocct-data-exchange-dev and configure with -DNURBSUB_WITH_OCCT=ON)");
}
}  // namespace

bool cad_available() { return false; }
std::vector<CadEntity> list_cad_entities(const std::string& path, std::optional<CadFormat>) { unavailable(path); }
Model read_cad_model(const std::string& path, int, std::optional<CadFormat>) { unavailable(path); }
void write_cad_model(const std::string& path, const Model&) { unavailable(path); }
std::string cad_text(const Model&, CadFormat, const std::string& name) { unavailable(name); }

}  // namespace nurbsub
