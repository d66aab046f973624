# Tests mirror the source tree: test/X/y_test.cc tests X/y.cc.

# Wall-clock waits in the test rigs are stretched by this factor in the sanitized
# builds (their binaries run several times slower); simulated time is never scaled.
if(HEXSIM_SANITIZE OR HEXSIM_TSAN)
  set(HEXSIM_TIMEOUT_SCALE 4)
else()
  set(HEXSIM_TIMEOUT_SCALE 1)
endif()

# hexsim_gtest(NAME SOURCES... LIBS lib... [LABELS label...])
# Builds one GoogleTest executable and registers each of its tests with CTest.
function(hexsim_gtest name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gmock GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${HEXSIM_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE
    HEXSIM_SOURCE_DIR="${HEXSIM_SOURCE_DIR}"
    HEXSIM_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
  if(HEXSIM_TIMEOUT_SCALE GREATER 1)
    target_compile_definitions(${name} PRIVATE HEXSIM_TIMEOUT_SCALE=${HEXSIM_TIMEOUT_SCALE})
  endif()
  set(labels unit)
  if(ARG_LABELS)
    set(labels ${ARG_LABELS})
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "${labels}")
endfunction()

# hexsim_cli_test(NAME COMMAND exe args... [EXIT_CODE n] [OUTPUT regex...] [FILES path...]
#                 [LABELS label...] [FIXTURES_SETUP name] [FIXTURES_REQUIRED name])
# Registers a CTest that runs one command line through test/cli_test.cmake: it passes
# when the command exits with EXIT_CODE (default 0), every OUTPUT regex matches its
# stdout and stderr, and every FILES path exists and is not empty afterwards.
function(hexsim_cli_test name)
  cmake_parse_arguments(ARG "" "EXIT_CODE;FIXTURES_SETUP;FIXTURES_REQUIRED"
                        "COMMAND;OUTPUT;FILES;LABELS" ${ARGN})
  if(NOT DEFINED ARG_EXIT_CODE)
    set(ARG_EXIT_CODE 0)
  endif()
  add_test(NAME ${name}
    COMMAND ${CMAKE_COMMAND} -DEXIT_CODE=${ARG_EXIT_CODE} "-DOUTPUT=${ARG_OUTPUT}" "-DFILES=${ARG_FILES}"
            -P ${HEXSIM_SOURCE_DIR}/test/cli_test.cmake -- ${ARG_COMMAND})
  set(labels unit)
  if(ARG_LABELS)
    set(labels ${ARG_LABELS})
  endif()
  set_tests_properties(${name} PROPERTIES LABELS "${labels}")
  if(ARG_FIXTURES_SETUP)
    set_tests_properties(${name} PROPERTIES FIXTURES_SETUP ${ARG_FIXTURES_SETUP})
  endif()
  if(ARG_FIXTURES_REQUIRED)
    set_tests_properties(${name} PROPERTIES FIXTURES_REQUIRED ${ARG_FIXTURES_REQUIRED})
  endif()
endfunction()

add_subdirectory(bridge/wire)
add_subdirectory(bridge/schema)
add_subdirectory(sim)
add_subdirectory(bridge/flightctrl)
add_subdirectory(bridge/groundstation)
add_subdirectory(bridge/hexgs)
# The emulators' link rule (bridge/CMakeLists.txt): truth as plain data, no MuJoCo.
hexsim_gtest(bridge_emulators_link_test SOURCES bridge/emulators_link_test.cc
             LIBS hexsim_flightctrl hexsim_groundstation)
add_subdirectory(fsw)
add_subdirectory(sim/render)
add_subdirectory(sim/app)
add_subdirectory(hil)
add_subdirectory(cluster)
add_subdirectory(fuzz)
if(HEXSIM_PYTHON)
  add_subdirectory(python)
endif()

# The tests of the components that run threads of their own, built alone and run by
# the tsan preset (CMakePresets.json selects them by name).
add_custom_target(tsan_tests DEPENDS app_truth_log_test video_writer_test)

# The include graph of the tree against the table in docs/architecture.md.
hexsim_gtest(include_graph_test SOURCES include_graph_test.cc LIBS)

# The tests' scratch folders (test/scratch_dir.h): removed at the end, kept on failure.
hexsim_gtest(scratch_dir_test SOURCES scratch_dir_test.cc LIBS)
