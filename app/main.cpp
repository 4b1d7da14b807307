// pushbench: learn pushing strategies and deliver irregular objects (Lau et al., ICRA 2011).
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <cstdio>
#include <exception>
#include <string>

#include "app/cli.h"
#include "draw/image.h"
#include "engine/control/plant.h"
#include "engine/core/error.h"

int main(int argc, char** argv) {
  using namespace pushbench;
  spdlog::set_pattern("[%l] %v");
  spdlog::set_default_logger(spdlog::stderr_color_mt("pushbench"));
  CLI::App app{
      "pushbench: a workbench for robots that push irregular objects.\n"
      "Exit codes: 0 success, 1 the job ran but failed, 2 bad input."};
  app.require_subcommand(1);
  app.set_version_flag("--version", "pushbench 0.1.0");
  app::Action action;
  app::register_push(app, action);
  app::register_check(app, action);
  app::register_generate(app, action);
  app::register_collect(app, action);
  app::register_deliver(app, action);
  app::register_experiment(app, action, {argv, argv + argc});
  app::register_figure(app, action);
  app::register_demo(app, action);
  app::register_track(app, action);
  app::register_serve(app, action);
  app::register_plan(app, action);
  app::register_fidelity(app, action);
  app::register_robot_sim(app, action);
  app::register_robot_check(app, action);
  app::register_robot_key(app, action);
  if (const std::string flag = app::empty_flag_value(argc, argv); !flag.empty()) {
    std::fprintf(stderr, "pushbench: error: %s: empty value after '=' (give %s=VALUE)\n",
                 flag.c_str(), flag.c_str());
    return app::kBadInput;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "pushbench: error: %s (see --help)\n", e.what());
    return app::kBadInput;
  }
  try {
    return action ? action() : app::kBadInput;
  } catch (const InputError& e) {
    std::fprintf(stderr, "pushbench: error: %s\n", e.what());
    return app::kBadInput;
  } catch (const PlantFault& e) {
    // The robot link was lost, or the robot hit something: the robot was told to stop.
    std::fprintf(stderr, "pushbench: error: %s\n", e.what());
    return app::kJobFailed;
  } catch (const draw::RenderError& e) {
    // Rendering fails on the environment or the outputs asked for (codec, GL, font).
    std::fprintf(stderr, "pushbench: error: %s\n", e.what());
    return app::kBadInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pushbench: internal error: %s\n", e.what());
    return app::kInternal;
  }
}
