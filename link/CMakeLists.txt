# The robot link (docs/ROBOT_LINK.md). The engine never links it.
# Messages of the UDP line protocol (PB1, and PB2's authenticated sessions) and the Create 2
# Open Interface, the robot's command rule, and the link key's file: plain bytes and rules, no
# sockets. libsodium stays in its .cpp files.
pushbench_module(link_protocol FOLDER link/protocol
  SOURCES udp_protocol.cpp secure_link.cpp link_key.cpp create2_oi.cpp robot_state.cpp
  USES core PRIVATE_EXTERNAL PkgConfig::SODIUM)
# The transports: a UDP socket and the controller's end of the UDP link, the serial port and
# pseudo-terminals (POSIX sockets and termios stay in these .cpp files).
pushbench_module(link_transport FOLDER link/transport
  SOURCES udp_socket.cpp udp_link.cpp serial_port.cpp
  USES link_protocol core)
# The plants the rig drives over a link: real time, the link's faults, the bump check.
pushbench_module(link_plant FOLDER link/plant
  SOURCES link_plant.cpp udp_plant.cpp create2_plant.cpp
  USES link_protocol link_transport control)
