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

# The simulated ceiling camera (CPU-filled canvases, AprilTag codes, lens, noise) and the
# camera rig: GL-free, between the engine and the renderer, so that a build without GL still
# runs the camera in the loop (tests/camera links nothing else).
add_library(pushbench_camera STATIC canvas.cpp hard_raster.cpp camera_renderer.cpp camera_thread.cpp mjpeg.cpp live_source.cpp)
add_library(pushbench::camera ALIAS pushbench_camera)
target_include_directories(pushbench_camera PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(pushbench_camera PUBLIC pushbench::control PRIVATE pushbench_opencv Threads::Threads)

# GCC 12 reports false maybe-uninitialized warnings when std::variant members are moved.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  set_source_files_properties(canvas.cpp PROPERTIES COMPILE_OPTIONS -Wno-maybe-uninitialized)
endif()

if(NOT PUSHBENCH_BUILD_RENDER)
  return()
endif()

# The off-screen renderer: GL contexts, canvas rasterizer and SVG writer, image and video sinks,
# the workbench view and figures. Links GL, ImGui and OpenCV; the engine links none of them.

find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(EGL REQUIRED IMPORTED_TARGET egl)
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)

add_library(pushbench_render STATIC
  gl_context.cpp gl_osmesa.cpp gl_egl.cpp raster.cpp svg.cpp image_io.cpp sink.cpp
  workbench_view.cpp panels.cpp figures.cpp recorder.cpp snapshot.cpp video_source.cpp)
add_library(pushbench::render ALIAS pushbench_render)
target_include_directories(pushbench_render PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(pushbench_render
  PUBLIC pushbench::camera pushbench::scene pushbench::strategy pushbench::control
  PRIVATE PkgConfig::OSMESA PkgConfig::EGL PkgConfig::IMGUI pushbench_opencv nlohmann_json::nlohmann_json)
