hexsim_gtest(groundstation_cortex_test SOURCES cortex_test.cc LIBS hexsim_groundstation)
hexsim_gtest(groundstation_cortex_sample_test SOURCES cortex_sample_test.cc LIBS hexsim_gs_stage)
hexsim_gtest(groundstation_dirty_derivative_test SOURCES dirty_derivative_test.cc
             LIBS hexsim_groundstation)
hexsim_gtest(groundstation_ground_station_test SOURCES ground_station_test.cc
             LIBS hexsim_groundstation)
hexsim_gtest(groundstation_gs_emulator_test SOURCES gs_emulator_test.cc LIBS hexsim_groundstation)
hexsim_gtest(groundstation_random_test SOURCES random_test.cc LIBS hexsim_groundstation)
