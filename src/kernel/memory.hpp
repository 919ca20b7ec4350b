#pragma once
// Memory advice for large arrays that are about to be written in full.
#include <cstddef>

namespace nurbsub {

// Asks for transparent huge pages on [p, p + bytes) where the system gives them on request
// (Linux with THP in "madvise" mode), so that first touching the memory costs one page fault
// per 2 MB instead of one per 4 KB (on the reference machine that makes a first touch about 4x
// cheaper, and freeing it too). Only worth it for memory not yet touched; ranges under 8 MB are
// left alone. Never fails: without the facility it does nothing.
void advise_huge_pages(void* p, std::size_t bytes);

}  // namespace nurbsub
