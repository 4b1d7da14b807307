add_executable(pushbench_link_tests link_test.cpp udp_link_test.cpp udp_plant_test.cpp)
target_link_libraries(pushbench_link_tests PRIVATE pushbench::link GTest::gtest_main)
gtest_discover_tests(pushbench_link_tests DISCOVERY_TIMEOUT 60)
