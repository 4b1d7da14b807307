# The router's libFuzzer target. With PUSHBENCH_FUZZ (clang; scripts/fuzz.sh) it is a real fuzzer
# under ASan + UBSan; otherwise a replay of the committed corpus, run by ctest.
if(PUSHBENCH_FUZZ)
  add_executable(pushbench_fuzz_router router_fuzz.cpp)
  target_link_options(pushbench_fuzz_router PRIVATE -fsanitize=fuzzer)
else()
  add_executable(pushbench_fuzz_router router_fuzz.cpp replay_main.cpp)
  add_test(NAME fuzz.router_corpus COMMAND pushbench_fuzz_router ${CMAKE_CURRENT_SOURCE_DIR}/corpus/router)
endif()
target_link_libraries(pushbench_fuzz_router PRIVATE pushbench_router nlohmann_json::nlohmann_json)
