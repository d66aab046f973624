name: motor_failure_rolls_over
description: >
  Hover at 1 m; at t = 12 s motor 3 (back right) stops for good. What happens, and why.
  The vehicle has the thrust: 2.0 kg needs 138.7 units on six motors (k_F = 1.7e-4 N per
  unit^2), 169.9 on four, and four motors at Gas_Max (230) give 36.0 N, 1.83 times the
  weight. The moments are the problem. Motor 3 took 3.27 N off the right rear: a roll
  moment of 0.79 N m (right side down), 0.46 N m nose up and 0.052 N m of yaw. On five
  motors roll, pitch and yaw balance only with motor 6, the one opposite, stopped
  (motors 1 and 4 equal, 2 and 5 equal, 169.9 units each): with 6 at Gas_Min (8 units)
  motors 1, 2, 4 and 5 cannot cancel its 5.2e-4 N m of clockwise yaw, and no setting of
  them gives counter-clockwise yaw at all. The board's mixer is a fixed table, eq. (16)
  (the MikroKopter FlightCtrl has no motor-failure compensation); to reach that balance
  it needs delta_psi = delta_theta = -40.5 and delta_phi = -81 units at a base of 170,
  beyond its nick/roll limit (40) and yaw limit (25), and its pitch and yaw corrections,
  which motor 3 used to cancel on the roll axis, now roll the vehicle further right
  through motor 2 (with the firmware's wider limits, yaw up to half the gas, it rolls
  over all the same: the loop does not get there before the tilt is lost). It rolls over: tilt 60 deg about 0.37 s after the failure, on its
  back on the floor about 0.66 s after it, 0.8-1.6 m east of the hover point, hitting
  at about 4 m/s. hexfsw's attitude-failure detector (tilt above failsafe.tilt_failure_rad,
  60 deg, for failsafe.tilt_failure_s, 0.3 s) goes from hover straight to idle, Gas 0,
  at about t = 12.7 s, 50-90 ms after the vehicle hit the floor: at 1 m nothing is
  left to save, the detector stops the motors on the floor (the board, still armed,
  keeps them near its minimum). The bounds assert that sequence; a flight that one day
  keeps its attitude fails them.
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
expect:
  # Idle (the attitude failure's motors-off) from 12.0-13.0 s to the end at 30 s, and no
  # failsafe landing or plan landing on the way: hover -> idle directly.
  modes.idle: {min: 17.0, max: 18.0}
  modes.failsafe: {max: 0}
  modes.land: {max: 0}
  # It turns over and lands on its back, 0.3-1.0 s after the failure.
  attitude.max_tilt_rad: {min: 2.6}
  touchdown.contact_s: {min: 12.3, max: 13.0}
  final.on_ground: {min: 1}
  final.upright: {max: 0}
  final.tilt_rad: {min: 2.8}
  # Rolled right (east: the hover heads north) of the hover point (about n=0.05 e=0.05).
  final.n_m: {min: -1.5, max: 0.5}
  final.e_m: {min: 0.3, max: 2.5}
  # Motors near the board's minimum at the end (Gas 0; its attitude loop still runs).
  final.motor_max_unit: {max: 30}
