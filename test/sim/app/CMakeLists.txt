hexsim_gtest(app_yaml_reader_test SOURCES yaml_reader_test.cc LIBS hexsim_app)
hexsim_gtest(app_metrics_test SOURCES metrics_test.cc csv_table_test.cc LIBS hexsim_app)
hexsim_gtest(app_child_process_test SOURCES child_process_test.cc LIBS hexsim_app)

# The flight report tool on a synthetic run directory.
add_test(NAME flight_report_tool
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/flight_report_test.py
          ${HEXSIM_SOURCE_DIR}/tools/flight_report.py)
set_tests_properties(flight_report_tool PROPERTIES LABELS unit)

hexsim_gtest(app_scenario_test SOURCES scenario_test.cc LIBS hexsim_app)
hexsim_gtest(app_fc_emulator_command_test SOURCES fc_emulator_command_test.cc LIBS hexsim_app)
hexsim_gtest(app_run_video_test SOURCES run_video_test.cc LABELS flight)

# The flight report on a short real flight (hexsim run --report).
add_test(NAME flight_report_real_run
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/flight_report_real_run_test.py
          ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/hexsim ${HEXSIM_SOURCE_DIR}/scenarios/demo.yaml)
set_tests_properties(flight_report_real_run PROPERTIES LABELS flight)
