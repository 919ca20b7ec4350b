#pragma once
// Memory advice for large arrays that are about to be written in full.
#include <cstddef>
#include <vector>

namespace nurbsub {

// Asks for transparent huge pages on [p, p + bytes) where the system gives them on request
// (Linux with THP in "madvise" mode), so that first touching the memory costs one page fault
// per 2 MB instead of one per 4 KB. Only worth it for memory not yet touched; ranges under 8 MB
// are left alone. Never fails: without the facility, or with the advice turned off, it does
// nothing.
void advise_huge_pages(void* p, std::size_t bytes);

// Room for n elements in an empty vector, advised as above: for a large array that is written
// in full right after (by push_back, assign or resize).
template <class T>
void reserve_huge(std::vector<T>& v, std::size_t n) {
  v.clear();
  v.reserve(n);
  advise_huge_pages(v.data(), n * sizeof(T));
}

// Whether advise_huge_pages gives its advice: on by default, NURBSUB_HUGE_PAGES=0 (or 1) in
// the environment sets the default, set_huge_pages overrides both. Why it is a choice
// (docs/performance.md, "Huge pages on this machine"): in a process that frees and reuses large
// arrays, huge pages make their first touch several times cheaper; but on a virtual machine that
// hands freed memory back to its host, huge pages fresh from the system are several times dearer
// to touch than ordinary pages, so a one-shot process is faster without them (the CLI turns them
// off unless asked).
void set_huge_pages(bool on);
bool huge_pages();

}  // namespace nurbsub
