name: circle_outage_6s
description: >
  Two turns of a 1 m circle at 0.5 m/s at 1 m height; at t = 15 s, in the first
  turn, the MoCap loses the vehicle for 6.0 s: hold on dead reckoning 1 s after the
  last fix, failsafe landing at 3 s. The y accelerometer reads about 0.1 m/s^2 off
  (its turn-on bias, seed 22), which the rotor-drag model (0.042 /s at hover) would
  take for 2.4 m/s of side velocity once the fixes are gone; the estimator's
  accelerometer-bias states learn it while the camera is there (+0.099 against the
  board's +0.097 m/s^2), the side-velocity error after 5 s of dead reckoning is
  0.2 m/s, and the vehicle lands upright about 2.6 m from the take-off point.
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
  estimation.n.std: {max: 0.5}
  estimation.e.std: {max: 0.5}
  estimation.d.std: {max: 0.25}
