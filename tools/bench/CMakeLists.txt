# Benchmark programs. They print their figures; nothing here asserts on wall time.
# hexsim_bench(NAME SOURCES... LIBS lib...)
function(hexsim_bench name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS})
  target_include_directories(${name} PRIVATE ${HEXSIM_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE HEXSIM_SOURCE_DIR="${HEXSIM_SOURCE_DIR}")
endfunction()

# MikroKopter wire: decoder throughput and D-frame encode cost.
hexsim_bench(wire_bench SOURCES wire_bench.cc LIBS hexsim_wire benchmark::benchmark)

