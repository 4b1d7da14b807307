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
find_package(OpenSSL REQUIRED)     # TLS for the command socket (serve --tls-cert)
find_package(PkgConfig REQUIRED)
pkg_check_modules(SODIUM REQUIRED IMPORTED_TARGET libsodium)  # the robot link's MACs and keys

# Where the shipped assets live; the app also honours $PUSHBENCH_ASSETS.
set(PUSHBENCH_ASSET_DIR "${CMAKE_CURRENT_SOURCE_DIR}/assets")

# Debian ships OpenCV's components without CMake or pkg-config files (those come with the
# heavy libopencv-dev meta package), so find the headers and the four libraries directly.
find_path(OPENCV_INCLUDE_DIR opencv2/core.hpp PATH_SUFFIXES opencv4 REQUIRED)
foreach(m core imgproc imgcodecs videoio)
  find_library(OPENCV_${m}_LIB opencv_${m} REQUIRED)
  list(APPEND OPENCV_LIBS ${OPENCV_${m}_LIB})
endforeach()
add_library(pushbench_opencv INTERFACE)
target_include_directories(pushbench_opencv SYSTEM INTERFACE ${OPENCV_INCLUDE_DIR})
target_link_libraries(pushbench_opencv INTERFACE ${OPENCV_LIBS})

# The house (docs/DESIGN.md section 2): one module per folder, each may use only what it names.
include(cmake/modules.cmake)
# The helpers the tests and benchmarks share: tests/test_util.h (shipped assets, temporary
# folders) and the test folders' own headers, included as "tests/...".
add_library(pushbench_test_util INTERFACE)
pushbench_expose(pushbench_test_util INTERFACE tests)
target_compile_definitions(pushbench_test_util INTERFACE
  PUSHBENCH_TEST_DATA="${PROJECT_SOURCE_DIR}/tests/data"
  PUSHBENCH_VISP_IMAGES="${PUSHBENCH_VISP_IMAGES}")
add_subdirectory(engine)
add_subdirectory(link)
add_subdirectory(draw)
add_subdirectory(media)
add_subdirectory(camera)
add_subdirectory(robot_sim)
add_subdirectory(server)
# The GL renderer, and what needs it (the served workbench, the executable), only when asked for.
if(PUSHBENCH_BUILD_RENDER)
  add_subdirectory(render)
  add_subdirectory(serve)
  if(PUSHBENCH_BUILD_APP)
    add_subdirectory(app)
  endif()
endif()
if(PUSHBENCH_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(PUSHBENCH_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
pushbench_write_modules()
