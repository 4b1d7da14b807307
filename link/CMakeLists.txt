# The robot link (docs/ROBOT_LINK.md): its protocols' messages, the robot's command rule, and
# the UDP transport (POSIX sockets inside udp_socket.cpp). The engine never links this.
add_library(pushbench_link STATIC udp_protocol.cpp create2_oi.cpp robot_state.cpp udp_socket.cpp
  udp_link.cpp link_plant.cpp udp_plant.cpp serial_port.cpp create2_plant.cpp)
add_library(pushbench::link ALIAS pushbench_link)
target_include_directories(pushbench_link PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(pushbench_link PUBLIC pushbench::control)
