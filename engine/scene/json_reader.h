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
  void allow_only(std::initializer_list<const char*> allowed);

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
