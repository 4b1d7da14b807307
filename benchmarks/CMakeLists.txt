find_package(benchmark REQUIRED)
add_executable(pushbench_bench sim_bench.cpp strategy_bench.cpp)
target_link_libraries(pushbench_bench PRIVATE pushbench::collect pushbench::control benchmark::benchmark_main)
