# Tests of fsw/control (hexfsw_control).
hexsim_gtest(care_test SOURCES care_test.cc LIBS hexfsw_control)
hexsim_gtest(flatness_test SOURCES flatness_test.cc LIBS hexfsw_control)
hexsim_gtest(min_jerk_test SOURCES min_jerk_test.cc LIBS hexfsw_control)
hexsim_gtest(trajectory_test SOURCES trajectory_test.cc LIBS hexfsw_control)
hexsim_gtest(trajectories_test SOURCES trajectories_test.cc LIBS hexfsw_control)
hexsim_gtest(lqr_test SOURCES lqr_test.cc LIBS hexfsw_control)
hexsim_gtest(controller_test SOURCES controller_test.cc LIBS hexfsw_control)
