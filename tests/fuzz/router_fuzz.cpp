// libFuzzer target: the command socket's router and its JSON command decoding, on any bytes.
// The input is read as a request: "METHOD TARGET\n" then "name: value" header lines, an empty
// line, and the body. Every answer must be a valid HTTP status with a JSON error body on failure;
// nothing may crash, hang or leak (ASan + UBSan in scripts/fuzz.sh).
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <string>

#include "fake_backend.h"
#include "fuzz_outcome.h"
#include "server/router/router.h"

namespace {

using namespace pushbench;
using namespace pushbench::server;

HttpRequest parse(const std::string& in) {
  HttpRequest r;
  size_t pos = in.find('\n');
  const std::string first = in.substr(0, pos);
  const size_t sp = first.find(' ');
  r.method = first.substr(0, sp);
  r.target = sp == std::string::npos ? "/" : first.substr(sp + 1);
  r.headers["host"] = "127.0.0.1:8080";
  while (pos != std::string::npos && pos + 1 < in.size()) {
    const size_t nl = in.find('\n', pos + 1);
    const std::string line =
        in.substr(pos + 1, nl == std::string::npos ? std::string::npos : nl - pos - 1);
    pos = nl;
    if (line.empty()) break;
    const size_t colon = line.find(':');
    if (colon == std::string::npos) continue;
    std::string name = line.substr(0, colon);
    for (char& c : name) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    r.headers[name] = line.substr(colon + 1 + (colon + 1 < line.size() && line[colon + 1] == ' '));
  }
  if (pos != std::string::npos && pos + 1 <= in.size()) r.body = in.substr(pos + 1);
  return r;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static fuzz::FakeBackend backend;
  static const Router router = [] {
    RouterOptions o;
    o.access.token = "fuzz-token-1234";
    o.access.hosts = {"127.0.0.1", "localhost"};
    o.access.port = 8080;
    o.files = {{"/", "<html></html>"}, {"/app.js", "//"}};
    return Router(o, backend);
  }();
  const std::string in(reinterpret_cast<const char*>(data), size);
  const HttpRequest req = parse(in);
  const HttpResponse res = router.handle(req);
  if (res.status < 100 || res.status > 599) std::abort();
  fuzz::report("status " + std::to_string(res.status));
  if (res.status >= 400) {
    const nlohmann::json j = nlohmann::json::parse(res.body, nullptr, false);
    if (res.content_type == "application/json" && (j.is_discarded() || !j.contains("error")))
      std::abort();
  }
  // The decoder alone, on the body, for every command path.
  for (const char* path :
       {"/api/goal", "/api/collect", "/api/reset", "/api/object", "/api/params", "/api/stop"}) {
    try {
      const Command c = decode_command(path, req.body, backend.geometry());
      if (c.kind == Command::Kind::kDeliver &&
          (!std::isfinite(c.goal.x) || !std::isfinite(c.goal.y)))
        std::abort();
      // The one validator admits only what is in range.
      if (validate(c).ok() &&
          ((c.k && (*c.k < 1 || *c.k > 15)) ||
           (c.kind == Command::Kind::kCollect && (c.samples < 1 || c.samples > 1000000))))
        std::abort();
      fuzz::report("decoded");
    } catch (const CommandError&) {
      fuzz::report("refused");
    }
  }
  return 0;
}
