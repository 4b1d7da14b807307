# One library per module; link lines enforce the dependency direction
#   core <- scene <- sim <- tracking <- control
#   core <- strategy <- control
#   core <- plan <- control
# Nothing here links GL, ImGui or HTTP.
function(pushbench_module name)
  cmake_parse_arguments(M "" "" "SOURCES;DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(pushbench_${name} STATIC ${M_SOURCES})
  add_library(pushbench::${name} ALIAS pushbench_${name})
  target_include_directories(pushbench_${name} PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(pushbench_${name} PUBLIC ${M_DEPS} PRIVATE ${M_PRIVATE_DEPS})
endfunction()

pushbench_module(core SOURCES core/polygon.cpp core/atomic_file.cpp)
pushbench_module(scene
  SOURCES scene/object_def.cpp scene/scene_def.cpp scene/json_reader.cpp scene/assets.cpp
    scene/random_object.cpp
  DEPS pushbench::core
  PRIVATE_DEPS nlohmann_json::nlohmann_json)
target_compile_definitions(pushbench_scene PRIVATE PUSHBENCH_ASSET_DIR="${PUSHBENCH_ASSET_DIR}")
pushbench_module(sim
  SOURCES sim/decompose.cpp sim/support.cpp sim/world.cpp sim/perturb.cpp
  DEPS pushbench::scene
  PRIVATE_DEPS box2d::box2d CGAL::CGAL)
pushbench_module(tracking
  SOURCES tracking/truth_tracker.cpp tracking/camera_model.cpp tracking/tag_detector.cpp
    tracking/apriltag_tracker.cpp tracking/calibrate.cpp
  DEPS pushbench::sim
  PRIVATE_DEPS apriltag::apriltag apriltag::apriltag-utils Eigen3::Eigen nlohmann_json::nlohmann_json)
pushbench_module(strategy SOURCES strategy/sample.cpp strategy/strategy.cpp strategy/regression.cpp
  strategy/coverage.cpp
  DEPS pushbench::core)
# Planning the object's way among obstacles; OMPL stays inside plan/planner.cpp. Debian's
# omplConfig.cmake lists Boost's and ODE's development symlinks, which libompl-dev does not
# pull in; libompl.so carries its own runtime dependencies, so find it and its headers directly.
find_path(OMPL_INCLUDE_DIR ompl/config.h PATH_SUFFIXES ompl-1.5 REQUIRED)
find_library(OMPL_LIB ompl REQUIRED)
pushbench_module(plan SOURCES plan/planner.cpp DEPS pushbench::core
  PRIVATE_DEPS ${OMPL_LIB} Eigen3::Eigen)
target_include_directories(pushbench_plan SYSTEM PRIVATE ${OMPL_INCLUDE_DIR})
pushbench_module(control
  SOURCES control/plant.cpp control/rig.cpp control/motion.cpp control/push.cpp control/scenario.cpp control/manoeuvre.cpp
    control/reposition.cpp
  DEPS pushbench::tracking pushbench::strategy pushbench::plan)
pushbench_module(deliver SOURCES deliver/deliver.cpp deliver/dipole.cpp deliver/planned.cpp
  DEPS pushbench::control)
pushbench_module(collect SOURCES collect/collect.cpp DEPS pushbench::deliver)

# The job runner with its command queue (pushbench serve, batch deliver); links no networking.
pushbench_module(commands SOURCES session/commands.cpp DEPS pushbench::strategy)
pushbench_module(session SOURCES session/session.cpp DEPS pushbench::commands pushbench::collect Threads::Threads)

pushbench_module(experiment SOURCES experiment/experiment.cpp DEPS pushbench::collect Threads::Threads)

# Quasi-static pushing computed from the pressure distribution: the oracle of `pushbench fidelity`.
pushbench_module(fidelity SOURCES fidelity/analytic.cpp fidelity/pushes.cpp fidelity/paths.cpp DEPS pushbench::sim
  PRIVATE_DEPS nlohmann_json::nlohmann_json)
