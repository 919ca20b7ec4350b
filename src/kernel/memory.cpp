#include "nurbsub/kernel/memory.hpp"

#include <atomic>
#include <cstdint>
#include <cstdlib>
#include <cstring>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace nurbsub {

namespace {

// -1 until decided: the environment's word, or on.
std::atomic<int> g_huge_pages{-1};

}  // namespace

void set_huge_pages(bool on) { g_huge_pages.store(on ? 1 : 0); }

bool huge_pages() {
  int v = g_huge_pages.load();
  if (v < 0) {
    const char* env = std::getenv("NURBSUB_HUGE_PAGES");
    v = env && std::strcmp(env, "0") == 0 ? 0 : 1;
    int unset = -1;
    g_huge_pages.compare_exchange_strong(unset, v);  // a set_huge_pages in between wins
    v = g_huge_pages.load();
  }
  return v != 0;
}

void advise_huge_pages(void* p, std::size_t bytes) {
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  constexpr std::uintptr_t page = 4096;
  if (p == nullptr || bytes < (std::size_t(8) << 20) || !huge_pages()) return;
  const std::uintptr_t b = (reinterpret_cast<std::uintptr_t>(p) + page - 1) / page * page;
  const std::uintptr_t e = (reinterpret_cast<std::uintptr_t>(p) + bytes) / page * page;
  if (e > b) madvise(reinterpret_cast<void*>(b), e - b, MADV_HUGEPAGE);
#else
  (void)p;
  (void)bytes;
#endif
}

}  // namespace nurbsub
