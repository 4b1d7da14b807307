#include "server/router/http.h"

#include <algorithm>
#include <cctype>
#include <nlohmann/json.hpp>

namespace pushbench::server {

namespace {
int hex(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

std::string percent_decode(const std::string& s) {
  std::string out;
  for (size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '%' && i + 2 < s.size() && hex(s[i + 1]) >= 0 && hex(s[i + 2]) >= 0) {
      out += static_cast<char>(hex(s[i + 1]) * 16 + hex(s[i + 2]));
      i += 2;
    } else {
      out += s[i] == '+' ? ' ' : s[i];
    }
  }
  return out;
}
}  // namespace

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

const std::string* header(const HttpRequest& r, const std::string& name) {
  auto it = r.headers.find(name);
  return it == r.headers.end() ? nullptr : &it->second;
}

std::pair<std::string, int> split_host(const std::string& hp) {
  std::string host = hp, port;
  if (!hp.empty() && hp[0] == '[') {
    const size_t close = hp.find(']');
    if (close == std::string::npos) return {"", -1};
    host = hp.substr(0, close + 1);
    if (close + 1 < hp.size()) {
      if (hp[close + 1] != ':') return {"", -1};
      port = hp.substr(close + 2);
    }
  } else if (const size_t colon = hp.rfind(':'); colon != std::string::npos) {
    host = hp.substr(0, colon);
    port = hp.substr(colon + 1);
  }
  int p = port.empty() ? 80 : -1;
  if (!port.empty() && port.size() <= 5 && std::all_of(port.begin(), port.end(), ::isdigit))
    p = std::stoi(port);
  return {lower(host), p};
}

std::string cookie_value(const std::string& cookies, const std::string& name) {
  size_t pos = 0;
  while (pos < cookies.size()) {
    size_t end = cookies.find(';', pos);
    if (end == std::string::npos) end = cookies.size();
    std::string item = cookies.substr(pos, end - pos);
    const size_t b = item.find_first_not_of(' ');
    item = b == std::string::npos ? "" : item.substr(b);
    if (item.rfind(name + "=", 0) == 0) return item.substr(name.size() + 1);
    pos = end + 1;
  }
  return "";
}

std::string split_target(const std::string& target, std::map<std::string, std::string>* query) {
  const size_t q = target.find('?');
  const std::string path = target.substr(0, q);
  if (query && q != std::string::npos) {
    const std::string qs = target.substr(q + 1);
    size_t pos = 0;
    while (pos <= qs.size()) {
      size_t amp = qs.find('&', pos);
      if (amp == std::string::npos) amp = qs.size();
      const std::string item = qs.substr(pos, amp - pos);
      const size_t eq = item.find('=');
      if (!item.empty())
        (*query)[percent_decode(item.substr(0, eq))] =
            eq == std::string::npos ? "" : percent_decode(item.substr(eq + 1));
      pos = amp + 1;
    }
  }
  return path;
}

bool same_secret(const std::string& given, const std::string& expected) {
  // Every byte of `expected` is compared whatever `given` is; only the length leaks.
  unsigned diff = given.size() != expected.size();
  for (size_t i = 0; i < expected.size(); ++i) {
    const unsigned char g = i < given.size() ? static_cast<unsigned char>(given[i]) : 0;
    diff |= g ^ static_cast<unsigned char>(expected[i]);
  }
  return diff == 0;
}

std::string error_json(const std::string& message, const std::string& field) {
  nlohmann::json j{{"error", message}};
  if (!field.empty()) j["field"] = field;
  return j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

HttpResponse error_response(int status, const std::string& message, const std::string& field) {
  HttpResponse r;
  r.status = status;
  r.body = error_json(message, field);
  return r;
}

/// Only names the page's own files may have: no path tricks reach the disk (files are cached).
const char* mime_type(const std::string& path) {
  auto ends = [&](const char* e) {
    const std::string s(e);
    return path.size() >= s.size() && path.compare(path.size() - s.size(), s.size(), s) == 0;
  };
  if (ends(".js")) return "text/javascript; charset=utf-8";
  if (ends(".css")) return "text/css; charset=utf-8";
  if (ends(".svg")) return "image/svg+xml";
  if (ends(".png")) return "image/png";
  return "text/html; charset=utf-8";
}

}  // namespace pushbench::server
