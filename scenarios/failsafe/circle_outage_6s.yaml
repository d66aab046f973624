name: circle_outage_6s
description: >
  Two turns of a 1 m circle at 0.5 m/s at 1 m height; at t = 15 s, in the first
  turn, the MoCap loses the vehicle for 6.0 s: hold on dead reckoning 1 s after the
  last fix, failsafe landing at 3 s. The y accelerometer reads about 0.1 m/s^2 off
  (its turn-on bias, seed 22), which the rotor-drag model (0.042 /s at hover) takes
  for 2.4 m/s of side velocity once the fixes are gone; with the biases learned from
  the drag innovation while the camera is there (estimator.accel_bias_tau_s) the
  side-velocity error after 5 s of dead reckoning is 0.41 m/s instead of 1.9, the
  returning fixes are fused (2.3 m from the landing's point: it starts again where
  the vehicle is) and it lands upright about 3.5 m from the take-off point. Without
  the learning the estimate reached the floor 0.9 m up; a landing on dead reckoning
  now never idles the motors in the air (failsafe.slow_descent_*).
duration_s: 60
seed: 22
initial:
  position_ned_m: [0.0, 0.0, 0.0]
  on_floor: true
rc:
  arm_s: 0.5
  throttle_unit: 220
fsw:
  estimator:
    accel_bias_tau_s: 5.0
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
