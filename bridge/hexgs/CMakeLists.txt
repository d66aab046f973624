# hexsim_hexgs: the Ground Station relay for real flights (MoCap pose stream, axis
# mapping, the Ground Station stage). No MuJoCo, no simulator code.
add_library(hexsim_hexgs STATIC
  axis_mapping.cc
  hexgs_config.cc
  mocap_pose.cc
  relay.cc
)
hexsim_folder_headers(hexgs_headers)
hexsim_headers(hexsim_hexgs ${hexgs_headers})
target_link_libraries(hexsim_hexgs PUBLIC hexsim_gs_stage hexsim_schema hexsim_wire yaml-cpp Eigen3::Eigen)

# hexgs: the relay executable (runs on the ground computer beside the MoCap system).
add_executable(hexgs main.cc)
target_link_libraries(hexgs PRIVATE hexsim_hexgs CLI11::CLI11)
