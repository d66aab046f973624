hexsim_gtest(app_metrics_test SOURCES metrics_test.cc csv_table_test.cc LIBS hexsim_app)
hexsim_gtest(app_mcap_writer_test SOURCES mcap_writer_test.cc LIBS hexsim_app)
# truth_log and video_writer run threads: the tsan preset runs their tests
# (CMakePresets.json, by test name; target tsan_tests).
hexsim_gtest(app_truth_log_test SOURCES truth_log_test.cc LIBS hexsim_app)
hexsim_gtest(app_child_process_test SOURCES child_process_test.cc LIBS hexsim_app)
hexsim_gtest(app_wall_clock_test SOURCES wall_clock_test.cc LIBS hexsim_app)

# The flight report tool on a synthetic run directory.
add_test(NAME flight_report_tool
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/flight_report_test.py
          ${HEXSIM_SOURCE_DIR}/tools/flight_report.py)
set_tests_properties(flight_report_tool PROPERTIES LABELS unit)

# The sweep summary page on synthetic sweep directories.
add_test(NAME sweep_report_tool
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/sweep_report_test.py
          ${HEXSIM_SOURCE_DIR}/tools/sweep_report.py)
set_tests_properties(sweep_report_tool PROPERTIES LABELS unit)

hexsim_gtest(app_fault_schedule_test SOURCES fault_schedule_test.cc LIBS hexsim_app)
hexsim_gtest(app_progress_test SOURCES progress_test.cc LIBS hexsim_app)
hexsim_gtest(app_scenario_test SOURCES scenario_test.cc LIBS hexsim_app)
hexsim_gtest(app_dispersion_test SOURCES dispersion_test.cc LIBS hexsim_app)
hexsim_gtest(app_statistics_test SOURCES statistics_test.cc LIBS hexsim_app)
hexsim_gtest(app_sweep_test SOURCES sweep_test.cc LIBS hexsim_app LABELS flight)
add_dependencies(app_sweep_test hexsim hexfsw)
hexsim_gtest(app_fc_emulator_command_test SOURCES fc_emulator_command_test.cc LIBS hexsim_app)
hexsim_gtest(app_sweep_command_test SOURCES sweep_command_test.cc LIBS hexsim_app)

# Closed-loop runs through the real hexsim and hexfsw executables: run behaviour and
# the suite runner.
hexsim_gtest(app_runner_test SOURCES runner_test.cc LIBS hexsim_app LABELS flight)
add_dependencies(app_runner_test hexsim hexfsw)
# Flight replay: hexfsw --replay and hexsim replay on short recorded flights.
hexsim_gtest(app_replay_test SOURCES replay_test.cc LIBS hexsim_app LABELS flight)
add_dependencies(app_replay_test hexsim hexfsw)
hexsim_gtest(app_suite_test SOURCES suite_test.cc LIBS hexsim_app LABELS flight)
add_dependencies(app_suite_test hexsim hexfsw)
# Flights through MoCap outages (scenarios/failsafe/): a completed plan or a landing.
hexsim_gtest(app_failsafe_flight_test SOURCES failsafe_flight_test.cc LIBS hexsim_app LABELS flight)
add_dependencies(app_failsafe_flight_test hexsim hexfsw)
# A motor lost at hover (scenarios/faults/motor_failure_rolls_over.yaml): the vehicle
# rolls over and the attitude-failure detector stops the motors.
hexsim_gtest(app_motor_failure_flight_test SOURCES motor_failure_flight_test.cc LIBS hexsim_app LABELS flight)
add_dependencies(app_motor_failure_flight_test hexsim hexfsw)

# An 8 s hover with --realtime against the same hover in lockstep. It flies on the wall
# clock, so it runs alone (a machine busy with other flights would disturb the flight);
# label `realtime`, which the default `tools/test` runs (it leaves out only `hil`).
add_executable(app_runner_realtime_test runner_realtime_test.cc)
target_link_libraries(app_runner_realtime_test PRIVATE hexsim_app GTest::gtest_main)
target_include_directories(app_runner_realtime_test PRIVATE ${HEXSIM_SOURCE_DIR})
target_compile_definitions(app_runner_realtime_test PRIVATE HEXSIM_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
add_dependencies(app_runner_realtime_test hexsim hexfsw)
add_test(NAME runner_realtime COMMAND app_runner_realtime_test)
set_tests_properties(runner_realtime PROPERTIES LABELS realtime RUN_SERIAL TRUE TIMEOUT 60)

# The regression suite: every scenario of scenarios/regression against its expect
# bounds and its golden metrics (NAME.golden.json).
set(HEXSIM_REGRESSION_OUT ${CMAKE_CURRENT_BINARY_DIR}/regression_suite)
add_test(NAME regression_suite
  COMMAND ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/hexsim test ${HEXSIM_SOURCE_DIR}/scenarios/regression
          --jobs 2 --out ${HEXSIM_REGRESSION_OUT}/runs --junit ${HEXSIM_REGRESSION_OUT}/junit.xml)
set_tests_properties(regression_suite PROPERTIES LABELS flight TIMEOUT 300)

# The regression flights on vehicles that differ from hexfsw's configuration (mass,
# thrust coefficient, drag, motor rate, centre of mass, a weak motor, the battery):
# hexfsw's shipped tuning must fly every one of them (scenarios/robustness/).
set(HEXSIM_ROBUSTNESS_OUT ${CMAKE_CURRENT_BINARY_DIR}/robustness_suite)
add_test(NAME robustness_suite
  COMMAND ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/hexsim test ${HEXSIM_SOURCE_DIR}/scenarios/robustness
          --jobs 2 --out ${HEXSIM_ROBUSTNESS_OUT}/runs --junit ${HEXSIM_ROBUSTNESS_OUT}/junit.xml)
set_tests_properties(robustness_suite PROPERTIES LABELS flight TIMEOUT 300)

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
target_compile_definitions(app_paper_findings_test PRIVATE
                           HEXSIM_PAPER_RUNS_DIR="${CMAKE_CURRENT_BINARY_DIR}/paper_findings")
# The report's Table I flight as flown (4.5 minutes, scenarios/paper/table1_as_flown.yaml)
# and its offline re-run at 10 Hz (Table III), through `hexsim paper` with two seeds:
# label `paper`, which tools/test runs and the sanitizer presets (label unit|flight)
# leave out.
hexsim_gtest(app_paper_as_flown_test SOURCES paper_as_flown_test.cc LIBS hexsim_app LABELS paper)
add_dependencies(app_paper_as_flown_test hexsim hexfsw)
target_compile_definitions(app_paper_as_flown_test PRIVATE
                           HEXSIM_PAPER_RUNS_DIR="${CMAKE_CURRENT_BINARY_DIR}/paper_as_flown")
# The report-values file, the comparison over seeds and the generated page.
hexsim_gtest(app_paper_test SOURCES paper_test.cc LIBS hexsim_app)
hexsim_gtest(app_run_video_test SOURCES run_video_test.cc LABELS flight)

# The flight report on a short real flight (hexsim run --report).
add_test(NAME flight_report_real_run
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/flight_report_real_run_test.py
          ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/hexsim ${HEXSIM_SOURCE_DIR}/scenarios/demo.yaml)
set_tests_properties(flight_report_real_run PROPERTIES LABELS flight)

# The subcommands' options, checks and bad-input exit codes, in-process.
hexsim_gtest(app_command_test
  SOURCES run_command_test.cc test_command_test.cc render_command_test.cc report_command_test.cc
          bench_command_test.cc gs_emulator_command_test.cc
  LIBS hexsim_app)

# --- the hexsim command line (sim/app/main.cc), as its users run it ---
# Per subcommand: --help names its options, an unknown flag is exit code 2 naming the
# flag, and a short real use prints what it prints. The flights use cli/hover_short.yaml
# (4 s); render and report work on the run directory of cli_run.
set(hexsim_exe $<TARGET_FILE:hexsim>)
set(cli_out ${CMAKE_CURRENT_BINARY_DIR}/cli)
set(cli_scenario ${CMAKE_CURRENT_SOURCE_DIR}/cli/hover_short.yaml)
set(cli_run_dir ${cli_out}/run)
file(MAKE_DIRECTORY ${cli_out})

hexsim_cli_test(cli_help COMMAND ${hexsim_exe} --help
  OUTPUT "Usage: .*hexsim \\[OPTIONS\\] SUBCOMMAND" "  run  " "  test  " "  report  " "  render  "
         "  bench  " "  fc-emulator  " "  gs-emulator  " "  export  " "  paper  " "  replay  ")
hexsim_cli_test(cli_no_subcommand COMMAND ${hexsim_exe} EXIT_CODE 2
  OUTPUT "A subcommand is required")

hexsim_cli_test(cli_run_help COMMAND ${hexsim_exe} run --help
  OUTPUT "Usage: .*hexsim run \\[OPTIONS\\] scenario" "--out TEXT REQUIRED" "--realtime " "--seed "
         "--set " "--fsw TEXT" "--fsw-config " "--model " "--timeout " "--video " "--fps " "--size "
         "--view " "--report " "--mcap " "--quiet ")
hexsim_cli_test(cli_run_bad_flag
  COMMAND ${hexsim_exe} run ${cli_scenario} --out ${cli_out}/unused --no-such-flag
  EXIT_CODE 2 OUTPUT "not expected: --no-such-flag")
hexsim_cli_test(cli_run COMMAND ${hexsim_exe} run ${cli_scenario} --out ${cli_run_dir} --quiet
  OUTPUT "hover_short: PASS  sim 4.0 s in [0-9.]+ s wall" "  d: estimation error mean [-+][0-9.]+ std "
         "run directory: ${cli_run_dir}"
  FILES ${cli_run_dir}/truth.csv ${cli_run_dir}/estimate.csv ${cli_run_dir}/metrics.json
  LABELS flight FIXTURES_SETUP cli_run_dir)

hexsim_cli_test(cli_test_help COMMAND ${hexsim_exe} test --help
  OUTPUT "Usage: .*hexsim test \\[OPTIONS\\] paths" "--out " "--junit " "--update-golden " "-j,--jobs "
         "--fsw ")
hexsim_cli_test(cli_test_bad_flag
  COMMAND ${hexsim_exe} test ${CMAKE_CURRENT_SOURCE_DIR}/cli --no-such-flag
  EXIT_CODE 2 OUTPUT "not expected: --no-such-flag")
hexsim_cli_test(cli_test COMMAND ${hexsim_exe} test ${CMAKE_CURRENT_SOURCE_DIR}/cli
  --out ${cli_out}/suite --junit ${cli_out}/suite_junit.xml
  OUTPUT "hover_short +PASS " "1 passed, 0 failed" FILES ${cli_out}/suite_junit.xml
  LABELS flight)

hexsim_cli_test(cli_render_help COMMAND ${hexsim_exe} render --help
  OUTPUT "Usage: .*hexsim render \\[OPTIONS\\] run_dir" "--out " "--model " "--fps " "--size " "--view ")
hexsim_cli_test(cli_render_bad_flag
  COMMAND ${hexsim_exe} render ${CMAKE_CURRENT_BINARY_DIR} --no-such-flag
  EXIT_CODE 2 OUTPUT "not expected: --no-such-flag")
hexsim_cli_test(cli_render COMMAND ${hexsim_exe} render ${cli_run_dir} --out ${cli_out}/render.mp4
  --size 160x120 --fps 10 --view top
  OUTPUT "video: ${cli_out}/render.mp4 \\(40 frames, 4.0 s at 10 fps\\)" FILES ${cli_out}/render.mp4
  LABELS flight FIXTURES_REQUIRED cli_run_dir)

hexsim_cli_test(cli_report_help COMMAND ${hexsim_exe} report --help
  OUTPUT "Usage: .*hexsim report \\[OPTIONS\\] \\[run_dir\\]" "--compare TEXT:DIR x 2" "--out "
         "--python " "--script " "--paper-values " "--paper-run ")
hexsim_cli_test(cli_report_bad_flag
  COMMAND ${hexsim_exe} report ${CMAKE_CURRENT_BINARY_DIR} --no-such-flag
  EXIT_CODE 2 OUTPUT "not expected: --no-such-flag")
hexsim_cli_test(cli_report COMMAND ${hexsim_exe} report ${cli_run_dir}
  OUTPUT "${cli_run_dir}/report.html" FILES ${cli_run_dir}/report.html ${cli_run_dir}/path.png
  LABELS flight FIXTURES_REQUIRED cli_run_dir)

# hexsim paper on a miniature paper folder (paper_cli/: one 4 s hover, its values), and
# the flight report of one of its runs with the "Compared with the report" section.
set(paper_cli_dir ${CMAKE_CURRENT_SOURCE_DIR}/paper_cli)
hexsim_cli_test(cli_paper_help COMMAND ${hexsim_exe} paper --help
  OUTPUT "Usage: .*hexsim paper \\[OPTIONS\\]" "--out TEXT REQUIRED" "--seeds " "--first-seed " "-j,--jobs "
         "--runs " "--paper-dir " "--run " "--fsw ")
hexsim_cli_test(cli_paper_bad_flag COMMAND ${hexsim_exe} paper --out ${cli_out}/unused.md --no-such-flag
  EXIT_CODE 2 OUTPUT "not expected: --no-such-flag")
hexsim_cli_test(cli_paper_bad_run
  COMMAND ${hexsim_exe} paper --paper-dir ${paper_cli_dir} --out ${cli_out}/unused.md --run no_such_run
  EXIT_CODE 2 OUTPUT "hexsim paper: --run no_such_run: no such scenario or replay spec in ")
hexsim_cli_test(cli_paper
  COMMAND ${hexsim_exe} paper --paper-dir ${paper_cli_dir} --seeds 2 --jobs 2 --runs ${cli_out}/paper_runs
          --out ${cli_out}/paper/paper_results.md
  OUTPUT "hexsim paper: 2 flights, 0 replays, 2 at once" "hover_short_paper +seed 1 +[0-9.]+ s  ok"
         "Table I \\(hover_short_paper, 2 seeds\\)" "  n +report std +0.0371  ours +[0-9.]+ \\+- +[0-9.]+  ratio"
         "finding fused_camera +holds" "page: ${cli_out}/paper/paper_results.md" "wall time: [0-9.]+ s"
  FILES ${cli_out}/paper/paper_results.md ${cli_out}/paper_runs/paper_results.json
        ${cli_out}/paper_runs/hover_short_paper/seed_2/metrics.json
  LABELS flight FIXTURES_SETUP cli_paper_runs)
hexsim_cli_test(cli_report_paper
  COMMAND ${hexsim_exe} report ${cli_out}/paper_runs/hover_short_paper/seed_1
          --paper-values ${paper_cli_dir}/report.values.yaml
  OUTPUT "seed_1/report.html"
  FILES ${cli_out}/paper_runs/hover_short_paper/seed_1/paper_comparison.json
        ${cli_out}/paper_runs/hover_short_paper/seed_1/report.html
  LABELS flight FIXTURES_REQUIRED cli_paper_runs)

hexsim_cli_test(cli_export_help COMMAND ${hexsim_exe} export --help
  OUTPUT "Usage: .*hexsim export \\[OPTIONS\\] run_dir" "--out " "--model " "--allow-truncated "
         "--zstd-level ")
hexsim_cli_test(cli_export_bad_flag
  COMMAND ${hexsim_exe} export ${CMAKE_CURRENT_BINARY_DIR} --no-such-flag
  EXIT_CODE 2 OUTPUT "not expected: --no-such-flag")
file(MAKE_DIRECTORY ${cli_out}/no_logs)
hexsim_cli_test(cli_export_no_logs COMMAND ${hexsim_exe} export ${cli_out}/no_logs
  EXIT_CODE 2 OUTPUT "hexsim export: .*/no_logs: no logs to export")
hexsim_cli_test(cli_export_no_folder
  COMMAND ${hexsim_exe} export ${cli_run_dir} --out ${cli_out}/no_such_folder/flight.mcap
  EXIT_CODE 2 OUTPUT "hexsim export: cannot write .*/no_such_folder/flight.mcap: no folder "
  LABELS flight FIXTURES_REQUIRED cli_run_dir)
hexsim_cli_test(cli_export COMMAND ${hexsim_exe} export ${cli_run_dir} --out ${cli_out}/flight.mcap
  OUTPUT "mcap: ${cli_out}/flight.mcap \\(20 channels, [0-9]+ messages, [0-9]+ chunks, [0-9.]+ MB, 4.0 s of log time\\)"
  FILES ${cli_out}/flight.mcap
  LABELS flight FIXTURES_REQUIRED cli_run_dir FIXTURES_SETUP cli_mcap)
hexsim_cli_test(cli_replay_help COMMAND ${hexsim_exe} replay --help
  OUTPUT "Usage: .*hexsim replay \\[OPTIONS\\] run_dir" "--out TEXT REQUIRED" "--camera-rate " "--camera-delay "
         "--camera-delay-std " "--processing-delay " "--camera-noise " "--heading-noise " "--keep-one-in "
         "--noise-std-as-variance " "--seed " "--resynthesize " "--set " "--mocap " "--mocap-clock-offset "
         "--fsw " "--quiet ")
hexsim_cli_test(cli_replay_bad_flag
  COMMAND ${hexsim_exe} replay ${CMAKE_CURRENT_BINARY_DIR} --out ${cli_out}/unused --no-such-flag
  EXIT_CODE 2 OUTPUT "not expected: --no-such-flag")
hexsim_cli_test(cli_replay_no_record COMMAND ${hexsim_exe} replay ${cli_out}/no_logs --out ${cli_out}/unused
  EXIT_CODE 2 OUTPUT "hexsim replay: .*/no_logs: no inputs.log")
hexsim_cli_test(cli_replay_bad_set
  COMMAND ${hexsim_exe} replay ${cli_run_dir} --out ${cli_out}/unused --set world.timestep_s=0.002
  EXIT_CODE 2 OUTPUT "--set world.timestep_s=0.002: a replay can change fsw.\\*, ground_station.\\* and metrics.\\* keys only"
  LABELS flight FIXTURES_REQUIRED cli_run_dir)
hexsim_cli_test(cli_replay COMMAND ${hexsim_exe} replay ${cli_run_dir} --out ${cli_out}/replay_5hz --camera-rate 5
  OUTPUT "replay of ${cli_run_dir}, camera at 5 Hz made again: [0-9.]+ s wall"
         "  n: estimation error mean [-+][0-9.]+ std [0-9.]+" "camera fused [0-9]+, out directory: ${cli_out}/replay_5hz"
  FILES ${cli_out}/replay_5hz/estimate.csv ${cli_out}/replay_5hz/inputs.log ${cli_out}/replay_5hz/metrics.json
  LABELS flight FIXTURES_REQUIRED cli_run_dir)
hexsim_cli_test(cli_run_mcap
  COMMAND ${hexsim_exe} run ${cli_scenario} --out ${cli_out}/run_mcap --quiet --mcap
  OUTPUT "hover_short: PASS" "mcap: ${cli_out}/run_mcap/flight.mcap \\(20 channels, "
  FILES ${cli_out}/run_mcap/flight.mcap
  LABELS flight FIXTURES_SETUP cli_mcap)

hexsim_cli_test(cli_bench_help COMMAND ${hexsim_exe} bench --help
  OUTPUT "Usage: .*hexsim bench \\[OPTIONS\\]" "--scenario " "--duration " "--out " "--video ")
hexsim_cli_test(cli_bench_bad_flag
  COMMAND ${hexsim_exe} bench --duration 1 --out ${cli_out}/unused --no-such-flag
  EXIT_CODE 2 OUTPUT "not expected: --no-such-flag")
hexsim_cli_test(cli_bench COMMAND ${hexsim_exe} bench --duration 1 --out ${cli_out}/bench
  OUTPUT "sim_time_s=1.0 flight_wall_s=" "realtime_factor=[0-9.]+ physics_only_factor=[0-9.]+"
         "pty_round_trip_us=[0-9.]+ lockstep_answers=[0-9]+" "peak_rss_hexsim_MB=[0-9.]+"
         "cpu_hexsim_s=[0-9.]+ cpu_hexfsw_s=[0-9.]+"
  LABELS flight)

set(board_options "--pty " "--device " "--model " "--baud " "--seed " "--duration " "--arm-time "
    "--throttle " "--external-switch-off " "--noise-free " "--clock " "--status-interval "
    "--mocap-url " "--mocap-rate " "--mocap-record " "--answer-deadline ")
hexsim_cli_test(cli_fc_emulator_help COMMAND ${hexsim_exe} fc-emulator --help
  OUTPUT "Usage: .*hexsim fc-emulator \\[OPTIONS\\]" ${board_options})
hexsim_cli_test(cli_fc_emulator_bad_flag
  COMMAND ${hexsim_exe} fc-emulator --pty --duration 0.1 --no-such-flag
  EXIT_CODE 2 OUTPUT "not expected: --no-such-flag")
hexsim_cli_test(cli_fc_emulator COMMAND ${hexsim_exe} fc-emulator --pty --duration 0.3 --noise-free
  OUTPUT "pty: /dev/pts/[0-9]+" "t=0.3 s armed=0 external=0 ")

hexsim_cli_test(cli_gs_emulator_help COMMAND ${hexsim_exe} gs-emulator --help
  OUTPUT "Usage: .*hexsim gs-emulator \\[OPTIONS\\]" ${board_options} "=udp://127.0.0.1:5010")
hexsim_cli_test(cli_gs_emulator_bad_flag
  COMMAND ${hexsim_exe} gs-emulator --pty --duration 0.1 --no-such-flag
  EXIT_CODE 2 OUTPUT "not expected: --no-such-flag")
hexsim_cli_test(cli_gs_emulator_bad_url
  COMMAND ${hexsim_exe} gs-emulator --pty --duration 0.1 --mocap-url tcp://127.0.0.1:5010
  EXIT_CODE 2 OUTPUT "--mocap-url: not a udp:// URL: tcp://127.0.0.1:5010")
# The stream goes to the discard port: nobody listens, and sending never blocks.
hexsim_cli_test(cli_gs_emulator COMMAND ${hexsim_exe} gs-emulator --pty --duration 0.3 --noise-free
  --mocap-url udp://127.0.0.1:9 --mocap-record ${cli_out}/gs_emulator_poses.csv
  OUTPUT "pty: /dev/pts/[0-9]+" "mocap: udp://127.0.0.1:9" "t=0.3 s armed=0 .* mocap=[0-9]+ "
  FILES ${cli_out}/gs_emulator_poses.csv)
# --- end hexsim command line ---

# --- MCAP exports read back by an independent reader ---
# tools/mcap_check/check_mcap.js with the @mcap/core npm package under node, installed
# from the pinned package-lock.json into the build tree (tools/mcap_check/install; npm
# must reach its registry the first time, or this fails). The checked files: the export
# of the CLI's run, the one `hexsim run --mcap` writes, and those app_mcap_export_test
# writes of a real-time run and of a real flight's hexfsw logs.
find_program(HEXSIM_NODE node)
if(NOT HEXSIM_NODE)
  set(HEXSIM_NODE node)
endif()
set(mcap_check_modules ${CMAKE_BINARY_DIR}/mcap_check)
add_test(NAME mcap_check_install
  COMMAND ${HEXSIM_SOURCE_DIR}/tools/mcap_check/install ${mcap_check_modules})
set_tests_properties(mcap_check_install PROPERTIES LABELS unit FIXTURES_SETUP mcap_check_modules)
function(hexsim_mcap_check name run_dir mcap fixture)
  add_test(NAME ${name}
    COMMAND ${HEXSIM_NODE} ${HEXSIM_SOURCE_DIR}/tools/mcap_check/check_mcap.js ${run_dir} ${mcap}
            ${ARGN})
  set_tests_properties(${name} PROPERTIES LABELS flight
    ENVIRONMENT NODE_PATH=${mcap_check_modules}/node_modules
    FIXTURES_REQUIRED "mcap_check_modules;${fixture}"
    PASS_REGULAR_EXPRESSION "mcap check: OK" FAIL_REGULAR_EXPRESSION "FAILED")
endfunction()
# ExportRunToMcap on the CLI's run; it also writes the real-time and real-flight run
# directories checked below.
add_executable(app_mcap_export_test mcap_export_test.cc)
target_link_libraries(app_mcap_export_test PRIVATE hexsim_app GTest::gtest_main)
target_include_directories(app_mcap_export_test PRIVATE ${HEXSIM_SOURCE_DIR})
target_compile_definitions(app_mcap_export_test PRIVATE HEXSIM_CLI_RUN_DIR="${cli_run_dir}"
                           HEXSIM_MCAP_EXPORT_DIRS="${cli_out}/mcap_export")
gtest_discover_tests(app_mcap_export_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS flight
                     FIXTURES_REQUIRED cli_run_dir FIXTURES_SETUP mcap_export_dirs)
# The simulated run's file holds everything tools/foxglove_layout.json shows.
hexsim_mcap_check(mcap_check_cli_export ${cli_run_dir} ${cli_out}/flight.mcap cli_mcap
  --layout ${HEXSIM_SOURCE_DIR}/tools/foxglove_layout.json)
hexsim_mcap_check(mcap_check_run_mcap ${cli_out}/run_mcap ${cli_out}/run_mcap/flight.mcap cli_mcap)
hexsim_mcap_check(mcap_check_realtime ${cli_out}/mcap_export/realtime
  ${cli_out}/mcap_export/realtime/flight.mcap mcap_export_dirs)
hexsim_mcap_check(mcap_check_real_flight ${cli_out}/mcap_export/real_flight
  ${cli_out}/mcap_export/real_flight/flight.mcap mcap_export_dirs)

# The Ground Station link under attack during a real flight (gs_attack_test.sh): the
# attacker is a process of its own on loopback.
add_executable(gs_attacker gs_attacker.cc)
target_link_libraries(gs_attacker PRIVATE hexsim_wire)
target_include_directories(gs_attacker PRIVATE ${HEXSIM_SOURCE_DIR})
add_test(NAME gs_link_attack
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/gs_attack_test.sh ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}
          ${HEXSIM_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/gs_link_attack)
# A --realtime hover (30 s of wall time, so that the attacks span the flight), run alone.
set_tests_properties(gs_link_attack PROPERTIES LABELS realtime RUN_SERIAL TRUE TIMEOUT 120)
add_dependencies(gs_attacker hexsim hexfsw)

# Tune files, the validation comparison and the workers' Slurm script (hexsim tune).
hexsim_gtest(app_tune_test SOURCES tune_test.cc LIBS hexsim_tune)

# hexsim tune: its flags, a bad tune file (exit 2 naming file, line and key), and, with
# the Python module built, the detuned-LQR study end to end.
hexsim_cli_test(cli_tune_help COMMAND ${hexsim_exe} tune --help
  OUTPUT "Usage: .*hexsim tune \\[OPTIONS\\] tune" "--out TEXT REQUIRED" "--trials " "-j,--jobs " "--slurm "
         "--python " "--python-path " "--alpha " "--partition " "--max-parallel " "--dry-run ")
hexsim_cli_test(cli_tune_bad_key
  COMMAND ${hexsim_exe} tune ${CMAKE_CURRENT_SOURCE_DIR}/tune/bad_key.tune.yaml --out ${cli_out}/tune_bad
  EXIT_CODE 2
  OUTPUT "bad_key.tune.yaml:4: key 'parameters.control.lqr.q_position_per_m2': not a key of hexfsw's configuration"
  LABELS unit python)
if(HEXSIM_PYTHON)
  add_test(NAME tune_detuned_study
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/tune_study_test.py $<TARGET_FILE:hexsim>
            ${HEXSIM_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/tune_detuned)
  set_tests_properties(tune_detuned_study PROPERTIES LABELS "python;flight" TIMEOUT 600
    PASS_REGULAR_EXPRESSION "tune_study_test: PASS")
endif()
hexsim_cli_test(cli_tune_slurm_dry_run
  COMMAND ${hexsim_exe} tune ${HEXSIM_SOURCE_DIR}/scenarios/tuning/lqr_detuned.tune.yaml --out ${cli_out}/tune_slurm
          --slurm --dry-run --jobs 3 --max-parallel 2
  OUTPUT "lqr_detuned: 3 workers as an array job: sbatch .*/tune_slurm/workers/tune.sbatch"
  FILES ${cli_out}/tune_slurm/workers/tune.sbatch ${cli_out}/tune_slurm/study.json)
