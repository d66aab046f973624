# Benchmark programs. They print their figures; nothing here asserts on wall time.
# hexsim_bench(NAME SOURCES... LIBS lib...)
function(hexsim_bench name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS})
  target_compile_definitions(${name} PRIVATE HEXSIM_SOURCE_DIR="${HEXSIM_SOURCE_DIR}")
endfunction()

# MikroKopter wire: decoder throughput and D-frame encode cost.
hexsim_bench(wire_bench SOURCES wire_bench.cc LIBS hexsim_wire benchmark::benchmark)

# Ground Station link: sign and check one packet (ns), a pose through the decoder keyed
# and unkeyed.
hexsim_bench(gs_link_bench SOURCES gs_link_bench.cc LIBS hexsim_wire benchmark::benchmark)

# Estimator: IMU prediction + accelerometer update, delayed camera replay.
hexsim_bench(ekf_bench SOURCES ekf_bench.cc LIBS hexfsw_estimation benchmark::benchmark)

# Flight video: render + encode frames per second (640x480, 30 fps by default).
hexsim_bench(render_bench SOURCES render_bench.cc LIBS hexsim_render)

# Physics: steps/s of the room + vehicle model, bare mj_step vs the rotor-force plugin.
hexsim_bench(physics_bench SOURCES physics_bench.cc LIBS hexsim_core)

# FlightCtrl emulator: per-IMU-frame cost (sensor model + D encode + pty write).
hexsim_bench(flightctrl_bench SOURCES flightctrl_bench.cc LIBS hexsim_flightctrl)

# Flight replay: a 10-minute flight recorded, then hexfsw --replay and hexsim replay
# timed on it (inputs.log size per minute, replay wall time).
hexsim_bench(replay_bench SOURCES replay_bench.cc LIBS hexsim_app)
add_dependencies(replay_bench hexsim hexfsw)
