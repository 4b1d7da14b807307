cmake_minimum_required(VERSION 3.25)
project(pushbench VERSION 0.1.0 LANGUAGES CXX)

option(PUSHBENCH_BUILD_RENDER "Build the off-screen renderer (render/)" ON)
option(PUSHBENCH_BUILD_APP "Build the pushbench executable (app/)" ON)
option(PUSHBENCH_BUILD_TESTS "Build the GoogleTest suites (tests/)" ON)
option(PUSHBENCH_BUILD_BENCHMARKS "Build the Google Benchmark suites (benchmarks/)" ON)
option(PUSHBENCH_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
option(PUSHBENCH_WERROR "Treat warnings as errors (on in CI)" OFF)
option(PUSHBENCH_FUZZ "Build the libFuzzer targets (clang, ASan + UBSan; scripts/fuzz.sh)" OFF)
# Real photographs of AprilTags for the tests (Debian package visp-images-data).
set(PUSHBENCH_VISP_IMAGES "/usr/share/visp-images-data/ViSP-images" CACHE PATH "ViSP-images data directory")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

# Same binary + same seed = same result: no fused multiply-add contraction.
# -fno-math-errno: sqrt need not set errno, so it can vectorise; results are unchanged.
add_compile_options(-Wall -Wextra -ffp-contract=off -fno-math-errno)
# GCC 12 reports -Wrestrict for `"literal" + std::string` inside libstdc++ (GCC bug 105329).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  add_compile_options(-Wno-restrict)
endif()
if(PUSHBENCH_WERROR)
  add_compile_options(-Werror)
endif()
if(PUSHBENCH_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()
if(PUSHBENCH_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(box2d REQUIRED)
find_package(CGAL REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)
find_package(spdlog REQUIRED)
find_package(Threads REQUIRED)
find_package(apriltag REQUIRED)
find_package(Boost 1.74 REQUIRED)  # Beast and Asio (header-only): the command socket

# Where the shipped assets live; the app also honours $PUSHBENCH_ASSETS.
set(PUSHBENCH_ASSET_DIR "${CMAKE_CURRENT_SOURCE_DIR}/assets")

add_subdirectory(engine)
add_subdirectory(link)
# render/ always builds the GL-free simulated camera; the GL renderer only when asked for.
add_subdirectory(render)
if(PUSHBENCH_BUILD_APP)
  add_subdirectory(app)
endif()
if(PUSHBENCH_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(PUSHBENCH_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
