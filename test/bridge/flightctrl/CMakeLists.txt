# FlightCtrl emulator tests.
hexsim_gtest(flightctrl_unit_test
  SOURCES imu_model_test.cc inner_loop_test.cc rc_transmitter_test.cc serial_line_test.cc
          flightctrl_emulator_test.cc
  LIBS hexsim_flightctrl hexsim_core)
hexsim_gtest(flightctrl_link_test SOURCES flightctrl_link_test.cc LIBS hexsim_flightctrl)
hexsim_gtest(flightctrl_params_test SOURCES flightctrl_params_test.cc LIBS hexsim_flightctrl)
