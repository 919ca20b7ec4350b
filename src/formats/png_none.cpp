// PNG output in a build without cairo (NURBSUB_WITH_CAIRO off): the call says so.
#include "drawing.hpp"
#include "nurbsub/kernel/errors.hpp"

namespace nurbsub::drawing {

bool png_supported() { return false; }

std::string to_png(const Scene&, int) {
  throw UsageError("this build of nurbsub has no PNG output (it was built without cairo: install "
                   "libcairo2-dev and configure with -DNURBSUB_WITH_CAIRO=ON); write .svg instead");
}

}  // namespace nurbsub::drawing
