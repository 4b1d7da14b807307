add_executable(pushbench main.cpp cli.cpp cmd_push.cpp cmd_check.cpp)
target_link_libraries(pushbench PRIVATE pushbench::control pushbench::sim
  CLI11::CLI11 nlohmann_json::nlohmann_json spdlog::spdlog)
