# libFuzzer targets. With PUSHBENCH_FUZZ (clang; scripts/fuzz.sh) each is a real fuzzer under
# ASan + UBSan; otherwise a replay of its committed corpus (corpus/NAME) that holds each input's
# outcome against outcomes/NAME.txt, run by ctest.
function(pushbench_fuzzer name)
  if(PUSHBENCH_FUZZ)
    add_executable(pushbench_fuzz_${name} ${name}_fuzz.cpp)
    target_link_options(pushbench_fuzz_${name} PRIVATE -fsanitize=fuzzer)
  else()
    add_executable(pushbench_fuzz_${name} ${name}_fuzz.cpp replay_main.cpp)
    # The outcomes recorded for the corpus (replay --record after a change meant so).
    add_test(NAME fuzz.${name}_corpus
      COMMAND pushbench_fuzz_${name} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name}
        ${CMAKE_CURRENT_SOURCE_DIR}/outcomes/${name}.txt)
  endif()
  target_link_libraries(pushbench_fuzz_${name} PRIVATE ${ARGN})
endfunction()

pushbench_fuzzer(router pushbench::router nlohmann_json::nlohmann_json)
pushbench_fuzzer(asset pushbench::scene)
pushbench_fuzzer(strategy pushbench::strategy)
pushbench_fuzzer(tracking_files pushbench::tracking)
pushbench_fuzzer(simulate pushbench::control)
pushbench_fuzzer(link pushbench::link_protocol)
pushbench_fuzzer(secure_link pushbench::link_protocol)
pushbench_fuzzer(connection pushbench::server Threads::Threads)
