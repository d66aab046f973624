# hexgs relay library: pose formats, axis mapping, configuration, relay vs emulator.
hexsim_gtest(hexgs_mocap_pose_test SOURCES mocap_pose_test.cc LIBS hexsim_hexgs)
hexsim_gtest(hexgs_axis_mapping_test SOURCES axis_mapping_test.cc LIBS hexsim_hexgs hexsim_groundstation)
hexsim_gtest(hexgs_hexgs_config_test SOURCES hexgs_config_test.cc LIBS hexsim_hexgs)
hexsim_gtest(hexgs_relay_test SOURCES relay_test.cc LIBS hexsim_hexgs hexsim_groundstation hexsim_core)

# The hexgs command line: --help names every option, an unknown flag is exit code 2.
hexsim_cli_test(cli_hexgs_help COMMAND $<TARGET_FILE:hexgs> --help
  OUTPUT "Usage: .*hexgs \\[OPTIONS\\]" "--gs TEXT" "--gs-key " "keygen" "--mocap " "--replay " "--config " "--log "
         "--record " "--status-interval " "--duration " "--retry-interval ")
hexsim_cli_test(cli_hexgs_bad_flag COMMAND $<TARGET_FILE:hexgs> --gs tcp://127.0.0.1:5005 --no-such-flag
  EXIT_CODE 2 OUTPUT "not expected: --no-such-flag")

# hexgs keygen: a new key file of mode 0600; an existing one is kept (exit 2) without --force.
set(keygen_file ${CMAKE_CURRENT_BINARY_DIR}/keygen_test.key)
file(REMOVE ${keygen_file})
hexsim_cli_test(cli_hexgs_keygen COMMAND $<TARGET_FILE:hexgs> keygen ${keygen_file} --force
  OUTPUT "wrote a new 32-byte link key to .*keygen_test.key \\(mode 0600\\)" FILES ${keygen_file}
  FIXTURES_SETUP hexgs_keygen)
hexsim_cli_test(cli_hexgs_keygen_keeps_a_key COMMAND $<TARGET_FILE:hexgs> keygen ${keygen_file}
  EXIT_CODE 2 OUTPUT "keygen_test.key': exists; --force replaces it" FIXTURES_REQUIRED hexgs_keygen)
hexsim_cli_test(cli_hexgs_without_gs COMMAND $<TARGET_FILE:hexgs>
  EXIT_CODE 2 OUTPUT "--gs is required")

# The hexgs executable as a child process, relaying to a loopback listener.
hexsim_gtest(hexgs_binary_test SOURCES hexgs_binary_test.cc LIBS hexsim_hexgs hexsim_app)
add_dependencies(hexgs_binary_test hexgs)
