#pragma once
// LeakSanitizer builds (NURBSUB_SANITIZE, the fuzz targets): the third-party libraries behind
// STEP/IGES and PNG keep memory they never free. OCCT 7.6 keeps a few kilobytes after its first
// STEP or IGES use (its data exchange controllers' editors, static tables of its translators);
// fontconfig, which cairo's text uses, keeps its configuration. They are not nurbsub's leaks, and
// would fail every sanitized run that writes STEP, IGES or PNG, so LeakSanitizer is told not to
// report allocations made inside those libraries (lsan_suppressions.cpp defines LeakSanitizer's
// __lsan_default_suppressions hook). The price: memory that nurbsub code obtains through their
// allocators and leaks would go unreported too; nurbsub holds OCCT objects only in Handles and
// locals, cairo's in unique_ptrs.

namespace nurbsub {

// Does nothing; calling it from the code that uses those libraries links the hook's object file
// into every program that uses them (a static library's member is linked only when referenced).
void keep_lsan_suppressions();

}  // namespace nurbsub
