# Physics core: the MuJoCo world, the rotor-force model, motors and environment.
add_library(hexsim_core STATIC
  environment.cc
  model_params.cc
  motor_model.cc
  rotor_forces.cc
  standard_normal.cc
  world.cc)
target_include_directories(hexsim_core PUBLIC ${HEXSIM_SOURCE_DIR})
target_link_libraries(hexsim_core PUBLIC hexsim_check mujoco::mujoco Eigen3::Eigen)
# DefaultRoomModelPath() points into the source tree's models/ folder.
target_compile_definitions(hexsim_core PRIVATE HEXSIM_SOURCE_DIR="${HEXSIM_SOURCE_DIR}")
