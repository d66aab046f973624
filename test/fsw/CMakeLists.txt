add_subdirectory(estimation)
add_subdirectory(control)

# hexfsw application: unit tests of fsw/*.cc.
hexsim_gtest(fsw_config_test SOURCES config_test.cc LIBS hexfsw_app)
hexsim_gtest(fsw_logging_test SOURCES logging_test.cc LIBS hexfsw_app)
hexsim_gtest(fsw_board_units_test SOURCES board_units_test.cc LIBS hexfsw_app)
hexsim_gtest(fsw_fc_session_test SOURCES fc_session_test.cc LIBS hexfsw_app)
hexsim_gtest(fsw_flight_manager_test SOURCES flight_manager_test.cc LIBS hexfsw_app)
hexsim_gtest(fsw_gs_client_test SOURCES gs_client_test.cc LIBS hexfsw_app)

# The built hexfsw binary: link check and exit codes.
hexsim_gtest(fsw_hexfsw_binary_test SOURCES hexfsw_binary_test.cc LIBS hexsim_app)
add_dependencies(fsw_hexfsw_binary_test hexfsw)

# The real hexfsw against the FlightCtrl emulator over a pty in lockstep (the test, not
# hexfsw, links the emulator, the physics core and hexsim's child process).
hexsim_gtest(fsw_hexfsw_handshake_test SOURCES hexfsw_handshake_test.cc
  LIBS hexsim_app hexsim_flightctrl hexsim_groundstation hexsim_core hexsim_wire)
add_dependencies(fsw_hexfsw_handshake_test hexfsw)

# Closed loop: the real hexfsw flies the simulated vehicle (takeoff, hover, land).
hexsim_gtest(fsw_hexfsw_flight_test SOURCES hexfsw_flight_test.cc
  LIBS hexsim_app hexsim_flightctrl hexsim_groundstation hexsim_core hexsim_wire LABELS flight)
add_dependencies(fsw_hexfsw_flight_test hexfsw)
