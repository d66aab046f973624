# hexgs relay library: pose formats, axis mapping, configuration, relay vs emulator.
hexsim_gtest(hexgs_mocap_pose_test SOURCES mocap_pose_test.cc LIBS hexsim_hexgs)
hexsim_gtest(hexgs_axis_mapping_test SOURCES axis_mapping_test.cc LIBS hexsim_hexgs hexsim_groundstation)
hexsim_gtest(hexgs_hexgs_config_test SOURCES hexgs_config_test.cc LIBS hexsim_hexgs)
hexsim_gtest(hexgs_relay_test SOURCES relay_test.cc LIBS hexsim_hexgs hexsim_groundstation hexsim_core)

# The hexgs command line: --help names every option, an unknown flag is exit code 2.
hexsim_cli_test(cli_hexgs_help COMMAND $<TARGET_FILE:hexgs> --help
  OUTPUT "Usage: .*hexgs \\[OPTIONS\\]" "--gs TEXT REQUIRED" "--mocap " "--replay " "--config " "--log "
         "--record " "--status-interval " "--duration " "--retry-interval ")
hexsim_cli_test(cli_hexgs_bad_flag COMMAND $<TARGET_FILE:hexgs> --gs tcp://127.0.0.1:5005 --no-such-flag
  EXIT_CODE 2 OUTPUT "not expected: --no-such-flag")
