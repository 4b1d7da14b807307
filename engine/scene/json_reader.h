// Internal to engine/scene: reads typed fields out of nlohmann::json, recording a Problem
// (file, field path, reason) for each missing, mistyped or unknown key instead of throwing.
#pragma once

#include <initializer_list>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "engine/core/error.h"
#include "engine/core/polygon.h"

namespace pushbench::detail {

class JsonReader {
 public:
  JsonReader(const nlohmann::json& j, std::string file, std::vector<Problem>& problems,
             std::string path = "")
      : j_(j), file_(std::move(file)), problems_(problems), path_(std::move(path)) {}

  /// True when this node is an object; records a problem otherwise.
  bool is_object();
  bool has(const char* key) const { return j_.is_object() && j_.contains(key); }
  /// Reports every key not in `allowed`.
  void allow_only(const std::vector<const char*>& allowed);

  double number(const char* key, double fallback, bool required = false);
  int integer(const char* key, int fallback, bool required = false);
  std::string string(const char* key, const std::string& fallback, bool required = false);
  Vec2 vec2(const char* key, Vec2 fallback, bool required = false);
  Polygon polygon(const char* key, bool required = false);
  /// A child reader (object node); a missing key yields a reader on an empty object.
  JsonReader child(const char* key);
  /// Readers for each element of an array field.
  std::vector<JsonReader> array(const char* key);
  /// Reader for each member of an object field, with its key.
  std::vector<std::pair<std::string, JsonReader>> members(const char* key);

  std::string field(const char* key) const { return path_.empty() ? key : path_ + "." + key; }
  void problem(const std::string& field, const std::string& reason) {
    problems_.push_back({file_, field, reason});
  }
  const std::string& path() const { return path_; }
  const std::string& file() const { return file_; }
  std::vector<Problem>& problems() { return problems_; }

  /// Parses JSON text; on a syntax error records "line L, column C: ..." and returns null.
  static nlohmann::json parse(const std::string& text, const std::string& file,
                              std::vector<Problem>& problems);

 private:
  const nlohmann::json* get(const char* key, bool required);
  static Vec2 to_vec2(const nlohmann::json& v, bool& ok);

  const nlohmann::json& j_;
  std::string file_;
  std::vector<Problem>& problems_;
  std::string path_;
  static const nlohmann::json kEmpty;
};

Polygon read_polygon(const nlohmann::json& v, const std::string& field, JsonReader& r);

}  // namespace pushbench::detail

namespace pushbench::detail {

/// The one description of a numeric field of a definition struct S: its JSON key, its member,
/// and the range the simulation can run (NaN and infinities are always refused). The reader, the
/// list of allowed keys and the validation all come from it.
template <class S>
struct NumberField {
  const char* key;
  double S::*member;
  double lo, hi;  // allowed range, inclusive unless open
  bool lo_open;   // true: lo itself is refused
  const char* unit;
  bool required = false;  // false: a missing key keeps the struct's default
};
template <class S>
struct IntField {
  const char* key;
  int S::*member;
  int lo, hi;  // allowed range, inclusive
  bool required = false;
};

/// "must be in (0, 0.5] m, got 3": the range as a person reads it.
std::string range_text(double lo, double hi, bool lo_open, const char* unit, double got);

/// Reads every listed field of one JSON object into `s`, reporting unknown keys (those not in
/// the tables nor in `other_keys`, which the caller reads itself).
template <class S>
void read_fields(JsonReader& r, S& s, const std::vector<NumberField<S>>& numbers,
                 const std::vector<IntField<S>>& ints, std::vector<const char*> other_keys = {}) {
  for (const auto& f : numbers) other_keys.push_back(f.key);
  for (const auto& f : ints) other_keys.push_back(f.key);
  r.allow_only(other_keys);
  for (const auto& f : numbers) s.*f.member = r.number(f.key, s.*f.member, f.required);
  for (const auto& f : ints) s.*f.member = r.integer(f.key, s.*f.member, f.required);
}

/// Checks every listed field of `s` against its range; `prefix` is the JSON path ("robot.").
template <class S>
void check_fields(const S& s, const std::vector<NumberField<S>>& numbers,
                  const std::vector<IntField<S>>& ints, const std::string& file,
                  const std::string& prefix, std::vector<Problem>& ps) {
  for (const auto& f : numbers) {
    const double v = s.*f.member;
    const bool ok = (f.lo_open ? v > f.lo : v >= f.lo) && v <= f.hi;  // false for NaN
    if (!ok) ps.push_back({file, prefix + f.key, range_text(f.lo, f.hi, f.lo_open, f.unit, v)});
  }
  for (const auto& f : ints) {
    const int v = s.*f.member;
    if (v < f.lo || v > f.hi)
      ps.push_back({file, prefix + f.key,
                    "must be an integer in [" + std::to_string(f.lo) + ", " + std::to_string(f.hi) +
                        "], got " + std::to_string(v)});
  }
}

}  // namespace pushbench::detail
