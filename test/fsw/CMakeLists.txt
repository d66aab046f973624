add_subdirectory(estimation)
add_subdirectory(control)

# hexfsw application: unit tests of fsw/*.cc.
hexsim_gtest(fsw_config_test SOURCES config_test.cc LIBS hexfsw_app)
hexsim_gtest(fsw_logging_test SOURCES logging_test.cc LIBS hexfsw_app)
hexsim_gtest(fsw_log_rows_test SOURCES log_rows_test.cc LIBS hexfsw_app)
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

# How the real hexfsw ends mid-flight: SIGHUP/SIGQUIT/SIGTERM/SIGINT, SIGKILL, a full disk.
hexsim_gtest(fsw_hexfsw_stop_test SOURCES hexfsw_stop_test.cc
  LIBS hexsim_app hexsim_flightctrl hexsim_groundstation hexsim_core hexsim_wire LABELS flight)
add_dependencies(fsw_hexfsw_stop_test hexfsw)

# The hexfsw command line: --help names every option, an unknown flag is exit code 2.
hexsim_cli_test(cli_hexfsw_help COMMAND $<TARGET_FILE:hexfsw> --help
  OUTPUT "Usage: .*hexfsw \\[OPTIONS\\]" "--replay TEXT:FILE" "--serial TEXT" "--baud " "--gs TEXT"
         "--gs-key " "--insecure-gs" "--config TEXT:FILE REQUIRED" "--log TEXT REQUIRED" "--clock " "--set ")
hexsim_cli_test(cli_hexfsw_bad_flag
  COMMAND $<TARGET_FILE:hexfsw> --serial /dev/null --gs tcp://127.0.0.1:0
          --config ${HEXSIM_SOURCE_DIR}/fsw/config/default.yaml --log ${CMAKE_CURRENT_BINARY_DIR}/unused
          --no-such-flag
  EXIT_CODE 2 OUTPUT "not expected: --no-such-flag")

hexsim_cli_test(cli_hexfsw_no_serial
  COMMAND $<TARGET_FILE:hexfsw> --gs tcp://127.0.0.1:0
          --config ${HEXSIM_SOURCE_DIR}/fsw/config/default.yaml --log ${CMAKE_CURRENT_BINARY_DIR}/unused
  EXIT_CODE 2 OUTPUT "--serial is required")
hexsim_cli_test(cli_hexfsw_replay_missing_file
  COMMAND $<TARGET_FILE:hexfsw> --replay ${CMAKE_CURRENT_BINARY_DIR}/no_such_inputs.log
          --config ${HEXSIM_SOURCE_DIR}/fsw/config/default.yaml --log ${CMAKE_CURRENT_BINARY_DIR}/unused
  EXIT_CODE 2 OUTPUT "--replay: File does not exist")
# The Ground Station link key: a listener beyond loopback needs one (or --insecure-gs),
# and a key file others may read is refused; both exit code 2, saying why.
hexsim_cli_test(cli_hexfsw_no_key_beyond_loopback
  COMMAND $<TARGET_FILE:hexfsw> --serial /dev/null --gs tcp://0.0.0.0:0
          --config ${HEXSIM_SOURCE_DIR}/fsw/config/default.yaml --log ${CMAKE_CURRENT_BINARY_DIR}/unused
  EXIT_CODE 2 OUTPUT "listens beyond this computer without a link key" "--insecure-gs")
set(open_key ${CMAKE_CURRENT_BINARY_DIR}/readable_by_all.key)
file(WRITE ${open_key} "0123456789abcdef0123456789abcdef")
file(CHMOD ${open_key} PERMISSIONS OWNER_READ OWNER_WRITE GROUP_READ WORLD_READ)
hexsim_cli_test(cli_hexfsw_key_file_readable_by_others
  COMMAND $<TARGET_FILE:hexfsw> --serial /dev/null --gs tcp://0.0.0.0:0 --gs-key ${open_key}
          --config ${HEXSIM_SOURCE_DIR}/fsw/config/default.yaml --log ${CMAKE_CURRENT_BINARY_DIR}/unused
  EXIT_CODE 2 OUTPUT "--gs-key: key file '.*readable_by_all.key': mode 0644 lets group or others")
