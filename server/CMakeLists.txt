# The command socket. The router turns plain requests into session commands and answers, with
# no sockets (fuzzed and tested alone); the network side is Boost.Beast, whose types stay in
# server/net.
pushbench_module(router FOLDER server/router SOURCES router.cpp
  USES command
  PRIVATE_EXTERNAL nlohmann_json::nlohmann_json)
pushbench_module(server FOLDER server/net SOURCES server.cpp
  USES router
  EXTERNAL Threads::Threads
  PRIVATE_EXTERNAL Boost::headers spdlog::spdlog)
