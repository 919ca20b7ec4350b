#pragma once
// The one number formatter: the shortest text that reads back as the same double
// (std::to_chars guarantees the round trip), so 0.4 prints as "0.4" and coordinates, weights
// and knot intervals written by any format read back bit for bit.
#include <charconv>
#include <string>

namespace nurbsub {

// Writes x into [first, last) (at least kShortestChars long); returns the end of the text.
inline constexpr int kShortestChars = 32;
inline char* write_shortest(char* first, char* last, double x) {
  return std::to_chars(first, last, x).ptr;
}

inline std::string shortest(double x) {
  char buf[kShortestChars];
  return std::string(buf, write_shortest(buf, buf + sizeof buf, x));
}

}  // namespace nurbsub
