#include "json_read.hpp"

#include <algorithm>
#include <cmath>

#include "nurbsub/kernel/errors.hpp"
#include "nurbsub/kernel/numbers.hpp"

namespace nurbsub {

using json = nlohmann::json;

std::string json_member(const std::string& parent, std::string_view key) {
  return parent.empty() ? std::string(key) : parent + "." + std::string(key);
}
std::string json_element(const std::string& parent, std::size_t i) {
  return parent + "[" + std::to_string(i) + "]";
}

std::string json_what_is(const json& j) {
  if (j.is_string()) {
    std::string s = j.get<std::string>();
    if (s.size() > 24) s = s.substr(0, 21) + "...";
    return "the string \"" + s + "\"";
  }
  if (j.is_number()) return "the number " + j.dump();
  if (j.is_boolean()) return j.get<bool>() ? "true" : "false";
  if (j.is_null()) return "null";
  return std::string("an ") + j.type_name();  // "an array", "an object"
}

int json_key_line(std::string_view text, const std::string& where, std::string_view key) {
  struct Frame {
    bool array;
    std::size_t index = 0;  // arrays: the element being read
    std::string key;        // objects: the key of the member being read
    bool expect_key = true;
  };
  std::vector<Frame> frames;
  int line = 1;
  // The location of the innermost container, as JsonReader's locations spell it.
  auto location = [&] {
    std::string p;
    for (std::size_t f = 0; f + 1 < frames.size(); ++f)
      p = frames[f].array ? json_element(p, frames[f].index) : json_member(p, frames[f].key);
    return p;
  };
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '\n') {
      ++line;
    } else if (c == '"') {
      const std::size_t start = ++i;
      while (i < text.size() && text[i] != '"') i += text[i] == '\\' ? 2 : 1;
      const std::string_view s = text.substr(start, std::min(i, text.size()) - start);
      if (!frames.empty() && !frames.back().array && frames.back().expect_key) {
        frames.back().key = std::string(s);
        frames.back().expect_key = false;
        if (s == key && location() == where) return line;
      }
    } else if (c == '{' || c == '[') {
      frames.push_back({c == '[', 0, {}, true});
    } else if ((c == '}' || c == ']') && !frames.empty()) {
      frames.pop_back();
    } else if (c == ',' && !frames.empty()) {
      if (frames.back().array) ++frames.back().index;
      else frames.back().expect_key = true;
    }
  }
  return 0;
}

std::string nearest_key(std::string_view key, std::initializer_list<std::string_view> known) {
  std::string best;
  std::size_t best_distance = std::string::npos;
  for (std::string_view k : known) {
    // Levenshtein distance, one row at a time.
    std::vector<std::size_t> row(k.size() + 1);
    for (std::size_t j = 0; j <= k.size(); ++j) row[j] = j;
    for (std::size_t i = 1; i <= key.size(); ++i) {
      std::size_t diagonal = row[0];
      row[0] = i;
      for (std::size_t j = 1; j <= k.size(); ++j) {
        const std::size_t up = row[j];
        row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (key[i - 1] == k[j - 1] ? 0 : 1)});
        diagonal = up;
      }
    }
    const std::size_t allowed = std::max<std::size_t>(2, std::max(key.size(), k.size()) / 3);
    if (row[k.size()] <= allowed && row[k.size()] < best_distance) {
      best_distance = row[k.size()];
      best = std::string(k);
    }
  }
  return best;
}

void JsonReader::only_keys(const json& obj, const std::string& where,
                           std::initializer_list<std::string_view> known) const {
  if (!obj.is_object()) return;
  for (auto it = obj.begin(); it != obj.end(); ++it) {
    const std::string& key = it.key();
    if (std::find(known.begin(), known.end(), std::string_view(key)) != known.end()) continue;
    std::string what = "unknown key \"" + key + "\"";
    if (const std::string near = nearest_key(key, known); !near.empty()) {
      what += " (did you mean \"" + near + "\"?)";
    } else {
      what += " (known keys:";
      for (std::string_view k : known) what += " \"" + std::string(k) + "\"";
      what += ")";
    }
    const int line = text_ ? json_key_line(*text_, where, key) : 0;
    const std::string at = line > 0 ? source_ + ":" + std::to_string(line) : source_;
    throw InputError(where.empty() ? at + ": " + what : at + ": " + where + ": " + what);
  }
}

void JsonReader::fail(const std::string& where, const std::string& what) const {
  throw InputError(where.empty() ? source_ + ": " + what : source_ + ": " + where + ": " + what);
}

const json& JsonReader::require(const json& obj, const std::string& where, const char* key) const {
  auto it = obj.find(key);
  if (it == obj.end()) fail(json_member(where, key), "missing");
  return *it;
}

const json* JsonReader::optional(const json& obj, const char* key) {
  auto it = obj.find(key);
  return it == obj.end() ? nullptr : &*it;
}

const json& JsonReader::array(const json& j, const std::string& where, const char* of) const {
  if (!j.is_array()) fail(where, std::string("expected an array of ") + of + ", got " + json_what_is(j));
  return j;
}

const json& JsonReader::object(const json& j, const std::string& where, const char* of) const {
  if (!j.is_object()) fail(where, std::string("expected an object with ") + of + ", got " + json_what_is(j));
  return j;
}

double JsonReader::number(const json& j, const std::string& where) const {
  if (!j.is_number()) fail(where, "expected a number, got " + json_what_is(j));
  double x = j.get<double>();
  // JSON has no NaN, but a literal beyond the double range (1e999) parses as infinity.
  if (!std::isfinite(x)) fail(where, "the number is too large for a double");
  return x;
}

int JsonReader::integer(const json& j, const std::string& where, int lo, int hi) const {
  if (!j.is_number()) fail(where, "expected an integer, got " + json_what_is(j));
  double x = j.get<double>();
  if (x != std::floor(x)) fail(where, "expected an integer, got " + j.dump());
  if (!(x >= lo && x <= hi))
    fail(where, j.dump() + " is outside " + std::to_string(lo) + ".." + std::to_string(hi));
  return int(x);
}

bool JsonReader::boolean(const json& j, const std::string& where) const {
  if (!j.is_boolean()) fail(where, "expected true or false, got " + json_what_is(j));
  return j.get<bool>();
}

std::vector<double> JsonReader::numbers(const json& j, const std::string& where) const {
  array(j, where, "numbers");
  std::vector<double> v;
  v.reserve(j.size());
  for (std::size_t i = 0; i < j.size(); ++i) v.push_back(number(j[i], json_element(where, i)));
  return v;
}

std::vector<double> JsonReader::intervals(const json& j, const std::string& where) const {
  std::vector<double> h = numbers(j, where);
  for (std::size_t i = 0; i < h.size(); ++i)
    if (h[i] < 0) fail(json_element(where, i), "interval " + shortest(h[i]) + " is negative");
  return h;
}

JsonReader::DirectionRead JsonReader::direction(const json& obj, const std::string& where) const {
  // (A curve's direction keys are its top level, whose other keys the curve reader checks.)
  if (!where.empty()) only_keys(obj, where, {"degree", "periodic", "knots", "intervals", "origin"});
  DirectionRead r;
  Direction& dir = r.dir;
  dir.degree = integer(require(obj, where, "degree"), json_member(where, "degree"), 1, kMaxDegree);
  if (const json* p = optional(obj, "periodic")) dir.periodic = boolean(*p, json_member(where, "periodic"));
  const json* knots = optional(obj, "knots");
  const json* given = optional(obj, "intervals");
  const json* origin = optional(obj, "origin");
  const std::string kw = json_member(where, "knots"), iw = json_member(where, "intervals");
  if (dir.periodic) {
    if (knots) fail(kw, "a periodic direction is given by \"intervals\" (one per point), not knots");
    if (!given) fail(iw, "missing (a periodic direction needs one interval per point)");
    dir.intervals = intervals(*given, iw);
    if (origin) dir.origin = number(*origin, json_member(where, "origin"));
    r.count_key = iw;
    return r;
  }
  if (!knots && !given)
    fail(kw, "missing (an open direction needs \"knots\", optionally with \"intervals\")");
  if (!knots) {
    dir.intervals = intervals(*given, iw);
    if (origin) dir.origin = number(*origin, json_member(where, "origin"));
    r.count_key = iw;
    return r;
  }
  const std::vector<double> k = numbers(*knots, kw);
  r.count_key = kw;
  r.from_knots = true;
  if (!given) {
    for (std::size_t i = 1; i < k.size(); ++i)
      if (k[i] < k[i - 1])
        fail(json_element(kw, i), "knot " + shortest(k[i]) + " is less than the knot before it (" +
                                      shortest(k[i - 1]) + "): knots must not decrease");
    int degree = dir.degree;
    dir = Direction::open_from_knots(degree, k);
    return r;
  }
  // Both: the intervals are exact, the knots must agree with them.
  dir.intervals = intervals(*given, iw);
  if (k.empty()) fail(kw, "no knots");
  if (dir.intervals.size() + 1 != k.size())
    fail(iw, "expected " + std::to_string(k.size() - 1) + " intervals (one fewer than the " +
                 std::to_string(k.size()) + " knots), got " + std::to_string(dir.intervals.size()));
  dir.origin = k.front();
  const std::vector<double> from_intervals = dir.knots();
  const double span = k.back() - k.front();
  for (std::size_t i = 0; i < k.size(); ++i) {
    double tolerance = 1e-9 * std::max(std::abs(k[i]), span);
    if (!(std::abs(from_intervals[i] - k[i]) <= tolerance))
      fail(json_element(kw, i), "knot " + shortest(k[i]) + " disagrees with knots[0] + intervals = " +
                                    shortest(from_intervals[i]) +
                                    " (relative tolerance 1e-9); the intervals are authoritative, "
                                    "correct or remove the knots");
  }
  return r;
}

}  // namespace nurbsub
