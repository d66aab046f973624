name: hover_outage_6s
description: >
  Hover at 1 m; at t = 12 s the MoCap loses the vehicle for 6.0 s: hold on dead
  reckoning 1 s after the last fix, then, longer than camera_lost_land_s (3 s): the hold ends in a failsafe landing
  where the vehicle is (idle at the floor).
duration_s: 45
seed: 21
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
      - {type: hover, duration_s: 20.0}
      - {type: land, descent_speed_m_s: 0.3, touchdown_speed_m_s: 0.1, sink_m: 0.05}
faults:
  - {type: mocap_outage, t_s: 12.0, duration_s: 6.0}
metrics:
  start_s: 6
expect:
  tracking.n.std: {max: 0.1}
  tracking.e.std: {max: 0.1}
  tracking.d.std: {max: 0.06}
  estimation.n.std: {max: 0.3}
  estimation.e.std: {max: 0.3}
  estimation.d.std: {max: 0.15}   # dead reckoning in d: 0.107 mean, 0.30 max over seeds 1-12
