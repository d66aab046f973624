# hexsim_groundstation: the Ground Station emulator (Cortex stage, Ground Station
# stage, time-sync service), transport-agnostic; the runner moves the bytes.
add_library(hexsim_groundstation STATIC
  cortex.cc
  dirty_derivative.cc
  gs_emulator.cc
  ground_station.cc
  random.cc
)
target_include_directories(hexsim_groundstation PUBLIC ${HEXSIM_SOURCE_DIR})
target_link_libraries(hexsim_groundstation PUBLIC hexsim_wire hexsim_core)
