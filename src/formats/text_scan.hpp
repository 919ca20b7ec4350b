#pragma once
// Scanning helpers shared by the mesh file parsers (internal to the mesh layer): lines and
// tokens of a text, numbers by std::from_chars, messages of the form "name:line: what".
#include <charconv>
#include <climits>
#include <cmath>
#include <cstring>
#include <sstream>
#include <string>
#include <string_view>

#include "nurbsub/kernel/errors.hpp"
#include "mesh_text.hpp"

namespace nurbsub::scan {

template <class... T>
std::string cat(const T&... parts) {
  std::ostringstream s;
  (s << ... << parts);
  return s.str();
}

[[noreturn]] inline void fail(const std::string& name, int line, const std::string& what) {
  if (line <= 0) throw InputError(cat(name, ": ", what));  // binary files have no lines
  throw InputError(cat(name, ":", line, ": ", what));
}

// A token as quoted in messages: cut short, control bytes shown as '?'.
inline std::string quoted(std::string_view tok) {
  std::string s(tok.substr(0, 40));
  for (char& c : s)
    if (static_cast<unsigned char>(c) < 0x20) c = '?';
  return "'" + s + (tok.size() > 40 ? "...'" : "'");
}

inline bool is_space(char c) { return c == ' ' || c == '\t' || c == '\v' || c == '\f' || c == '\r'; }

inline std::string_view trim(std::string_view s) {
  std::size_t b = 0, e = s.size();
  while (b < e && is_space(s[b])) ++b;
  while (e > b && is_space(s[e - 1])) --e;
  return s.substr(b, e - b);
}

// Lines of a text, numbered from 1, without their "\n" or "\r\n", a leading UTF-8 BOM skipped.
// A text with carriage returns and no line feed at all (old Mac OS line endings) is split at
// the carriage returns.
class Lines {
 public:
  explicit Lines(std::string_view text) : rest_(text), begin_(text.data()) {
    if (rest_.size() >= 3 && std::memcmp(rest_.data(), "\xEF\xBB\xBF", 3) == 0) rest_.remove_prefix(3);
    if (!std::memchr(rest_.data(), '\n', rest_.size()) && std::memchr(rest_.data(), '\r', rest_.size()))
      end_ = '\r';
  }
  bool next(std::string_view& line) {
    if (rest_.empty()) return false;
    const void* nl = std::memchr(rest_.data(), end_, rest_.size());
    const std::size_t len = nl ? std::size_t(static_cast<const char*>(nl) - rest_.data()) : rest_.size();
    line = rest_.substr(0, len);
    rest_.remove_prefix(nl ? len + 1 : len);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    ++number_;
    return true;
  }
  int number() const { return number_; }
  std::size_t remaining() const { return rest_.size(); }
  std::size_t offset() const { return std::size_t(rest_.data() - begin_); }

 private:
  std::string_view rest_;
  const char* begin_;
  int number_ = 0;
  char end_ = '\n';  // the character that ends a line
};

enum class Number { ok, not_a_number, out_of_range };

inline Number parse_double(std::string_view tok, double& x) {
  const char* b = tok.data();
  const char* e = b + tok.size();
  if (b != e && *b == '+') ++b;  // from_chars takes no plus sign; OBJ writers sometimes do
  auto r = std::from_chars(b, e, x);
  if (r.ec == std::errc::result_out_of_range && r.ptr == e) return Number::out_of_range;
  return r.ec == std::errc() && r.ptr == e && b != e ? Number::ok : Number::not_a_number;
}

inline bool parse_integer(std::string_view tok, long long& x) {
  const char* b = tok.data();
  const char* e = b + tok.size();
  if (b != e && *b == '+') ++b;
  auto r = std::from_chars(b, e, x);
  return r.ec == std::errc() && r.ptr == e && b != e;
}

// The digits of a plain decimal integer at the front of [b, e), '-' allowed: the usual token
// of a mesh file, read here without from_chars's overflow check at every digit (18 digits
// cannot overflow). Where the digits end, or nullptr for anything else (no digit, more than 18
// digits), which is left to parse_integer.
inline const char* leading_integer(const char* b, const char* e, long long& x) {
  const bool negative = b != e && *b == '-';
  const char* const digits = b + (negative ? 1 : 0);
  const char* p = digits;
  long long v = 0;
  for (; p != e && static_cast<unsigned>(*p - '0') < 10u; ++p) {
    if (p - digits == 18) return nullptr;  // could overflow: from_chars checks it
    v = 10 * v + (*p - '0');
  }
  if (p == digits) return nullptr;
  x = negative ? -v : v;
  return p;
}

// Whitespace-separated tokens of a line.
class Tokens {
 public:
  explicit Tokens(std::string_view s) : rest_(s) {}
  bool next(std::string_view& tok) {
    skip_space();
    if (rest_.empty()) return false;
    std::size_t e = 0;
    while (e < rest_.size() && !is_space(rest_[e])) ++e;
    tok = rest_.substr(0, e);
    rest_.remove_prefix(e);
    return true;
  }
  // The next token as next() gives it, with what parse_double (`n`, `x`) or parse_integer
  // (`ok`, `x`) makes of it. A plain number is read where it stands, its end found by reading
  // it (one pass instead of two over most of a mesh file); anything else goes through next()
  // (out of line, so that the common case is inlined in the parsers' loops).
  bool next_double(std::string_view& tok, double& x, Number& n) {
    skip_space();
    if (rest_.empty()) return false;
    const char* b = rest_.data();
    const char* e = b + rest_.size();
    const auto r = std::from_chars(b, e, x);
    if (r.ptr != b && ends_token(r.ptr, e)) {
      n = r.ec == std::errc() ? Number::ok : Number::out_of_range;
      take(tok, r.ptr);
      return true;
    }
    return other_double(tok, x, n);
  }
  bool next_integer(std::string_view& tok, long long& x, bool& ok) {
    skip_space();
    if (rest_.empty()) return false;
    const char* b = rest_.data();
    const char* e = b + rest_.size();
    if (const char* p = leading_integer(b, e, x); p && ends_token(p, e)) {
      ok = true;
      take(tok, p);
      return true;
    }
    return other_integer(tok, x, ok);
  }

 private:
  [[gnu::noinline]] bool other_double(std::string_view& tok, double& x, Number& n) {
    next(tok);
    n = parse_double(tok, x);
    return true;
  }
  [[gnu::noinline]] bool other_integer(std::string_view& tok, long long& x, bool& ok) {
    next(tok);
    ok = parse_integer(tok, x);
    return true;
  }
  void skip_space() {
    std::size_t b = 0;
    while (b < rest_.size() && is_space(rest_[b])) ++b;
    rest_.remove_prefix(b);
  }
  static bool ends_token(const char* p, const char* e) { return p == e || is_space(*p); }
  void take(std::string_view& tok, const char* end) {
    tok = rest_.substr(0, std::size_t(end - rest_.data()));
    rest_.remove_prefix(tok.size());
  }

  std::string_view rest_;
};

// Why `tok`, with parse_double's verdict `n`, is not a coordinate.
[[noreturn]] inline void coordinate_error(std::string_view tok, Number n, const std::string& name,
                                          int line) {
  switch (n) {
    case Number::ok:
      break;
    case Number::out_of_range:
      fail(name, line, cat("number ", quoted(tok), " is out of range for a double"));
    case Number::not_a_number:
      fail(name, line, cat(quoted(tok), " is not a number"));
  }
  fail(name, line, cat("coordinate ", quoted(tok), " is not finite"));
}

// A coordinate: `x`, read from `tok` with parse_double's verdict `n`, checked to be in range and
// finite.
inline double coordinate(std::string_view tok, Number n, double x, const std::string& name,
                         int line) {
  if (n != Number::ok || !std::isfinite(x)) coordinate_error(tok, n, name, line);
  return x;
}

inline double coordinate(std::string_view tok, const std::string& name, int line) {
  double x = 0;
  const Number n = parse_double(tok, x);
  return coordinate(tok, n, x, name, line);
}

inline void add_vertex(MeshText& t, const double* xyz, int line, const std::string& name) {
  if (t.vertex_count() >= INT_MAX) fail(name, line, "too many vertices for a mesh");
  t.points.emplace_back(xyz[0], xyz[1], xyz[2]);
  t.vertex_lines.push_back(line);
}

inline void end_face(MeshText& t, int line, const std::string& name) {
  const Index k = Index(t.corners.size()) - t.face_starts.back();
  if (k < 3) fail(name, line, cat("a face needs at least 3 vertices, this one has ", k));
  if (t.face_count() >= INT_MAX) fail(name, line, "too many faces for a mesh");
  t.face_starts.push_back(Index(t.corners.size()));
  t.face_lines.push_back(line);
}

}  // namespace nurbsub::scan
