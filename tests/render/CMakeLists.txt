# Render tests in their own executable: the engine suites link no GL.
add_executable(pushbench_render_tests raster_test.cpp io_test.cpp snapshot_test.cpp figures_test.cpp hard_raster_test.cpp photo_test.cpp real_photo_test.cpp panels_test.cpp)
target_link_libraries(pushbench_render_tests PRIVATE pushbench::render pushbench::deliver pushbench::control pushbench_opencv GTest::gtest_main)
target_compile_definitions(pushbench_render_tests PRIVATE
  PUSHBENCH_TEST_DATA="${PROJECT_SOURCE_DIR}/tests/data"
  PUSHBENCH_SNAPSHOT_DIR="${PROJECT_SOURCE_DIR}/tests/snapshots"
  PUSHBENCH_SNAPSHOT_OUT="${CMAKE_BINARY_DIR}/snapshot-failures"
  PUSHBENCH_VISP_IMAGES="${PUSHBENCH_VISP_IMAGES}")
gtest_discover_tests(pushbench_render_tests DISCOVERY_TIMEOUT 60)
