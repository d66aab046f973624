hexsim_gtest(app_yaml_reader_test SOURCES yaml_reader_test.cc LIBS hexsim_app)
hexsim_gtest(app_metrics_test SOURCES metrics_test.cc csv_table_test.cc LIBS hexsim_app)
hexsim_gtest(app_truth_log_test SOURCES truth_log_test.cc LIBS hexsim_app)
hexsim_gtest(app_child_process_test SOURCES child_process_test.cc LIBS hexsim_app)
hexsim_gtest(app_wall_clock_test SOURCES wall_clock_test.cc LIBS hexsim_app)

# The flight report tool on a synthetic run directory.
add_test(NAME flight_report_tool
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/flight_report_test.py
          ${HEXSIM_SOURCE_DIR}/tools/flight_report.py)
set_tests_properties(flight_report_tool PROPERTIES LABELS unit)

hexsim_gtest(app_scenario_test SOURCES scenario_test.cc LIBS hexsim_app)
hexsim_gtest(app_fc_emulator_command_test SOURCES fc_emulator_command_test.cc LIBS hexsim_app)

# Closed-loop runs through the real hexsim and hexfsw executables: run behaviour and
# the suite runner.
hexsim_gtest(app_runner_test SOURCES runner_test.cc LIBS hexsim_app LABELS flight)
add_dependencies(app_runner_test hexsim hexfsw)
hexsim_gtest(app_suite_test SOURCES suite_test.cc LIBS hexsim_app LABELS flight)
add_dependencies(app_suite_test hexsim hexfsw)

# The regression suite: every scenario of scenarios/regression against its expect
# bounds and its golden metrics (NAME.golden.json).
set(HEXSIM_REGRESSION_OUT ${CMAKE_CURRENT_BINARY_DIR}/regression_suite)
add_test(NAME regression_suite
  COMMAND ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/hexsim test ${HEXSIM_SOURCE_DIR}/scenarios/regression
          --jobs 2 --out ${HEXSIM_REGRESSION_OUT}/runs --junit ${HEXSIM_REGRESSION_OUT}/junit.xml)
set_tests_properties(regression_suite PROPERTIES LABELS flight TIMEOUT 300)

# Rewrites the golden metrics on purpose (after a deliberate tuning change):
#   cmake --build BUILD --target regression_update_golden
add_custom_target(regression_update_golden
  COMMAND ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/hexsim test ${HEXSIM_SOURCE_DIR}/scenarios/regression
          --jobs 2 --update-golden --out ${HEXSIM_REGRESSION_OUT}/update_runs
  DEPENDS hexsim hexfsw
  COMMENT "Rewriting scenarios/regression/*.golden.json"
  USES_TERMINAL)

# The report's Section IV findings, flown with scenarios/paper.
hexsim_gtest(app_paper_findings_test SOURCES paper_findings_test.cc LIBS hexsim_app
             LABELS flight)
add_dependencies(app_paper_findings_test hexsim hexfsw)
hexsim_gtest(app_run_video_test SOURCES run_video_test.cc LABELS flight)

# The flight report on a short real flight (hexsim run --report).
add_test(NAME flight_report_real_run
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/flight_report_real_run_test.py
          ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/hexsim ${HEXSIM_SOURCE_DIR}/scenarios/demo.yaml)
set_tests_properties(flight_report_real_run PROPERTIES LABELS flight)
