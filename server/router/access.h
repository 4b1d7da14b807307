// Who may use the command socket: the Host must be a name of this server at its port (DNS
// rebinding), a command's or a stream's Origin this server's page and a stream's Sec-Fetch-Site
// its own (cross-site requests), and with a token the token, from the Authorization header, the
// login cookie, or the query on the login page and the MJPEG stream only.
#pragma once

#include <map>
#include <optional>
#include <set>
#include <string>

#include "server/router/http.h"

namespace pushbench::server {

/// The login cookie's name, with the server's port in it: two servers on one machine keep
/// their own, and a page of another local port does not send this one's.
std::string token_cookie(int port);

/// Whether `?token=` is taken on `path`: the login page and the MJPEG stream (an <img> or a
/// video player cannot send a header), nowhere else, so that the token stays out of other URLs.
bool token_in_query(const std::string& path);

struct AccessRules {
  std::string token;            // "" = no authentication (loopback only)
  std::set<std::string> hosts;  // allowed Host names (no port), lower-case
  int port = 0;                 // the bound port: Host must carry it
  bool tls = false;             // served over TLS: the page's Origin is https://, the cookie Secure
};

/// Why `req` for `path` (with its decoded `query`) is refused, as the answer to send; nothing
/// when it may go on.
std::optional<HttpResponse> check_access(const AccessRules& rules, const HttpRequest& req,
                                         const std::string& path,
                                         const std::map<std::string, std::string>& query);

}  // namespace pushbench::server
