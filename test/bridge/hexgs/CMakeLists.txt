# hexgs relay library: pose formats, axis mapping, configuration, relay vs emulator.
hexsim_gtest(hexgs_mocap_pose_test SOURCES mocap_pose_test.cc LIBS hexsim_hexgs)
hexsim_gtest(hexgs_axis_mapping_test SOURCES axis_mapping_test.cc LIBS hexsim_hexgs hexsim_groundstation)
hexsim_gtest(hexgs_hexgs_config_test SOURCES hexgs_config_test.cc LIBS hexsim_hexgs)
hexsim_gtest(hexgs_relay_test SOURCES relay_test.cc LIBS hexsim_hexgs hexsim_groundstation hexsim_core)
