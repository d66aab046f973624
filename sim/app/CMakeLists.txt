# hexsim_app: scenario loading, the lockstep runner, metrics, child-process management.
add_library(hexsim_app STATIC
  yaml_reader.cc
  csv_table.cc
  metrics.cc
  child_process.cc
)
target_include_directories(hexsim_app PUBLIC ${HEXSIM_SOURCE_DIR})
target_link_libraries(hexsim_app PUBLIC yaml-cpp nlohmann_json::nlohmann_json Eigen3::Eigen)
target_compile_definitions(hexsim_app PRIVATE HEXSIM_SOURCE_DIR="${HEXSIM_SOURCE_DIR}")
