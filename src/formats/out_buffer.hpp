#pragma once
// Output through one big buffer (internal to the mesh layer): numbers are formatted in place,
// the stream sees few large writes.
#include "nurbsub/kernel/numbers.hpp"
#include <algorithm>
#include <bit>
#include <cerrno>
#include <charconv>
#include <cstdio>
#include <cstring>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "nurbsub/formats/atomic_file.hpp"

namespace nurbsub {

class OutBuffer {
 public:
  explicit OutBuffer(std::FILE* f) : file_(f), buf_(std::size_t(1) << 20) {}

  void text(std::string_view s) {
    if (s.size() > buf_.size() - used_) flush();
    if (s.size() > buf_.size()) {
      write(s.data(), s.size());
      return;
    }
    std::memcpy(buf_.data() + used_, s.data(), s.size());
    used_ += s.size();
  }
  void ch(char c) {
    room(1);
    buf_[used_++] = c;
  }
  void number(double x) {
    room(kShortestChars);
    used_ = std::size_t(write_shortest(buf_.data() + used_, buf_.data() + buf_.size(), x) - buf_.data());
  }
  void integer(long long x) {
    room(24);
    auto r = std::to_chars(buf_.data() + used_, buf_.data() + buf_.size(), x);
    used_ = std::size_t(r.ptr - buf_.data());
  }
  template <class T>
  void little_endian(T x) {
    static_assert(std::is_arithmetic_v<T>);
    room(sizeof(T));
    unsigned char bytes[sizeof(T)];
    std::memcpy(bytes, &x, sizeof(T));
    if constexpr (std::endian::native == std::endian::big) std::reverse(bytes, bytes + sizeof(T));
    std::memcpy(buf_.data() + used_, bytes, sizeof(T));
    used_ += sizeof(T);
  }
  // Raw bytes (a whole array at once goes straight to the stream).
  void bytes(const void* data, std::size_t n) { text({static_cast<const char*>(data), n}); }
  void flush() {
    write(buf_.data(), used_);
    used_ = 0;
  }

 private:
  void room(std::size_t n) {
    if (buf_.size() - used_ < n) flush();
  }
  void write(const char* data, std::size_t n) {
    if (n != 0 && std::fwrite(data, 1, n, file_) != n)
      throw StreamWriteError(errno);  // the caller that gave the stream names the file
  }

  std::FILE* file_;
  std::vector<char> buf_;
  std::size_t used_ = 0;
};

}  // namespace nurbsub
