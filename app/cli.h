// Shared CLI plumbing: exit codes, flag parsing helpers, JSON/text output.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>

#include "engine/core/geometry.h"

namespace pushbench::app {

/// Exit codes of every subcommand.
enum Exit : int { kOk = 0, kJobFailed = 1, kBadInput = 2, kInternal = 3 };

/// A subcommand's body; returns an exit code. Throwing InputError means exit 2.
using Action = std::function<int()>;

/// "x,y" -> Vec2 (m); throws InputError naming the flag.
Vec2 parse_vec2(const std::string& text, const std::string& flag);

/// Pose as JSON {x, y, theta} (m, m, rad).
nlohmann::json pose_json(const Pose2& X);

void register_push(CLI::App& app, Action& action);
void register_check(CLI::App& app, Action& action);
void register_collect(CLI::App& app, Action& action);
void register_deliver(CLI::App& app, Action& action);
void register_experiment(CLI::App& app, Action& action);
void register_figure(CLI::App& app, Action& action);
void register_demo(CLI::App& app, Action& action);
void register_track(CLI::App& app, Action& action);
void register_serve(CLI::App& app, Action& action);

}  // namespace pushbench::app
