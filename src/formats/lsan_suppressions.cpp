// See lsan_suppressions.hpp.
#include "lsan_suppressions.hpp"

#if defined(__SANITIZE_ADDRESS__)
#define NURBSUB_LSAN_HOOK 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define NURBSUB_LSAN_HOOK 1
#endif
#endif

#ifdef NURBSUB_LSAN_HOOK
// LeakSanitizer reads this at start-up: one `leak:PATTERN` a line, matched against the modules of
// an allocation's stack.
extern "C" const char* __lsan_default_suppressions() {
  return "leak:libTKernel.so\n"
         "leak:libTKMath.so\n"
         "leak:libTKG3d.so\n"
         "leak:libTKGeomBase.so\n"
         "leak:libTKBRep.so\n"
         "leak:libTKTopAlgo.so\n"
         "leak:libTKShHealing.so\n"
         "leak:libTKXSBase.so\n"
         "leak:libTKSTEP.so\n"
         "leak:libTKSTEPBase.so\n"
         "leak:libTKSTEPAttr.so\n"
         "leak:libTKSTEP209.so\n"
         "leak:libTKIGES.so\n"
         "leak:libfontconfig.so\n";
}
// Without this LeakSanitizer lists the suppressions it used on stderr at exit, which would add
// lines to every sanitized command's output.
extern "C" const char* __lsan_default_options() { return "print_suppressions=0"; }
#endif

namespace nurbsub {

void keep_lsan_suppressions() {}

}  // namespace nurbsub
