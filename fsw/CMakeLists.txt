add_subdirectory(estimation)
add_subdirectory(control)

# hexfsw_app: the flight software application (config, logs, FlightCtrl session,
# Ground Station client, flight state machine). It links bridge/wire, the estimator,
# the controller, Eigen and yaml-cpp only; never MuJoCo, OSMesa or sim/ code.
add_library(hexfsw_app STATIC
  board_units.cc
  config.cc
  fc_session.cc
  flight_manager.cc
  flight_software.cc
  gs_client.cc
  gs_transport.cc
  inputs_log.cc
  log_rows.cc
  logging.cc
  vehicle_io.cc
)
hexsim_folder_headers(fsw_headers)
hexsim_headers(hexfsw_app ${fsw_headers})
target_compile_definitions(hexfsw_app PRIVATE HEXSIM_VERSION="${PROJECT_VERSION}")
target_link_libraries(hexfsw_app PUBLIC hexsim_wire hexfsw_estimation hexfsw_control
  hexsim_schema Eigen3::Eigen yaml-cpp)

# hexfsw: the executable that flies the vehicle and, unchanged, the simulation.
add_executable(hexfsw main.cc)
target_link_libraries(hexfsw PRIVATE hexfsw_app CLI11::CLI11)
