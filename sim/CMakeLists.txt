# hexsim_frames: the frame conversions (frames.h) and the simulator's truth as plain
# data (truth_state.h, vehicle_params.h). Eigen only, no MuJoCo: the FlightCtrl and
# Ground Station emulators consume truth through it without linking the physics.
add_library(hexsim_frames INTERFACE)
hexsim_headers(hexsim_frames frames.h truth_state.h vehicle_params.h)
target_link_libraries(hexsim_frames INTERFACE Eigen3::Eigen)

# hexsim_standard_normal: the ziggurat normal draws of the noise models (IMU, gusts).
# C++ standard library only.
add_library(hexsim_standard_normal STATIC standard_normal.cc)
hexsim_headers(hexsim_standard_normal standard_normal.h)

# hexsim_battery: the LiPo flight pack (OCV table, V-I operating point, discharge) and
# its parameter schema. MuJoCo-free.
add_library(hexsim_battery STATIC battery.cc)
hexsim_headers(hexsim_battery battery.h)
target_link_libraries(hexsim_battery PUBLIC hexsim_param_schema hexsim_check)

# Physics core: the MuJoCo world, the rotor-force model, motors and environment.
add_library(hexsim_core STATIC
  environment.cc
  model_params.cc
  motor_model.cc
  rotor_forces.cc
  world.cc)
hexsim_headers(hexsim_core environment.h model_params.h motor_model.h rotor_forces.h world.h)
target_link_libraries(hexsim_core PUBLIC hexsim_frames hexsim_standard_normal hexsim_battery hexsim_param_schema
  hexsim_check mujoco::mujoco Eigen3::Eigen)
# DefaultRoomModelPath() points into the source tree's models/ folder.
target_compile_definitions(hexsim_core PRIVATE HEXSIM_SOURCE_DIR="${HEXSIM_SOURCE_DIR}")
