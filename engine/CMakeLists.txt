# The engine: headless modules, each one folder and one library (cmake/modules.cmake). Nothing
# here links GL, ImGui, OpenCV or any networking.

pushbench_module(core FOLDER engine/core SOURCES polygon.cpp way_round.cpp overlap.cpp atomic_file.cpp stats.cpp
  clock.cpp
  EXTERNAL Threads::Threads
  PRIVATE_EXTERNAL Boost::headers)
pushbench_module(scene FOLDER engine/scene
  SOURCES object_def.cpp scene_def.cpp json_reader.cpp assets.cpp random_object.cpp random_scene.cpp
    hard_layouts.cpp
  USES core
  PRIVATE_EXTERNAL nlohmann_json::nlohmann_json)
target_compile_definitions(pushbench_scene PRIVATE PUSHBENCH_ASSET_DIR="${PUSHBENCH_ASSET_DIR}")
pushbench_module(sim FOLDER engine/sim
  SOURCES decompose.cpp support.cpp world.cpp perturb.cpp
  USES scene
  PRIVATE_EXTERNAL box2d::box2d CGAL::CGAL)
pushbench_module(tracking FOLDER engine/tracking
  SOURCES camera_model.cpp tag_detector.cpp marker_refiner.cpp apriltag_tracker.cpp calibrate.cpp
  USES scene
  PRIVATE_EXTERNAL apriltag::apriltag apriltag::apriltag-utils Eigen3::Eigen
    nlohmann_json::nlohmann_json)
pushbench_module(strategy FOLDER engine/strategy
  SOURCES sample.cpp strategy.cpp regression.cpp coverage.cpp
  USES core)
# Planning the object's way among obstacles; OMPL stays inside the plan module's .cpp files.
# Debian's omplConfig.cmake lists Boost's and ODE's development symlinks, which libompl-dev does not
# pull in; libompl.so carries its own runtime dependencies, so find it and its headers directly.
find_path(OMPL_INCLUDE_DIR ompl/config.h PATH_SUFFIXES ompl-1.5 REQUIRED)
find_library(OMPL_LIB ompl REQUIRED)
pushbench_module(plan FOLDER engine/plan SOURCES planner.cpp robot_planner.cpp clearance.cpp
  USES core
  PRIVATE_EXTERNAL ${OMPL_LIB} Eigen3::Eigen)
target_include_directories(pushbench_plan SYSTEM PRIVATE ${OMPL_INCLUDE_DIR})
pushbench_module(control FOLDER engine/control
  SOURCES plant.cpp truth_tracker.cpp rig.cpp motion.cpp push.cpp scenario.cpp manoeuvre.cpp
    reposition.cpp
  USES sim tracking strategy plan)
pushbench_module(deliver FOLDER engine/deliver SOURCES deliver.cpp learned.cpp stances.cpp dipole.cpp
    admission.cpp difficulty.cpp
    planned.cpp way.cpp way_side.cpp
  USES control api)
pushbench_module(collect FOLDER engine/collect SOURCES collect.cpp USES deliver)
# Quasi-static pushing computed from the pressure distribution: the oracle of `pushbench fidelity`.
pushbench_module(fidelity FOLDER engine/fidelity SOURCES analytic.cpp pushes.cpp paths.cpp check.cpp
  USES sim
  PRIVATE_EXTERNAL nlohmann_json::nlohmann_json)
# The sweeps: their trials on one worker pool, their strategies, result files and journals.
pushbench_module(experiment FOLDER engine/experiment
  SOURCES experiment.cpp pool.cpp provision.cpp sweep.cpp results.cpp journal.cpp progress.cpp
  USES collect
  EXTERNAL nlohmann_json::nlohmann_json Threads::Threads
  PRIVATE_EXTERNAL spdlog::spdlog)
# The sweeps' results as tables: the Markdown reports and what the table figures draw.
pushbench_module(report FOLDER engine/report SOURCES table.cpp sweeps.cpp obstacle_report.cpp
  USES experiment)
# What a user asks of the engine and what it answers: commands, replies, the published state,
# the user's parameters and their ranges (one validator). Plain data, so that the command socket's
# router (and its fuzzer) needs nothing more of the engine.
pushbench_module(api FOLDER engine/api SOURCES commands.cpp params.cpp USES strategy)
# The job runner with its command queue (pushbench serve, batch deliver); links no networking.
pushbench_module(session FOLDER engine/session
  SOURCES session.cpp session_jobs.cpp session_publish.cpp command_queue.cpp pacer.cpp
    strategy_store.cpp published.cpp
  USES api collect
  EXTERNAL Threads::Threads)
