name: fault_mocap_outage
description: >
  Hover at 1 m; at t = 12 s the MoCap loses the vehicle for 4 s, longer than the
  flight software's camera_lost_land_s (3 s). Shows the failsafe chain: hold on
  dead reckoning 1 s after the last fix, failsafe landing at 3 s, fixes back
  during the descent, touchdown and motors to idle, no take-off again. Tracking
  metrics count the hover before the outage only (about 4 s of rows); the
  estimation bounds cover the dead-reckoning drift (metres would fail).
  (scenarios/faults/mocap_outage_long.yaml loses the vehicle for 6 s.)
duration_s: 30
seed: 7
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
  - {type: mocap_outage, t_s: 12.0, duration_s: 4.0}
metrics:
  start_s: 8
expect:
  tracking.n.samples: {min: 150, max: 300}
  tracking.n.std: {max: 0.06}
  tracking.e.std: {max: 0.06}
  tracking.d.std: {max: 0.04}
  estimation.n.std: {max: 0.4}
  estimation.e.std: {max: 0.4}
  estimation.d.std: {max: 0.15}   # dead reckoning in d: 0.107 mean, 0.30 max over seeds 1-12
