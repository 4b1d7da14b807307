// Shared CLI plumbing: exit codes, flag parsing helpers, JSON/text output.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "engine/api/params.h"
#include "engine/core/geometry.h"

namespace pushbench::app {

/// Exit codes of every subcommand.
enum Exit : int { kOk = 0, kJobFailed = 1, kBadInput = 2, kInternal = 3 };

/// A subcommand's body; returns an exit code. Throwing InputError means exit 2.
using Action = std::function<int()>;

/// "x,y" -> Vec2 (m); throws InputError naming the flag.
Vec2 parse_vec2(const std::string& text, const std::string& flag);

/// A goal: a position, and optionally the object's heading there.
struct GoalArg {
  Vec2 p;                         // m
  std::optional<double> heading;  // rad (given in degrees)
};
/// "x,y" or "x,y,theta_deg" -> GoalArg; throws InputError naming the flag.
GoalArg parse_goal(const std::string& text, const std::string& flag);

/// A goal's tolerances as the flags give them: --tolerance "POS_M,ANGLE_DEG" (empty: the
/// paper's) and --coverage C (none: not asked); throws InputError naming the flag when a value
/// is malformed, out of range or a coverage comes without a heading.
struct ToleranceFlags {
  std::string tolerance;           // "POS_M,ANGLE_DEG"
  std::optional<double> coverage;  // in (0, 1]
};
GoalTolerance parse_tolerance(const ToleranceFlags& flags, bool has_heading);
/// Adds --tolerance and --coverage to `c`.
void add_tolerance_options(CLI::App* c, ToleranceFlags& flags);

/// A --seed option: a decimal integer in [0, 2^64-1]; anything else (negative, larger, 1e3,
/// 0x10) is refused by name instead of being clamped or wrapped.
CLI::Option* add_seed_option(CLI::App* c, uint64_t& seed, const std::string& help = "Random seed");

/// --scene: a scene asset name or a path; `scene` holds the default, shown in --help.
CLI::Option* add_scene_option(CLI::App* c, std::string& scene,
                              const std::string& help = "Scene asset name or path");
/// --object: an object asset name or a path; required, or with `object`'s default shown.
CLI::Option* add_object_option(CLI::App* c, std::string& object, bool required,
                               const std::string& help = "Object asset name or path");
/// --start: a named start of the scene ("" = the scene's default start).
CLI::Option* add_start_option(CLI::App* c, std::string& start,
                              const std::string& help = "Named start pose of the scene");
/// --json: one JSON object on standard output instead of text.
CLI::Option* add_json_flag(CLI::App* c, bool& json,
                           const std::string& help = "Print one JSON object instead of text");

/// --k, --kw and --offset: the regression's neighbours and kernel width and the query's |s|
/// (checked where they are used, against engine/api/params.h's ranges).
void add_regression_options(CLI::App* c, int& k, double& kw, double& offset);

/// A --perturb option (engine/sim/perturb.h): refuses an empty value; parsed where it is used.
CLI::Option* add_perturb_option(CLI::App* c, std::string& perturb, const std::string& help);

/// The first "--flag=" with nothing after the '=' in argv, or "" (CLI11 reports it confusingly).
std::string empty_flag_value(int argc, char** argv);

/// Pose as JSON {x, y, theta} (m, m, rad).
nlohmann::json pose_json(const Pose2& X);

void register_push(CLI::App& app, Action& action);
void register_check(CLI::App& app, Action& action);
void register_generate(CLI::App& app, Action& action);
void register_collect(CLI::App& app, Action& action);
void register_deliver(CLI::App& app, Action& action);
/// `argv` is the whole command line: a sweep given to Slurm hands it on to its tasks.
void register_experiment(CLI::App& app, Action& action, const std::vector<std::string>& argv);
void register_figure(CLI::App& app, Action& action);
void register_demo(CLI::App& app, Action& action);
void register_track(CLI::App& app, Action& action);
void register_serve(CLI::App& app, Action& action);
void register_robot_check(CLI::App& app, Action& action);
void register_plan(CLI::App& app, Action& action);
void register_fidelity(CLI::App& app, Action& action);
void register_robot_sim(CLI::App& app, Action& action);
void register_robot_key(CLI::App& app, Action& action);

}  // namespace pushbench::app
