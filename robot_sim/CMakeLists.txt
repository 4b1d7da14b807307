# The robot's side of the link, simulated (pushbench robot-sim): the table stepped on a clock it
# is given, its robot behind the UDP protocol or as a Create 2 on a pseudo-terminal.
pushbench_module(robot_sim FOLDER robot_sim SOURCES robot_sim.cpp create2_sim.cpp
  USES sim link_protocol link_transport)
