# Estimator tests: scripted sensor simulator (sensor_sim.cc), no MuJoCo.
hexsim_gtest(fsw_estimation_test
  SOURCES
    sensor_sim.cc
    estimator_params_test.cc
    state_model_test.cc
    measurement_models_test.cc
    history_buffer_test.cc
    estimator_test.cc
    ground_anchor_test.cc
  LIBS hexfsw_estimation)
