# The command socket. The router turns plain requests into session commands and answers, with
# no sockets (fuzzed and tested alone); the network side is Boost.Beast, whose types stay in
# server/net.
pushbench_module(router FOLDER server/router SOURCES http.cpp access.cpp api_json.cpp router.cpp
  USES api
  PRIVATE_EXTERNAL nlohmann_json::nlohmann_json)
pushbench_module(server FOLDER server/net SOURCES server.cpp http_connection.cpp
  USES router
  EXTERNAL Threads::Threads
  PRIVATE_EXTERNAL Boost::headers spdlog::spdlog OpenSSL::SSL OpenSSL::Crypto)
