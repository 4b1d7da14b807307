// HTTP as plain data for the router: requests and responses as the transport reads and writes
// them, targets and their queries, headers, cookies, constant-time secrets, error bodies.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace pushbench::server {

/// A request as the transport read it. Header names are lower-case.
struct HttpRequest {
  std::string method;  // GET, POST, ...
  std::string target;  // path and query, as sent
  std::map<std::string, std::string> headers;
  std::string body;
};

/// What the server does with a response.
enum class Upgrade { kNone, kWebSocket, kMjpeg };

struct HttpResponse {
  int status = 200;
  std::string content_type = "application/json";
  std::string body;
  std::vector<std::pair<std::string, std::string>>
      headers;                       // extra headers (Allow, Set-Cookie, ...)
  Upgrade upgrade = Upgrade::kNone;  // auth passed: hand the connection to a stream
};

/// Splits "path?a=1&b=2" into the path and its (percent-decoded) query.
std::string split_target(const std::string& target, std::map<std::string, std::string>* query);

/// `s` in lower case (ASCII).
std::string lower(std::string s);
/// The header `name` (lower-case) of `r`, or nullptr.
const std::string* header(const HttpRequest& r, const std::string& name);
/// "host:port" -> host (lower-case, IPv6 brackets kept) and port (80 when absent, -1 when bad).
std::pair<std::string, int> split_host(const std::string& host_port);
/// The value of cookie `name` in a Cookie header, or "".
std::string cookie_value(const std::string& cookies, const std::string& name);

/// Constant-time comparison of two secrets (time depends on the length of `expected` only).
bool same_secret(const std::string& given, const std::string& expected);

/// A JSON error body {"error": ..., "field": ...}.
std::string error_json(const std::string& error, const std::string& field = "");
/// A response with that status and error body.
HttpResponse error_response(int status, const std::string& message, const std::string& field = "");
/// The media type of one of the page's files, by its name's ending.
const char* mime_type(const std::string& path);

}  // namespace pushbench::server
