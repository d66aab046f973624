name: hover_short_paper
description: >
  The command-line hover (cli/hover_short.yaml, 4 s) as the one run of a miniature paper
  folder, for the tests of hexsim paper and of the report's "Compared with the report".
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
