# hexsim_schema: parameter schemas read from, written to and listed as YAML
# (schema.h: the std-only visitor protocol the parameter headers use; yaml_schema.h:
# the YAML visitors and file handling). Linked by hexfsw too: yaml-cpp, Eigen and the
# standard library only.
# hexsim_param_schema: the visitor protocol the parameter headers include, standard
# library only, so a component declares its schema without linking yaml-cpp.
add_library(hexsim_param_schema INTERFACE)
hexsim_headers(hexsim_param_schema schema.h)

add_library(hexsim_schema STATIC yaml_schema.cc)
hexsim_headers(hexsim_schema yaml_schema.h)
target_link_libraries(hexsim_schema PUBLIC hexsim_param_schema hexsim_check yaml-cpp Eigen3::Eigen)
