find_package(GTest REQUIRED)
include(GoogleTest)
add_executable(pushbench_tests
  engine/core/polygon_test.cpp
  engine/scene/validation_test.cpp
  engine/scene/random_object_test.cpp
  engine/sim/decompose_test.cpp
  engine/sim/friction_test.cpp
  engine/sim/push_physics_test.cpp
  engine/sim/perturb_test.cpp
  engine/sim/free_steps_test.cpp
  engine/fidelity/analytic_test.cpp
  engine/fidelity/pushes_test.cpp
  engine/control/motion_test.cpp
  engine/control/determinism_test.cpp
  engine/strategy/strategy_test.cpp
  engine/strategy/regression_test.cpp
  engine/strategy/coverage_test.cpp
  engine/collect/collect_test.cpp
  engine/deliver/deliver_test.cpp
  engine/deliver/planned_test.cpp
  engine/experiment/experiment_test.cpp
  engine/session/session_test.cpp
  engine/plan/planner_test.cpp)
target_link_libraries(pushbench_tests PRIVATE pushbench::fidelity pushbench::plan pushbench::session pushbench::experiment pushbench::collect pushbench::deliver
  pushbench::control pushbench::sim GTest::gtest_main)
target_compile_definitions(pushbench_tests PRIVATE PUSHBENCH_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
gtest_discover_tests(pushbench_tests DISCOVERY_TIMEOUT 60)

add_subdirectory(link)
if(PUSHBENCH_BUILD_APP)
  add_subdirectory(fuzz)
  add_subdirectory(app)
  add_subdirectory(camera_device)
endif()
add_subdirectory(camera)
if(PUSHBENCH_BUILD_RENDER)
  add_subdirectory(render)
endif()
