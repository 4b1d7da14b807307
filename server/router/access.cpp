#include "server/router/access.h"

namespace pushbench::server {

std::string token_cookie(int port) { return "pushbench_token_" + std::to_string(port); }

bool token_in_query(const std::string& path) { return path == "/" || path == "/api/stream.mjpg"; }

std::optional<HttpResponse> check_access(const AccessRules& rules, const HttpRequest& req,
                                         const std::string& path,
                                         const std::map<std::string, std::string>& query) {
  // DNS rebinding: a page on another name that resolves here must not reach the API.
  const std::string* host = header(req, "host");
  if (!host) return error_response(400, "missing Host header", "host");
  const auto [name, port] = split_host(*host);
  if (port != rules.port || !rules.hosts.count(name))
    return error_response(403, "Host '" + *host + "' is not a name of this server", "host");
  // Cross-site requests: the browser names the page that sent them. A stream (the MJPEG, a
  // frame, the WebSocket) is what a page elsewhere could embed, so it is served only to this
  // server's own page or to the user's own navigation (Sec-Fetch-Site "same-origin", "none").
  const bool command = req.method != "GET" && req.method != "HEAD";
  const bool stream =
      path == "/ws" || path == "/api/stream.mjpg" || path.rfind("/api/frame.", 0) == 0;
  if (const std::string* site = header(req, "sec-fetch-site");
      stream && site && *site != "same-origin" && *site != "none")
    return error_response(
        403,
        "Sec-Fetch-Site '" + *site + "': the streams are served to this server's own page only",
        "sec-fetch-site");
  if (const std::string* origin = header(req, "origin"); origin && (command || stream)) {
    const std::string o = lower(*origin);
    bool same = false;
    const std::string scheme = rules.tls ? "https://" : "http://";
    if (o.rfind(scheme, 0) == 0) {
      const auto [oname, oport] = split_host(o.substr(scheme.size()));
      same = oport == rules.port && rules.hosts.count(oname);
    }
    if (!same)
      return error_response(403, "Origin '" + *origin + "' is not this server's page", "origin");
  }
  if (rules.token.empty()) return std::nullopt;
  std::string given;
  if (const std::string* auth = header(req, "authorization")) {
    if (auth->rfind("Bearer ", 0) != 0)
      return error_response(401, "Authorization: expected 'Bearer TOKEN'", "authorization");
    given = auth->substr(7);
  } else if (auto q = query.find("token"); q != query.end() && token_in_query(path)) {
    given = q->second;
  } else if (const std::string* cookies = header(req, "cookie")) {
    given = cookie_value(*cookies, token_cookie(rules.port));
  }
  if (given.empty())
    return error_response(
        401,
        query.count("token")
            ? "?token= is taken on / (the login) and /api/stream.mjpg only: send "
              "'Authorization: Bearer TOKEN'"
            : "a token is needed: open the URL the server printed, or send 'Authorization: Bearer "
              "TOKEN'",
        "token");
  if (!same_secret(given, rules.token)) return error_response(403, "wrong token", "token");
  return std::nullopt;
}

}  // namespace pushbench::server
