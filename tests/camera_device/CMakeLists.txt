# A real V4L2 camera device: the kernel's vivid driver in a virtual machine, its output looped
# back to its capture (see v4l2_camera_test.sh).
add_executable(v4l2_feed v4l2_feed.cpp)
target_link_libraries(v4l2_feed PRIVATE pushbench_opencv)
add_test(NAME camera_device.v4l2_vivid
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/v4l2_camera_test.sh $<TARGET_FILE:pushbench> $<TARGET_FILE:v4l2_feed>
          ${PROJECT_SOURCE_DIR}/assets)
set_tests_properties(camera_device.v4l2_vivid PROPERTIES TIMEOUT 2400)
