# hexsim_flightctrl: the emulated MikroKopter FlightCtrl board (protocol, IMU, inner
# loop, RC transmitter, serial line timing) and its pty/serial link. It takes the
# simulator's truth as plain data (hexsim_frames) and does not link MuJoCo.
add_library(hexsim_flightctrl STATIC
  flightctrl_params.cc
  imu_model.cc
  inner_loop.cc
  rc_transmitter.cc
  serial_line.cc
  flightctrl_emulator.cc
  flightctrl_link.cc
)
hexsim_folder_headers(flightctrl_headers)
hexsim_headers(hexsim_flightctrl ${flightctrl_headers})
target_link_libraries(hexsim_flightctrl PUBLIC hexsim_param_schema hexsim_wire hexsim_frames hexsim_standard_normal)
