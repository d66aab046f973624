name: circle_outage_6s
description: >
  Two turns of a 1 m circle at 0.5 m/s at 1 m height; at t = 15 s, in the first
  turn, the MoCap loses the vehicle for 6.0 s: hold on dead reckoning 1 s after the
  last fix, failsafe landing at 3 s. Not yet flown well: dead reckoning from the turn
  drifts about 0.5 m/s^2 off (an attitude error of about 3 deg the fixes had hidden);
  by the time the fixes return the vehicle is 12 m east and still 0.9 m up while its
  estimate is at the floor, the landing's time runs out and the motors go to idle in
  the air.
duration_s: 60
seed: 22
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
      - {type: hover, duration_s: 2.0}
      - {type: circle, radius_m: 1.0, speed_m_s: 0.5, revolutions: 2, max_accel_m_s2: 0.5}
      - {type: hover, duration_s: 2.0}
      - {type: land, descent_speed_m_s: 0.3, touchdown_speed_m_s: 0.1, sink_m: 0.05}
faults:
  - {type: mocap_outage, t_s: 15.0, duration_s: 6.0}
metrics:
  start_s: 6
expect:
  tracking.n.std: {max: 0.15}
  tracking.e.std: {max: 0.15}
  tracking.d.std: {max: 0.06}
  estimation.n.std: {max: 0.3}
  estimation.e.std: {max: 0.3}
  estimation.d.std: {max: 0.1}
