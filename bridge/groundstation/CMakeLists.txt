# hexsim_gs_stage: the Ground Station stage (sampling, dirty derivative, corruption,
# time-sync service) on CortexSample input. No simulator types and no MuJoCo, so the
# hardware relay bridge/hexgs uses exactly the code the emulator uses.
add_library(hexsim_gs_stage STATIC
  cortex_sample.cc
  dirty_derivative.cc
  ground_station.cc
  mocap_csv.cc
  random.cc
)
hexsim_headers(hexsim_gs_stage cortex_sample.h dirty_derivative.h ground_station.h mocap_csv.h random.h)
target_link_libraries(hexsim_gs_stage PUBLIC hexsim_param_schema hexsim_wire Eigen3::Eigen)

# hexsim_groundstation: the Ground Station emulator (Cortex stage on simulator truth +
# the Ground Station stage), transport-agnostic; the runner moves the bytes. It takes
# the simulator's truth as plain data (hexsim_frames) and does not link MuJoCo.
add_library(hexsim_groundstation STATIC
  cortex.cc
  gs_emulator.cc
)
hexsim_headers(hexsim_groundstation cortex.h gs_emulator.h)
target_link_libraries(hexsim_groundstation PUBLIC hexsim_gs_stage hexsim_frames)
