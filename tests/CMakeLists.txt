# The tests. Each module's own tests are one executable that links that module and nothing it
# may not use (pushbench_module_tests, cmake/modules.cmake); two suites of scenarios cross
# modules on purpose and say so: tests/scenarios (jobs of the engine, as a user runs them) and
# tests/frames (pictures of simulated scenes: the GL renderer, the figures, the goldens).
find_package(GTest REQUIRED)
include(GoogleTest)

# Discovers the GoogleTest cases of pushbench_NAME_tests.
function(pushbench_discover name)
  gtest_discover_tests(pushbench_${name}_tests DISCOVERY_TIMEOUT 60 ${ARGN})
endfunction()

# --- the engine's modules ---
set(E ${CMAKE_CURRENT_SOURCE_DIR}/engine)
pushbench_module_tests(core SOURCES ${E}/core/polygon_test.cpp ${E}/core/way_round_test.cpp ${E}/core/overlap_test.cpp
  ${E}/core/stats_test.cpp)
pushbench_module_tests(scene SOURCES ${E}/scene/validation_test.cpp ${E}/scene/random_object_test.cpp
  ${E}/scene/random_scene_test.cpp)
pushbench_module_tests(sim SOURCES ${E}/sim/decompose_test.cpp ${E}/sim/friction_test.cpp
  ${E}/sim/push_physics_test.cpp ${E}/sim/perturb_test.cpp ${E}/sim/free_steps_test.cpp
  ${E}/sim/world_test.cpp)
pushbench_module_tests(strategy SOURCES ${E}/strategy/strategy_test.cpp
  ${E}/strategy/regression_test.cpp ${E}/strategy/coverage_test.cpp USES scene)
pushbench_module_tests(plan SOURCES ${E}/plan/planner_test.cpp USES scene)
pushbench_module_tests(fidelity SOURCES ${E}/fidelity/analytic_test.cpp ${E}/fidelity/pushes_test.cpp)
pushbench_module_tests(control SOURCES ${E}/control/motion_test.cpp ${E}/control/manoeuvre_test.cpp
  ${E}/control/determinism_test.cpp)
pushbench_module_tests(collect SOURCES ${E}/collect/collect_test.cpp)
pushbench_module_tests(experiment SOURCES ${E}/experiment/experiment_test.cpp
  ${E}/experiment/progress_test.cpp)
pushbench_module_tests(report SOURCES ${E}/report/report_test.cpp)
pushbench_module_tests(session SOURCES ${E}/session/session_test.cpp ${E}/session/pacer_test.cpp
  ${E}/session/admission_test.cpp)
pushbench_module_tests(api SOURCES ${E}/api/params_test.cpp)
foreach(m core scene sim strategy plan fidelity control collect experiment report session api)
  pushbench_discover(${m})
endforeach()

# --- the robot link and the simulated robot ---
set(L ${CMAKE_CURRENT_SOURCE_DIR}/link)
pushbench_module_tests(link_protocol SOURCES ${L}/link_test.cpp ${L}/secure_link_test.cpp)
pushbench_module_tests(link_transport SOURCES ${L}/udp_link_test.cpp)
pushbench_module_tests(link_plant SOURCES ${L}/link_plant_test.cpp ${L}/udp_plant_test.cpp
  ${L}/create2_plant_test.cpp)
pushbench_module_tests(robot_sim SOURCES robot_sim/robot_sim_test.cpp)
foreach(m link_protocol link_transport link_plant robot_sim)
  pushbench_discover(${m})
endforeach()

# --- the command socket's router, without sockets ---
pushbench_module_tests(router SOURCES server/router_test.cpp EXTERNAL nlohmann_json::nlohmann_json)
pushbench_discover(router)

# --- the camera, without GL: this executable is the proof that the camera needs no GL ---
set(C ${CMAKE_CURRENT_SOURCE_DIR}/camera)
pushbench_module_tests(camera SOURCES ${C}/camera_test.cpp ${C}/live_source_test.cpp
  ${C}/photo_test.cpp ${C}/real_photo_test.cpp ${C}/marker_refiner_test.cpp
  EXTERNAL pushbench_opencv)
pushbench_discover(camera)
# ... and the linker agrees: the executable needs no GL, EGL, OSMesa or ImGui library. (Its
# direct needs only: Debian's libopencv_core itself needs libGLX for OpenGL interop, a
# library no pushbench code calls.)
add_test(NAME camera.links_no_gl
  COMMAND sh -c "readelf -d $<TARGET_FILE:pushbench_camera_tests> | grep NEEDED | grep -q opencv_core && ! readelf -d $<TARGET_FILE:pushbench_camera_tests> | grep NEEDED | grep -iE 'libGL|libEGL|OSMesa|imgui'")

# --- scenarios: the engine's jobs across its modules (collect then deliver, sweeps, the camera
# in the loop) ---
set(S ${CMAKE_CURRENT_SOURCE_DIR}/scenarios)
add_executable(pushbench_scenarios_tests ${S}/deliver_test.cpp ${S}/planned_test.cpp
  ${S}/camera_tracking_test.cpp ${S}/obstacle_scenes_test.cpp ${S}/layouts_test.cpp
  ${S}/way_test.cpp)
target_link_libraries(pushbench_scenarios_tests PRIVATE pushbench::experiment pushbench::camera
  pushbench_test_util GTest::gtest_main)
pushbench_discover(scenarios)

add_subdirectory(fuzz)
if(PUSHBENCH_BUILD_RENDER)
  # --- frames: the GL renderer, the figures and the snapshot goldens, on simulated scenes ---
  set(F ${CMAKE_CURRENT_SOURCE_DIR}/frames)
  add_executable(pushbench_frames_tests ${F}/raster_test.cpp ${F}/io_test.cpp ${F}/snapshot_test.cpp
    ${F}/figures_test.cpp ${F}/hard_raster_test.cpp ${F}/panels_test.cpp)
  target_link_libraries(pushbench_frames_tests PRIVATE pushbench::render_figures pushbench::camera
    pushbench::deliver pushbench_opencv pushbench_test_util GTest::gtest_main)
  target_compile_definitions(pushbench_frames_tests PRIVATE
    PUSHBENCH_SNAPSHOT_DIR="${PROJECT_SOURCE_DIR}/tests/snapshots"
    PUSHBENCH_SNAPSHOT_OUT="${CMAKE_BINARY_DIR}/snapshot-failures")
  pushbench_discover(frames)

  # --- pushbench serve: the command socket through real sockets on an ephemeral port ---
  pushbench_module_tests(serve SOURCES server/server_test.cpp server/server_load_test.cpp
    EXTERNAL Boost::headers
    nlohmann_json::nlohmann_json)
  target_link_libraries(pushbench_serve_tests PRIVATE pushbench::server)
  pushbench_discover(serve)
endif()

# The layering: the modules CMake builds and what each may use are those of docs/DESIGN.md.
add_test(NAME layering.design COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/check-layering.sh
  ${CMAKE_BINARY_DIR}/modules.txt ${PROJECT_SOURCE_DIR}/docs/DESIGN.md)

if(PUSHBENCH_BUILD_APP AND PUSHBENCH_BUILD_RENDER)
  add_subdirectory(app)
  add_subdirectory(camera_device)
endif()

# ... and the include path holds it: a module reaches the headers of what it uses, never one
# above it or beside it. (module, a header it may include, one it may not)
foreach(probe
    "plan|engine/core/polygon.h|engine/deliver/deliver.h"
    "control|engine/plan/planner.h|engine/collect/collect.h"
    "deliver|engine/sim/world.h|engine/session/session.h"
    "camera|engine/control/rig.h|render/gl/raster.h"
    "router|engine/api/commands.h|engine/session/session.h"
    "link_transport|link/protocol/udp_protocol.h|link/plant/udp_plant.h"
    "media|draw/image.h|camera/sim_camera.h")
  string(REPLACE "|" ";" p "${probe}")
  list(GET p 0 m)
  list(GET p 1 ok)
  list(GET p 2 bad)
  add_test(NAME layering.includes_${m}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/layering/include_probe.sh ${CMAKE_CXX_COMPILER}
      "$<JOIN:$<TARGET_PROPERTY:pushbench_${m},INCLUDE_DIRECTORIES>,:>" ${ok} ${bad})
endforeach()
