#pragma once
// Reading values out of parsed JSON with one set of messages, "<source>: <where>: <what>", where
// `where` is the location as a reader looks it up in the file (u.knots[7], points[3][1]). Shared
// by the JSON model (json_model.cpp) and the grid knot comment of the mesh formats
// (knot_codec.cpp), which read a knot direction the same way.
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "nurbsub/kernel/knots.hpp"

namespace nurbsub {

// Locations: member("u", "knots") is "u.knots" (just "knots" under ""), element("points", 3)
// is "points[3]".
std::string json_member(const std::string& parent, std::string_view key);
std::string json_element(const std::string& parent, std::size_t i);

// What a value is, for "expected X, got Y" messages: "the string \"a\"", "an array", ...
std::string json_what_is(const nlohmann::json& j);

// The line (from 1) of the member `key` of the object at location `where` (as json_member and
// json_element spell it, "" for the top level) in `text`, JSON that parses; 0 if not found.
int json_key_line(std::string_view text, const std::string& where, std::string_view key);

// The known key nearest to `key` by edit distance, if it is near enough to be a likely typo
// (at most a third of the longer key's length, at least 2 edits allowed); empty otherwise.
std::string nearest_key(std::string_view key, std::initializer_list<std::string_view> known);

class JsonReader {
 public:
  // `text`, if given, is the JSON the reader reads (it must outlive the reader): messages
  // about unknown keys then name their line.
  explicit JsonReader(std::string source, const std::string* text = nullptr)
      : source_(std::move(source)), text_(text) {}

  // Throws InputError("<source>: <where>: <what>") ("<source>: <what>" when `where` is empty).
  [[noreturn]] void fail(const std::string& where, const std::string& what) const;

  // obj[key] ("<where>.<key>: missing" if there is none), or null for an optional key.
  const nlohmann::json& require(const nlohmann::json& obj, const std::string& where,
                                const char* key) const;
  static const nlohmann::json* optional(const nlohmann::json& obj, const char* key);

  // The value checked to be of its kind: `of` says what the array holds ("numbers").
  const nlohmann::json& array(const nlohmann::json& j, const std::string& where,
                              const char* of) const;
  const nlohmann::json& object(const nlohmann::json& j, const std::string& where,
                               const char* of) const;
  double number(const nlohmann::json& j, const std::string& where) const;  // finite
  int integer(const nlohmann::json& j, const std::string& where, int lo, int hi) const;
  bool boolean(const nlohmann::json& j, const std::string& where) const;
  std::vector<double> numbers(const nlohmann::json& j, const std::string& where) const;
  std::vector<double> intervals(const nlohmann::json& j, const std::string& where) const;  // >= 0

  // A knot direction from the keys of `obj` ("" for a curve's top level, "u" or "v"): "degree"
  // (1..kMaxDegree), "periodic" (default false), and "intervals" (the full vector), "knots"
  // (open: the full absolute knot vector) or both (they must agree; the intervals are exact),
  // "origin" (the first knot when the knots are not given, default 0). Counts against the
  // points are the caller's to check: `count_key` names what to blame for a wrong count.
  struct DirectionRead {
    Direction dir;
    std::string count_key;    // location to blame for a wrong count: "knots" or "intervals"
    bool from_knots = false;  // count_key names absolute knots (one more than the intervals)
  };
  DirectionRead direction(const nlohmann::json& obj, const std::string& where) const;

  // Refuses the first member of `obj` (the object at `where`) whose key is not among `known`:
  // "<source>:<line>: <where>: unknown key "interval" (did you mean "intervals"?)", the line
  // when the reader has the text, else the known keys listed when none is near.
  void only_keys(const nlohmann::json& obj, const std::string& where,
                 std::initializer_list<std::string_view> known) const;

  const std::string& source() const { return source_; }

 protected:
  std::string source_;
  const std::string* text_ = nullptr;
};

}  // namespace nurbsub
