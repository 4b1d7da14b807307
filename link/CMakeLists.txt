# The robot link: its protocols' bytes (docs/ROBOT_LINK.md). No engine, no sockets here yet;
# the engine never links this.
add_library(pushbench_link STATIC udp_protocol.cpp create2_oi.cpp)
add_library(pushbench::link ALIAS pushbench_link)
target_include_directories(pushbench_link PUBLIC ${PROJECT_SOURCE_DIR})
