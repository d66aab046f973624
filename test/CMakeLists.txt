# Tests mirror the source tree: test/X/y_test.cc tests X/y.cc.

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
  set(labels unit)
  if(ARG_LABELS)
    set(labels ${ARG_LABELS})
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "${labels}")
endfunction()

add_subdirectory(bridge/wire)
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
