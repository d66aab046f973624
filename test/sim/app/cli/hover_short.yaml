name: hover_short
description: >
  The regression hover cut to its first 4 s (arm at 0.5 s, climb towards 1 m), for the
  command-line tests of hexsim run, test, render and report: short enough to fly in
  well under a second, long enough to fuse a few dozen camera packets.
duration_s: 4
seed: 3
initial:
  position_ned_m: [0.0, 0.0, 0.0]
  on_floor: true
rc:
  arm_s: 0.5
  throttle_unit: 220
fsw:
  flight:
    trajectory:
      - {type: takeoff, height_m: 1.0, max_climb_speed_m_s: 0.5}
      - {type: hover, duration_s: 3600.0}
      - {type: land, descent_speed_m_s: 0.3, touchdown_speed_m_s: 0.1, sink_m: 0.05}
expect:
  counts.camera_fused: {min: 20}
  estimation.d.std: {max: 0.05}
