# The pushbench executable: the CLI (main, flag helpers, the rigs the flags describe) and one
# file per subcommand in commands/.
add_executable(pushbench main.cpp cli.cpp hardware.cpp jobs.cpp render_flags.cpp
  commands/check.cpp commands/collect.cpp commands/deliver.cpp commands/demo.cpp
  commands/fidelity.cpp commands/figure.cpp commands/figure_layout.cpp commands/generate.cpp commands/plan.cpp
  commands/push.cpp commands/robot_check.cpp commands/robot_key.cpp commands/robot_sim.cpp commands/serve.cpp
  commands/track.cpp
  commands/experiment/experiment.cpp commands/experiment/common.cpp
  commands/experiment/table.cpp commands/experiment/headings.cpp
  commands/experiment/obstacles.cpp commands/experiment/learning.cpp
  commands/experiment/transfer.cpp commands/experiment/merge.cpp
  commands/experiment/placement.cpp commands/experiment/slurm.cpp
  commands/experiment/status.cpp)
pushbench_expose(pushbench PRIVATE app)
target_link_libraries(pushbench PRIVATE pushbench::fidelity pushbench::robot_sim pushbench::link_plant
  pushbench::camera pushbench::serve pushbench::report pushbench::render_figures
  CLI11::CLI11 nlohmann_json::nlohmann_json spdlog::spdlog)
