# 2-D pictures without GL: canvases (plain lists of shapes), the RGBA image they become, the CPU
# rasteriser of hard-edged canvases (the simulated camera's) and the SVG writer.
pushbench_module(draw FOLDER draw SOURCES canvas.cpp hard_raster.cpp svg.cpp)
# GCC 12 reports false maybe-uninitialized warnings when std::variant members are moved.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  set_source_files_properties(canvas.cpp PROPERTIES COMPILE_OPTIONS -Wno-maybe-uninitialized)
endif()
