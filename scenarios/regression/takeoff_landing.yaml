name: takeoff_landing
description: >
  From the floor: arm, take off to 1 m at 0.5 m/s, hover 8 s, land at 0.3 m/s and
  idle the motors. Shows the start-up sequence (estimator initialisation on the
  gear, armed hold) and the landing detector.
duration_s: 30
seed: 14
initial:
  position_ned_m: [0.5, -0.5, 0.0]
  on_floor: true
rc:
  arm_s: 0.5
  throttle_unit: 220
fsw:
  flight:
    trajectory:
      - {type: takeoff, height_m: 1.0, max_climb_speed_m_s: 0.5}
      - {type: hover, duration_s: 8.0}
      - {type: land, descent_speed_m_s: 0.3, touchdown_speed_m_s: 0.1, sink_m: 0.05}
metrics:
  start_s: 2
expect:
  tracking.n.mean: {min: -0.08, max: 0.08}
  tracking.e.mean: {min: -0.08, max: 0.08}
  tracking.d.mean: {min: -0.05, max: 0.05}
  tracking.n.std: {max: 0.06}
  tracking.e.std: {max: 0.06}
  tracking.d.std: {max: 0.04}
  estimation.n.std: {max: 0.04}
  estimation.e.std: {max: 0.04}
  estimation.d.std: {max: 0.05}
  tracking.n.samples: {min: 300, max: 500}
