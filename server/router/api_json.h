// The API's JSON: commands decoded from request bodies (every field checked, errors naming it),
// the session's state and job log encoded for /api/state, /api/events and the WebSocket, and the
// engine's replies as HTTP answers.
#pragma once

#include <initializer_list>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "engine/api/commands.h"
#include "server/router/http.h"

namespace pushbench::server {

/// The view's map from table metres to streamed pixels, and where the panels are.
struct ViewGeometry {
  int width = 0, height = 0;       // px of the streamed frames
  double scale = 0;                // px per m
  double cx = 0, cy = 0;           // pixel of W's origin (y down)
  std::string panels_json = "[]";  // widget rectangles as JSON
};

/// Decodes a JSON command body for `path` into a Command; throws CommandError (400) naming the
/// field. Pixel goals are mapped through `geometry`.
struct CommandError : std::runtime_error {
  CommandError(const std::string& what, std::string f)
      : std::runtime_error(what), field(std::move(f)) {}
  std::string field;
};
Command decode_command(const std::string& path, const std::string& body,
                       const ViewGeometry& geometry);

/// The state as the JSON `/api/state` returns.
std::string state_json(const SessionState& s, const ViewGeometry& g,
                       const std::vector<std::string>& objects,
                       const std::vector<std::string>& scenes, int viewers);
std::string events_json(const std::vector<SessionEvent>& events);

/// A JSON object body (an empty body is an empty object); throws CommandError.
nlohmann::json parse_object(const std::string& body);
/// Throws CommandError naming the first key of `j` not in `allowed`.
void only_fields(const nlohmann::json& j, std::initializer_list<const char*> allowed);
/// The finite number `j[field]`; throws CommandError naming the field.
double number(const nlohmann::json& j, const char* field);

/// The HTTP status of an engine reply: 200, 400, 409, 422 or 503.
int reply_status(const Reply& r);
/// The answer to a command: its error, or {"ok", "command", "job"} with 202 when it started a job.
HttpResponse from_reply(const Reply& r, const char* command, bool starts_job);

}  // namespace pushbench::server
