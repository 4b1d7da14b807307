# The GL renderer: off-screen contexts and the canvas rasteriser (gl/), the workbench view,
# its panels and recordings (view/), the figures (figures/). Links GL and ImGui; the engine and
# the camera link neither.
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(EGL REQUIRED IMPORTED_TARGET egl)
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)

pushbench_module(render_gl FOLDER render/gl
  SOURCES gl_context.cpp gl_osmesa.cpp gl_egl.cpp raster.cpp
  USES draw core
  PRIVATE_EXTERNAL PkgConfig::OSMESA PkgConfig::EGL PkgConfig::IMGUI)
pushbench_module(render_view FOLDER render/view
  SOURCES workbench_view.cpp panels.cpp recorder.cpp snapshot.cpp
  USES render_gl media api
  PRIVATE_EXTERNAL PkgConfig::IMGUI)
pushbench_module(render_figures FOLDER render/figures
  SOURCES figure_parts.cpp strategy_figures.cpp path_figures.cpp chart_figures.cpp
  USES render_view scene strategy)
