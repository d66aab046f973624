# hexsim_app: scenario loading, the lockstep runner, metrics, child-process management
# and the subcommands of the hexsim CLI. It links hexfsw_app for hexfsw's configuration
# reader, which checks a scenario's `fsw:` overrides when the scenario loads.
add_library(hexsim_app STATIC
  csv_table.cc
  mcap_writer.cc
  mcap_export.cc
  export_command.cc
  metrics.cc
  fault_schedule.cc
  progress.cc
  child_process.cc
  wall_clock.cc
  process_pool.cc
  suite.cc
  sweep.cc
  sweep_command.cc
  slurm_script.cc
  dispersion.cc
  statistics.cc
  scenario.cc
  runner.cc
  truth_log.cc
  run_command.cc
  test_command.cc
  report_command.cc
  paper.cc
  paper_command.cc
  bench_command.cc
  render_command.cc
  replay.cc
  replay_command.cc
  fc_emulator_command.cc
  gs_emulator_command.cc
)
hexsim_folder_headers(app_headers)
hexsim_headers(hexsim_app ${app_headers})
target_link_libraries(hexsim_app PUBLIC
  hexsim_hexgs hexsim_render hexsim_flightctrl hexsim_groundstation hexsim_core hexsim_schema
  hexsim_wire hexfsw_app
  yaml-cpp nlohmann_json::nlohmann_json Eigen3::Eigen CLI11::CLI11 Threads::Threads
  PkgConfig::ZSTD)
target_compile_definitions(hexsim_app PRIVATE HEXSIM_SOURCE_DIR="${HEXSIM_SOURCE_DIR}")

# hexsim_tune: `hexsim tune`, the tuning studies, which check the tuned keys against
# hexfsw's configuration schema (hexfsw_app).
add_library(hexsim_tune STATIC
  tune.cc
  tune_command.cc
)
target_link_libraries(hexsim_tune PUBLIC hexsim_app hexfsw_app)
target_compile_definitions(hexsim_tune PRIVATE HEXSIM_SOURCE_DIR="${HEXSIM_SOURCE_DIR}"
                           HEXSIM_PYTHON_DIR="${CMAKE_BINARY_DIR}/python")

# The one user-facing command line tool.
add_executable(hexsim main.cc)
if(HEXSIM_SANITIZE)
  # Its renderer's OSMesa driver keeps allocations until exit (see the file).
  target_sources(hexsim PRIVATE ${HEXSIM_SOURCE_DIR}/sim/render/lsan_suppressions.cc)
endif()
target_link_libraries(hexsim PRIVATE hexsim_app hexsim_tune)
