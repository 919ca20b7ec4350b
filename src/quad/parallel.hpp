#pragma once
// One way to split a loop among threads, for the quad layer's levels (internal).
#include <algorithm>
#include <system_error>
#include <thread>
#include <vector>

#include "nurbsub/kernel/knots.hpp"

namespace nurbsub {

// Runs body(part, begin, end) over [0, n) split into `parts` ranges, part 0 on the calling
// thread, the others on threads of their own (or on the calling thread when one cannot be
// started). The parts must write disjoint data and not throw.
template <class F>
void for_parts(int parts, Index n, const F& body) {
  parts = std::max(1, parts);
  if (parts == 1) {
    body(0, Index(0), n);
    return;
  }
  std::vector<std::thread> pool;
  int started = 1;
  try {
    for (; started < parts; ++started)
      pool.emplace_back([&body, n, started, parts] {
        body(started, n * started / parts, n * (started + 1) / parts);
      });
  } catch (const std::system_error&) {
    // the parts left over run below
  }
  body(0, Index(0), n / parts);
  for (int i = started; i < parts; ++i) body(i, n * i / parts, n * (i + 1) / parts);
  for (auto& th : pool) th.join();
}

// Runs body(begin, end) over [0, n) split among `threads` threads: one part when n is small
// (under 65536), where starting a thread costs more than it saves.
template <class F>
void parallel_for(int threads, Index n, const F& body) {
  for_parts(n < 65536 ? 1 : threads, n, [&body](int, Index begin, Index end) { body(begin, end); });
}

}  // namespace nurbsub
