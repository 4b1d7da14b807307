# The robot link (docs/ROBOT_LINK.md). The engine never links it.
# Messages of the UDP line protocol and the Create 2 Open Interface, and the robot's command
# rule: plain bytes and rules, no I/O.
pushbench_module(link_protocol FOLDER link/protocol
  SOURCES udp_protocol.cpp create2_oi.cpp robot_state.cpp)
# The transports: a UDP socket and the controller's end of the UDP link, the serial port and
# pseudo-terminals (POSIX sockets and termios stay in these .cpp files).
pushbench_module(link_transport FOLDER link/transport
  SOURCES udp_socket.cpp udp_link.cpp serial_port.cpp
  USES link_protocol core)
# The plants the rig drives over a link: real time, the link's faults, the bump check.
pushbench_module(link_plant FOLDER link/plant
  SOURCES link_plant.cpp udp_plant.cpp create2_plant.cpp
  USES link_protocol link_transport control)
