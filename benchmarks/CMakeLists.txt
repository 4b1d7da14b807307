find_package(benchmark REQUIRED)
add_executable(pushbench_bench sim_bench.cpp)
target_link_libraries(pushbench_bench PRIVATE pushbench::control benchmark::benchmark_main)
