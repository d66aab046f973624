# hexsim_schema: parameter schemas read from, written to and listed as YAML
# (schema.h: the std-only visitor protocol the parameter headers use; yaml_schema.h:
# the YAML visitors and file handling). Linked by hexfsw too: yaml-cpp, Eigen and the
# standard library only.
add_library(hexsim_schema STATIC yaml_schema.cc)
target_include_directories(hexsim_schema PUBLIC ${HEXSIM_SOURCE_DIR})
target_link_libraries(hexsim_schema PUBLIC hexsim_wire yaml-cpp Eigen3::Eigen)
