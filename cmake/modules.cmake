# The house's modules: each is one static library built from one folder, and may use only the
# modules it names. Its include directory is a link in the build tree that exposes that folder
# alone (build/include/NAME/FOLDER -> the source folder), so a source file can include another
# module's header only when its target links that module, directly or through the modules it
# uses: a wrong include fails to build. The project root is never an include directory.
#
# Every module and what it may use is written to build/modules.txt; the test layering.design
# holds it against the table in docs/DESIGN.md section 2, so the document and the build agree.

set(PUSHBENCH_INCLUDE_ROOT ${PROJECT_BINARY_DIR}/include)
set_property(GLOBAL PROPERTY PUSHBENCH_MODULES "")

# Exposes FOLDER (relative to the project root) to `target` and to whatever links it.
function(pushbench_expose target scope folder)
  set(root ${PUSHBENCH_INCLUDE_ROOT}/${target})
  get_filename_component(parent ${root}/${folder} DIRECTORY)
  file(MAKE_DIRECTORY ${parent})
  if(NOT EXISTS ${root}/${folder})
    file(CREATE_LINK ${PROJECT_SOURCE_DIR}/${folder} ${root}/${folder} SYMBOLIC)
  endif()
  target_include_directories(${target} ${scope} ${root})
endfunction()

# pushbench_module(NAME FOLDER dir SOURCES a.cpp ... USES module ... [EXTERNAL lib ...]
#                  [PRIVATE_EXTERNAL lib ...])
# SOURCES are relative to FOLDER; USES names other modules (what it may include); EXTERNAL are
# third-party targets its headers expose, PRIVATE_EXTERNAL those that stay in its .cpp files.
function(pushbench_module name)
  cmake_parse_arguments(M "" "FOLDER" "SOURCES;USES;EXTERNAL;PRIVATE_EXTERNAL" ${ARGN})
  list(TRANSFORM M_SOURCES PREPEND ${PROJECT_SOURCE_DIR}/${M_FOLDER}/)
  add_library(pushbench_${name} STATIC ${M_SOURCES})
  add_library(pushbench::${name} ALIAS pushbench_${name})
  pushbench_expose(pushbench_${name} PUBLIC ${M_FOLDER})
  set(uses)
  foreach(u ${M_USES})
    list(APPEND uses pushbench::${u})
  endforeach()
  target_link_libraries(pushbench_${name} PUBLIC ${uses} ${M_EXTERNAL} PRIVATE ${M_PRIVATE_EXTERNAL})
  set_property(GLOBAL APPEND PROPERTY PUSHBENCH_MODULES ${name})
  list(SORT M_USES)
  list(JOIN M_USES " " uses_text)
  set_property(GLOBAL PROPERTY PUSHBENCH_MODULE_${name} "${M_FOLDER}|${uses_text}")
endfunction()

# pushbench_module_tests(NAME SOURCES a_test.cpp ... [USES module ...] [EXTERNAL lib ...])
# The tests of module NAME: one executable that links NAME and nothing of the house beyond what
# NAME may use (USES must be among NAME's own modules, direct or not), plus GoogleTest and the
# shared test helpers (tests/test_util.h and the test folders' headers).
function(pushbench_module_tests name)
  cmake_parse_arguments(T "" "" "SOURCES;USES;EXTERNAL" ${ARGN})
  add_executable(pushbench_${name}_tests ${T_SOURCES})
  set(uses pushbench::${name})
  foreach(u ${T_USES})
    list(APPEND uses pushbench::${u})
  endforeach()
  target_link_libraries(pushbench_${name}_tests PRIVATE ${uses} ${T_EXTERNAL} pushbench_test_util
    GTest::gtest_main)
  set_property(GLOBAL APPEND PROPERTY PUSHBENCH_TEST_TARGETS "${name}|${T_USES}")
endfunction()

# Writes build/modules.txt: one line per module, "NAME FOLDER: USES...".
function(pushbench_write_modules)
  get_property(modules GLOBAL PROPERTY PUSHBENCH_MODULES)
  set(text "")
  foreach(m ${modules})
    get_property(entry GLOBAL PROPERTY PUSHBENCH_MODULE_${m})
    string(REPLACE "|" ";" parts "${entry}")
    list(GET parts 0 folder)
    list(LENGTH parts n)
    set(uses "")
    if(n GREATER 1)
      list(GET parts 1 uses)
    endif()
    string(APPEND text "${m} ${folder}: ${uses}\n")
  endforeach()
  get_property(tests GLOBAL PROPERTY PUSHBENCH_TEST_TARGETS)
  foreach(t ${tests})
    string(REPLACE "|" ";" parts "${t}")
    list(GET parts 0 m)
    list(LENGTH parts n)
    set(uses "")
    if(n GREATER 1)
      list(SUBLIST parts 1 -1 uses)
      list(JOIN uses " " uses)
    endif()
    string(APPEND text "tests ${m}: ${uses}\n")
  endforeach()
  file(WRITE ${PROJECT_BINARY_DIR}/modules.txt "${text}")
endfunction()
