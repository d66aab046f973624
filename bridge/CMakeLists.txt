# Sim-side endpoints of the two links: the FlightCtrl serial emulator and the
# Ground Station emulator. They use bridge/wire and the simulator's truth as plain data
# (sim/truth_state.h, target hexsim_frames), never MuJoCo (test/bridge/emulators_link_test.cc).
add_subdirectory(flightctrl)
add_subdirectory(groundstation)
add_subdirectory(hexgs)
