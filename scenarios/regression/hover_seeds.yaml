name: hover_seeds
description: >
  The hover of hover.yaml, 36 s long (the last 26 s measured, after the takeoff
  transient), flown for 24 seeds with a statistical golden: hexsim test compares the
  distribution over the seeds of each tracking and estimation error std with the
  golden's (Welch's t test, 1 % false alarms for the scenario as a whole), so that a
  tuning change that worsens the hover tracking by 15 % fails while a seed's luck does
  not.
duration_s: 36
seed: 1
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
metrics:
  start_s: 10
expect:
  tracking.n.std: {max: 0.08}
  tracking.e.std: {max: 0.08}
  tracking.d.std: {max: 0.05}
  estimation.n.std: {max: 0.05}
  estimation.e.std: {max: 0.05}
  estimation.d.std: {max: 0.04}
  tracking.n.samples: {min: 1000}
golden:
  seeds: 24
  first_seed: 1
  false_alarm_rate: 0.01
  metrics: [tracking.n.std, tracking.e.std, tracking.d.std, estimation.n.std, estimation.e.std, estimation.d.std]
