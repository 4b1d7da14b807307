# The command socket: the router (no sockets; fuzzed and tested alone) and the Beast server.
add_library(pushbench_router STATIC router.cpp)
target_include_directories(pushbench_router PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(pushbench_router PUBLIC pushbench::commands PRIVATE nlohmann_json::nlohmann_json)
add_library(pushbench_server STATIC server.cpp workbench.cpp serve_app.cpp)
target_include_directories(pushbench_server PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(pushbench_server PUBLIC pushbench_router pushbench::session pushbench::render Threads::Threads
  PRIVATE Boost::headers nlohmann_json::nlohmann_json spdlog::spdlog)

# The simulated robot behind the UDP robot link (pushbench robot-sim).
add_library(pushbench_robot_sim STATIC robot_sim.cpp create2_sim.cpp)
target_include_directories(pushbench_robot_sim PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(pushbench_robot_sim PUBLIC pushbench::sim pushbench::link pushbench::camera)

add_executable(pushbench main.cpp cmd_fidelity.cpp cmd_serve.cpp cli.cpp cmd_push.cpp cmd_check.cpp cmd_collect.cpp cmd_deliver.cpp cmd_experiment.cpp journal.cpp
  render_flags.cpp results_io.cpp jobs.cpp cmd_figure.cpp cmd_demo.cpp cmd_track.cpp cmd_plan.cpp cmd_robot_sim.cpp cmd_robot_check.cpp hardware.cpp
  cmd_generate.cpp)
target_link_libraries(pushbench PRIVATE pushbench::fidelity pushbench_robot_sim pushbench::link pushbench::camera pushbench_server pushbench::session pushbench::render pushbench::experiment pushbench::collect pushbench::deliver pushbench::control pushbench::sim
  CLI11::CLI11 nlohmann_json::nlohmann_json spdlog::spdlog)
