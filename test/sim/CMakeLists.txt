# Physics core tests (sim/): test/sim/X_test.cc tests sim/X.cc.
hexsim_gtest(sim_environment_test SOURCES environment_test.cc LIBS hexsim_core)
hexsim_gtest(sim_frames_test SOURCES frames_test.cc LIBS hexsim_core)
hexsim_gtest(sim_model_params_test SOURCES model_params_test.cc LIBS hexsim_core)
hexsim_gtest(sim_battery_test SOURCES battery_test.cc LIBS hexsim_battery)
hexsim_gtest(sim_motor_model_test SOURCES motor_model_test.cc LIBS hexsim_core)
hexsim_gtest(sim_rotor_forces_test SOURCES rotor_forces_test.cc LIBS hexsim_core)
hexsim_gtest(sim_standard_normal_test SOURCES standard_normal_test.cc LIBS hexsim_standard_normal)
hexsim_gtest(sim_world_test SOURCES world_test.cc LIBS hexsim_core)
