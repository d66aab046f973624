name: fault_motor_failure
description: >
  Hover at 1 m; at t = 12 s motor 3 (back-right) stops for good. Neither the board
  nor the flight software is told. With the board's stock mixer and attitude loop
  the vehicle does not keep its attitude on five motors: it rolls over. The flight
  software's attitude-failure detector (failsafe.tilt_failure_rad/_s) sees the tilt
  and sends Gas 0 about 0.3 s later; the vehicle comes down near the hover point
  with the motors at the board's minimum (its attitude loop still runs while the
  board is armed). The metrics (and so the golden file) cover the hover before the
  failure: what follows is a tumble whose error statistics change with any small
  change anywhere, which would make a golden band meaningless. The bounds check
  that the flight ran to its end, came down, and that the thrust was cut.
  (scenarios/faults/motor_failure_rolls_over.yaml bounds the tumble itself.)
duration_s: 30
seed: 9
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
faults:
  - {type: motor_failure, t_s: 12.0, motor: 3}
metrics:
  start_s: 8
  end_s: 12
expect:
  tracking.n.samples: {min: 150, max: 300}
  final.d_m: {min: -0.3}
  final.motor_max_unit: {max: 60}
