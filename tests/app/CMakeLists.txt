# End-to-end checks of the CLI: exit codes and messages, as a user sees them.
add_test(NAME cli.end_to_end
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE:pushbench>
          ${PROJECT_SOURCE_DIR}/assets ${PROJECT_SOURCE_DIR}/tests/data ${PUSHBENCH_VISP_IMAGES})
