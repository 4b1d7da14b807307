# End-to-end checks of the CLI: exit codes and messages, as a user sees them.
add_test(NAME cli.end_to_end
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE:pushbench>
          ${PROJECT_SOURCE_DIR}/assets ${PROJECT_SOURCE_DIR}/tests/data ${PUSHBENCH_VISP_IMAGES})
# ... with the camera in the loop: tracking, calibration, images.
add_test(NAME cli.camera
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_camera_test.sh $<TARGET_FILE:pushbench>
          ${PROJECT_SOURCE_DIR}/assets ${PROJECT_SOURCE_DIR}/tests/data ${PUSHBENCH_VISP_IMAGES})

# ... experiment --slurm and status without a cluster: a stand-in sbatch, the jobs run by hand.
add_test(NAME cli.slurm_submit
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_slurm_test.sh $<TARGET_FILE:pushbench>
          ${PROJECT_SOURCE_DIR}/assets ${PROJECT_SOURCE_DIR}/tests/data ${PUSHBENCH_VISP_IMAGES})

# ... and as a process: a controller killed mid-drive, the deadman in the robot's log.
add_test(NAME cli.robot_sim COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/robot_sim_test.sh $<TARGET_FILE:pushbench>
  ${PROJECT_SOURCE_DIR}/assets)

# The page in real Chromium (Debian's), driven by playwright-core from tests/web (npm ci by
# scripts/install-deps.sh). Runs alone: it measures nothing, but a loaded machine slows Chromium.
add_test(NAME web.page COMMAND node --test --test-timeout=240000 page_test.mjs
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}/tests/web)
set_tests_properties(web.page PROPERTIES RUN_SERIAL TRUE TIMEOUT 300
  ENVIRONMENT "PUSHBENCH=$<TARGET_FILE:pushbench>;SNAPSHOT_FAILURES=${CMAKE_BINARY_DIR}/snapshot-failures")

# serve as a process: bad flags, signals, kill -9 and a restart that goes on from the file.
add_test(NAME cli.serve COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/serve_test.sh $<TARGET_FILE:pushbench>
  ${PROJECT_SOURCE_DIR}/assets)

# The controller and robot-sim in two processes, in real time: deliveries through the UDP link
# and the MJPEG camera (disk, L-shape, 10 % loss, 50 ms delay), the link's faults, robot-check.
foreach(case disk lshape drop delay faults check serve serial-disk serial-lshape serial-faults
    unreachable)
  add_test(NAME robot_link.${case} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/robot_link_test.sh
    $<TARGET_FILE:pushbench> ${PROJECT_SOURCE_DIR}/assets ${case})
  set_tests_properties(robot_link.${case} PROPERTIES TIMEOUT 1200)
endforeach()

# A hostile host on the robot's network: a stranger's datagrams while a delivery runs, a burst of
# junk, another key (robot_link_test.sh hostile).
add_executable(link_stranger link_stranger.cpp)
target_link_libraries(link_stranger PRIVATE pushbench::link_transport)
add_test(NAME robot_link.hostile COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/robot_link_test.sh
  $<TARGET_FILE:pushbench> ${PROJECT_SOURCE_DIR}/assets hostile $<TARGET_FILE:link_stranger>)
set_tests_properties(robot_link.hostile PROPERTIES TIMEOUT 1200)

# Sweeps on a real, single-node Slurm that the test starts and stops itself (slurm-wlm, munge):
# experiment --slurm 4 (collection, 4-task array, afterok merge) against one process, byte for
# byte, with a task requeued mid-run, and again with a task cancelled and the sweep submitted
# again; the dry run's scripts, the watch. Skips (77) where the daemons cannot run. About 3.5
# min, most of it Slurm holding the requeued task (idle).
add_test(NAME slurm.array COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm_test.sh
  $<TARGET_FILE:pushbench>)
set_tests_properties(slurm.array PROPERTIES TIMEOUT 1500 SKIP_RETURN_CODE 77)
