# Sim-side endpoints of the two links: the FlightCtrl serial emulator and the
# Ground Station emulator. They use bridge/wire and the sim core's sample types.
add_subdirectory(flightctrl)
add_subdirectory(groundstation)
add_subdirectory(hexgs)
