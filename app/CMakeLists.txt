add_executable(pushbench main.cpp cli.cpp cmd_push.cpp cmd_check.cpp cmd_collect.cpp cmd_deliver.cpp cmd_experiment.cpp journal.cpp
  render_flags.cpp results_io.cpp jobs.cpp cmd_figure.cpp cmd_demo.cpp cmd_track.cpp)
target_link_libraries(pushbench PRIVATE pushbench::session pushbench::render pushbench::experiment pushbench::collect pushbench::deliver pushbench::control pushbench::sim
  CLI11::CLI11 nlohmann_json::nlohmann_json spdlog::spdlog)
