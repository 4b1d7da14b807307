# The simulated camera in the loop, linked without the GL renderer: this executable is the
# proof that pushbench::camera needs no GL, ImGui or display.
add_executable(pushbench_camera_tests camera_test.cpp camera_tracking_test.cpp live_source_test.cpp)
target_link_libraries(pushbench_camera_tests PRIVATE pushbench::camera pushbench::deliver GTest::gtest_main)
target_compile_definitions(pushbench_camera_tests PRIVATE PUSHBENCH_TEST_DATA="${PROJECT_SOURCE_DIR}/tests/data")
gtest_discover_tests(pushbench_camera_tests DISCOVERY_TIMEOUT 60)
# ... and the linker agrees: the executable needs no GL, EGL, OSMesa or ImGui library. (Its
# direct needs only: Debian's libopencv_core itself needs libGLX for OpenGL interop, a
# library no pushbench code calls.)
add_test(NAME camera.links_no_gl
  COMMAND sh -c "readelf -d $<TARGET_FILE:pushbench_camera_tests> | grep NEEDED | grep -q opencv_core && ! readelf -d $<TARGET_FILE:pushbench_camera_tests> | grep NEEDED | grep -iE 'libGL|libEGL|OSMesa|imgui'")
