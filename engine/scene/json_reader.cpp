#include "engine/scene/json_reader.h"

#include <cmath>
#include <cstdio>
#include <limits>

namespace pushbench::detail {

const nlohmann::json JsonReader::kEmpty = nlohmann::json::object();

bool JsonReader::is_object() {
  if (j_.is_object()) return true;
  problem(path_, "expected a JSON object, found " + std::string(j_.type_name()));
  return false;
}

void JsonReader::allow_only(const std::vector<const char*>& allowed) {
  if (!j_.is_object()) return;
  for (const auto& [key, value] : j_.items()) {
    bool known = false;
    for (const char* a : allowed) known = known || key == a;
    if (!known) {
      std::string list;
      for (const char* a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
      problem(field(key.c_str()), "unknown key (allowed: " + list + ")");
    }
  }
}

const nlohmann::json* JsonReader::get(const char* key, bool required) {
  if (!j_.is_object() || !j_.contains(key)) {
    if (required) problem(field(key), "missing required field");
    return nullptr;
  }
  return &j_.at(key);
}

double JsonReader::number(const char* key, double fallback, bool required) {
  const auto* v = get(key, required);
  if (!v) return fallback;
  if (!v->is_number()) {
    problem(field(key), "expected a number, found " + std::string(v->type_name()));
    return fallback;
  }
  const double d = v->get<double>();
  if (!std::isfinite(d)) {
    problem(field(key), "not a finite number");
    return fallback;
  }
  return d;
}

int JsonReader::integer(const char* key, int fallback, bool required) {
  const auto* v = get(key, required);
  if (!v) return fallback;
  if (!v->is_number_integer()) {
    problem(field(key), "expected an integer, found " + std::string(v->type_name()));
    return fallback;
  }
  const bool fits = v->is_number_unsigned()
                        ? v->get<uint64_t>() <= uint64_t(std::numeric_limits<int>::max())
                        : v->get<int64_t>() >= std::numeric_limits<int>::min() &&
                              v->get<int64_t>() <= std::numeric_limits<int>::max();
  if (!fits) {
    problem(field(key), "integer out of range");
    return fallback;
  }
  return v->get<int>();
}

std::string JsonReader::string(const char* key, const std::string& fallback, bool required) {
  const auto* v = get(key, required);
  if (!v) return fallback;
  if (!v->is_string()) {
    problem(field(key), "expected a string, found " + std::string(v->type_name()));
    return fallback;
  }
  return v->get<std::string>();
}

Vec2 JsonReader::to_vec2(const nlohmann::json& v, bool& ok) {
  ok = v.is_array() && v.size() == 2 && v[0].is_number() && v[1].is_number();
  if (!ok) return {};
  Vec2 p{v[0].get<double>(), v[1].get<double>()};
  ok = std::isfinite(p.x) && std::isfinite(p.y);
  return p;
}

Vec2 JsonReader::vec2(const char* key, Vec2 fallback, bool required) {
  const auto* v = get(key, required);
  if (!v) return fallback;
  bool ok = false;
  const Vec2 p = to_vec2(*v, ok);
  if (!ok) {
    problem(field(key), "expected [x, y] with two finite numbers");
    return fallback;
  }
  return p;
}

Polygon read_polygon(const nlohmann::json& v, const std::string& field, JsonReader& r) {
  Polygon poly;
  if (!v.is_array()) {
    r.problem(field, "expected an array of [x, y] points");
    return poly;
  }
  for (size_t i = 0; i < v.size(); ++i) {
    const auto& e = v[i];
    const bool ok = e.is_array() && e.size() == 2 && e[0].is_number() && e[1].is_number() &&
                    std::isfinite(e[0].get<double>()) && std::isfinite(e[1].get<double>());
    if (!ok) {
      r.problem(field + "[" + std::to_string(i) + "]", "expected [x, y] with two finite numbers");
      return {};
    }
    poly.push_back({e[0].get<double>(), e[1].get<double>()});
  }
  return poly;
}

Polygon JsonReader::polygon(const char* key, bool required) {
  const auto* v = get(key, required);
  return v ? read_polygon(*v, field(key), *this) : Polygon{};
}

JsonReader JsonReader::child(const char* key) {
  const auto* v = get(key, false);
  if (v && !v->is_object()) {
    problem(field(key), "expected a JSON object, found " + std::string(v->type_name()));
    v = nullptr;
  }
  return JsonReader(v ? *v : kEmpty, file_, problems_, field(key));
}

std::vector<JsonReader> JsonReader::array(const char* key) {
  std::vector<JsonReader> out;
  const auto* v = get(key, false);
  if (!v) return out;
  if (!v->is_array()) {
    problem(field(key), "expected an array, found " + std::string(v->type_name()));
    return out;
  }
  for (size_t i = 0; i < v->size(); ++i)
    out.emplace_back((*v)[i], file_, problems_, field(key) + "[" + std::to_string(i) + "]");
  return out;
}

std::vector<std::pair<std::string, JsonReader>> JsonReader::members(const char* key) {
  std::vector<std::pair<std::string, JsonReader>> out;
  const auto* v = get(key, false);
  if (!v) return out;
  if (!v->is_object()) {
    problem(field(key), "expected a JSON object, found " + std::string(v->type_name()));
    return out;
  }
  for (const auto& [k, e] : v->items())
    out.emplace_back(k, JsonReader(e, file_, problems_, field(key) + "." + k));
  return out;
}

nlohmann::json JsonReader::parse(const std::string& text, const std::string& file,
                                 std::vector<Problem>& problems) {
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    // Turn the byte offset into line and column, which an editor can jump to.
    const size_t byte = std::min(e.byte, text.size() + 1);
    size_t line = 1, col = 1;
    for (size_t i = 0; i + 1 < byte && i < text.size(); ++i) {
      if (text[i] == '\n') {
        ++line;
        col = 1;
      } else {
        ++col;
      }
    }
    const bool truncated = e.byte >= text.size();
    std::string what = e.what();
    const auto pos = what.find("syntax error");
    if (pos != std::string::npos) what = what.substr(pos);
    problems.push_back({file, "",
                        "invalid JSON at line " + std::to_string(line) + ", column " +
                            std::to_string(col) + (truncated ? " (file truncated?)" : "") + ": " +
                            what});
    return nullptr;
  } catch (const nlohmann::json::out_of_range& e) {
    // A number a double cannot hold (1e309): name it and where it stands.
    const std::string what = e.what();
    const size_t q0 = what.find('\''), q1 = what.rfind('\'');
    const std::string token =
        q0 != std::string::npos && q1 > q0 ? what.substr(q0 + 1, q1 - q0 - 1) : "";
    const size_t at = token.empty() ? std::string::npos : text.find(token);
    size_t line = 1, col = 1;
    for (size_t i = 0; at != std::string::npos && i < at; ++i) {
      if (text[i] == '\n') {
        ++line;
        col = 1;
      } else {
        ++col;
      }
    }
    problems.push_back({file, "",
                        "number out of range at line " + std::to_string(line) + ", column " +
                            std::to_string(col) + (token.empty() ? "" : ": '" + token + "'") +
                            " (larger than a double can hold)"});
    return nullptr;
  }
}

std::string range_text(double lo, double hi, bool lo_open, const char* unit, double got) {
  auto num = [](double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.6g", v);
    return std::string(b);
  };
  std::string s = "must be in " + std::string(lo_open ? "(" : "[") + num(lo) + ", " + num(hi) + "]";
  if (unit && *unit) s += std::string(" ") + unit;
  return s + ", got " + num(got);
}

}  // namespace pushbench::detail
