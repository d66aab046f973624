# hexgs for the simulated room (`hexsim gs-emulator`, `hexsim fc-emulator --mocap-url`):
# the room's native frame is MuJoCo's world (x north, y west, z up) and the body's is
# FLU, so both map to NED / FRD as (+x, -y, -z). Everything else is the default: no
# synthetic corruption, push at 10 Hz, 2 Hz dirty-derivative cutoff.
mocap:
  world_axes: {north: +x, east: -y, down: -z}
  body_axes: {forward: +x, right: -y, down: -z}
  ned_origin_m: [0.0, 0.0, 0.0]
  sample_time: receive
  latency_s: 0.0
