find_package(benchmark REQUIRED)
add_executable(pushbench_bench sim_bench.cpp strategy_bench.cpp)
target_link_libraries(pushbench_bench PRIVATE pushbench::collect benchmark::benchmark_main)
add_executable(pushbench_plan_bench plan_bench.cpp)
target_link_libraries(pushbench_plan_bench PRIVATE pushbench::deliver pushbench_test_util
  benchmark::benchmark_main)
# The robot link: round trips over loopback and the messages alone, PB1 against PB2.
add_executable(pushbench_link_bench link_bench.cpp)
target_link_libraries(pushbench_link_bench PRIVATE pushbench::link_transport benchmark::benchmark_main)
if(PUSHBENCH_BUILD_RENDER)
  add_executable(pushbench_render_bench render_bench.cpp)
  target_link_libraries(pushbench_render_bench PRIVATE pushbench::render_figures pushbench::camera
    pushbench::deliver pushbench::collect benchmark::benchmark_main)
endif()
if(PUSHBENCH_BUILD_APP)
  # `pushbench serve` end to end: round trips, frames per viewer, deadlines, CPU per viewer.
  add_executable(pushbench_serve_bench serve_bench.cpp)
  target_link_libraries(pushbench_serve_bench PRIVATE pushbench_test_util pushbench::server pushbench::core
    Boost::headers
    nlohmann_json::nlohmann_json Threads::Threads)
endif()

# MuJoCo on the canonical pushes, beside pushbench and the oracle. Built only where
# libmujoco-dev is installed; Debian's mujocoConfig.cmake names /usr/include/libqhull_r, which
# the package does not ship, so the header and library are found directly.
find_path(MUJOCO_INCLUDE_DIR mujoco/mujoco.h)
find_library(MUJOCO_LIB mujoco)
if(MUJOCO_INCLUDE_DIR AND MUJOCO_LIB)
  add_executable(pushbench_mujoco_fidelity mujoco_fidelity.cpp)
  target_include_directories(pushbench_mujoco_fidelity SYSTEM PRIVATE ${MUJOCO_INCLUDE_DIR})
  target_link_libraries(pushbench_mujoco_fidelity PRIVATE pushbench::fidelity pushbench::control
    ${MUJOCO_LIB})
else()
  message(WARNING "libmujoco-dev not found: the MuJoCo fidelity benchmark "
    "(pushbench_mujoco_fidelity) is not built; scripts/install-deps.sh installs it")
endif()
