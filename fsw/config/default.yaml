# hexfsw configuration: every parameter the flight software uses.
# SI units (named in each key) except in `units`, the one table between MikroKopter
# values and SI. A key left out keeps the built-in default, which equals the value
# written here; an unknown key, a wrong type or a value out of range is an error
# naming the key and line. `hexfsw --set key.path=value` overrides single values.

vehicle:                       # report Section II-B; omega in motor units 0-255
  mass_kg: 2.0
  g_m_s2: 9.81                 # standard gravity to three digits, as the simulated room's (models/mocap_room.xml)
  k_F_N_per_unit2: 0.00017     # thrust per omega^2, eq. (1); hover omega = sqrt(m g / 6 k_F)
  lambda_1: 0.0001             # rotor drag N / (unit m/s), eq. (3)
  lam1x: 0.0001                # rotor drag used on body x by eq. (22); omit to use lambda_1
  lam1y: 0.0001                # rotor drag used on body y by eq. (22); omit to use lambda_1
  k_m_per_s: 20.0              # motor first-order rate, eq. (15)
  motor_min_unit: 8.0          # Gas_Min of the board
  motor_max_unit: 230.0        # Gas_Max of the board

units:
  debug:                       # D frame Analog[index]: SI value = raw x scale (body FRD)
    angle_nick_rad: 0.0017453292519943296   # index 0 AngleNick -> theta, 0.1 deg
    angle_roll_rad: 0.0017453292519943296   # index 1 AngleRoll -> phi, 0.1 deg
    acc_nick_m_s2: 0.01        # index 2 AccNick -> specific force x
    acc_roll_m_s2: 0.01        # index 3 AccRoll -> specific force y
    yaw_gyro_rad_s: 0.001      # index 4 YawGyro -> r
    acc_z_m_s2: 0.01           # index 6 AccZ -> specific force z (about -9.81 hovering)
    gas_unit: 1.0              # index 7 Gas -> throttle in use, motor units
    voltage_V: 0.1             # index 9 Voltage
    motor_unit: 1.0            # indices 12-15, 18, 25 Motor1..Motor6 -> motor units
    gyro_nick_rad_s: 0.001     # index 16 GyroNick -> q
    gyro_roll_rad_s: 0.001     # index 17 GyroRoll -> p
  extern_control:              # ExternControl field = round(SI command / scale), clamped
    nick_rad_per_unit: 0.0034906585039886592   # theta per Nick unit (Stick_P x angle per stick unit), 0.2 deg
    roll_rad_per_unit: 0.0034906585039886592   # phi per Roll unit, 0.2 deg
    yaw_rad_s_per_unit: 0.01   # yaw-rate setpoint per Yaw unit
    gas_min_unit: 0            # lowest Gas sent (motor units)
    gas_max_unit: 220          # highest Gas sent (motor units)
    nick_max_unit: 127         # |Nick| limit
    roll_max_unit: 127         # |Roll| limit
    yaw_max_unit: 127          # |Yaw| limit

serial:
  debug_interval_10ms: 2       # `d` interval in units of 10.24 ms; the firmware adds 1-2 ms (2: about 45 Hz)
  debug_renew_s: 1.0           # renew the D subscription this often (it lapses after 4 s)
  request_retry_s: 0.5         # resend an unanswered start-up request after this
  startup_timeout_s: 10.0      # give up the start-up handshake after this
  confirm_timeout_frames: 5    # a `B` not seen within this many later `b` frames is missing

estimator:                     # EKF, eq. (17)-(23); states n e d u v w phi theta psi bx by bz s ax ay
                               # (s: thrust scale, thrust per omega^2 per mass = s k_F / m;
                               # ax, ay: accelerometer x/y biases beyond alpha_x, alpha_y)
  P0_diag: [0.01, 0.01, 0.01, 0.01, 0.01, 0.01, 0.003, 0.003, 0.01, 0.0001, 0.0001, 0.0001, 0.01, 0.01, 0.01]   # SI^2
  Q_diag_psd: [0.0, 0.0, 0.0, 0.003, 0.003, 0.003, 0.0, 0.0, 0.0, 1e-07, 1e-07, 1e-07, 1e-05, 2.5e-07, 2.5e-07]   # SI^2 / s
  G_diag_psd: [2e-05, 2e-05, 2e-05, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1]   # p q r (rad/s)^2 s, m1..m6 unit^2 s
  R_acc_var_m2_s4: [0.05, 0.05, 0.05]   # accelerometer x y z variances (z: in the air, or traditional)
  R_cam_var: [0.0004, 0.0004, 0.0004, 0.000289]   # camera n e d [m^2], psi [rad^2], eq. (23)
  alpha_x_m_s2: 0.0            # predetermined accelerometer bias, body x, eq. (21)
  alpha_y_m_s2: 0.0            # predetermined accelerometer bias, body y, eq. (21)
  gyro_bias_init_rad_s: [0.0, 0.0, 0.0]   # initial gyro bias when not taken from the mean
  substeps: 10                 # prediction sub-steps per IMU interval
  accel_model: rotor_drag      # rotor_drag (eq. 21-22) | traditional
  motor_model: setpoint        # setpoint (omega = motor value) | first_order (eq. 15)
  delay_compensation: true     # fuse through the delayed buffer; false: on arrival (Fig. 4)
  max_delay_s: 0.6             # oldest camera measurement that can still be fused
  imu_period_min_s: 0.02       # shortest IMU period; sizes the history buffer
  max_cameras_in_horizon: 32   # camera measurements kept inside the horizon
  camera_future_tolerance_s: 0.05   # a camera stamped later than now by more is rejected
  imu_hiccup_threshold_s: 0.07 # IMU interval above this is a hiccup (report: 0.07 s)
  imu_gap_max_s: 1.0           # IMU interval above this resets the filter
  acc_gate_chi2: 21.1          # chi-square gate, accelerometer update (0: off)
  cam_gate_chi2: 23.5          # chi-square gate, camera update (0: off)
  thrust_scale_min: 0.5        # the thrust-scale state is kept inside [min, max]
  thrust_scale_max: 2.0
  init_camera_fixes: 1         # camera fixes averaged for initialisation
  init_average_samples: 20     # IMU samples averaged for the initial attitude and bias
  init_gyro_bias_from_mean: true   # initial gyro bias from the mean gyro at rest

control:                       # flatness feedforward + LQR feedback, eq. (24)-(29)
  lqr:                         # x^T Q x + u^T R u on the model of eq. (29); K from the CARE at start
    q_pos_per_m2: [4.0, 4.0, 6.0]        # n e d
    q_vel_per_m2_s2: [1.0, 1.0, 1.5]     # n' e' d'
    q_psi_per_rad2: 2.0
    q_int_per_m2_s2: [0.5, 0.5, 1.0]     # position-error integrals (integrator only)
    r_acc_per_m2_s4: [1.0, 1.0, 1.0]     # n'' e'' d''
    r_psi_rate_per_rad2_s2: 1.0          # psi'
    use_integrator: true         # removes the hover offset the board's own attitude bias leaves
  integral_limit_m_s: 1.0      # anti-windup clamp on each position-error integral
  limits:                      # saturations (the report's Saturate calls)
    accel_max_horizontal_m_s2: 3.0
    accel_max_up_m_s2: 4.0
    accel_max_down_m_s2: 4.0
    max_tilt_rad: 0.35         # angle between k_b and the vertical
    thrust_min_N: 2.0          # vertical thrust component, lower bound
    thrust_max_N: 40.0
    yaw_rate_max_rad_s: 1.0

flight:
  armed_motor_min_unit: 8.0    # all six motor values at least this: the board is armed
  armed_hold_s: 0.5            # armed this long before the takeoff starts
  landed_speed_m_s: 0.1        # vertical speed below this at the floor: touched down
  landed_hold_s: 1.0           # touched down this long: motors to idle
  liftoff_height_m: 0.05       # takeoff: on the floor until liftoff_fixes camera fixes this far
  liftoff_fixes: 3             # above the fixes at the floor, or until the upward specific force is
  liftoff_accel_m_s2: 0.5      # this far beyond its value at rest over liftoff_accel_samples
  liftoff_accel_samples: 5     # IMU samples (docs/estimator.md, the floor)
  takeoff_thrust_start: 0.7    # spool-up until the liftoff: thrust from this x m g, up by
  takeoff_thrust_ramp_per_s: 0.5   # this x m g per second, at most takeoff_thrust_max x m g;
  takeoff_thrust_max: 1.8      # the trajectory starts at the liftoff
  liftoff_timeout_s: 3.0       # no liftoff this long after the ramp's top: motors to idle
  touchdown_accel_m_s2: 0.3    # landing: upward specific force this far beyond the motors'
  touchdown_accel_samples: 5   # thrust per mass over this many IMU samples: touchdown, motors to idle
  touchdown_accel_stale_m_s2: 0.6   # ... with the camera stale (dead reckoning moves the thrust scale)
  touchdown_arm_height_m: 0.3  # the touchdown detector is armed this close above the takeoff point
  trajectory:                  # takeoff first, land last; each segment starts where the previous ended
    # types and fields: hover {duration_s}; smooth_line {end_ned_m, max_speed_m_s,
    # max_accel_m_s2, hover_before_s, hover_after_s}; takeoff {height_m,
    # max_climb_speed_m_s}; land {descent_speed_m_s, touchdown_speed_m_s, sink_m};
    # waypoints {waypoints: [{p_ned_m, psi_rad, hold_s}], max_speed_m_s,
    # max_yaw_rate_rad_s}; circle {radius_m, speed_m_s, revolutions, clockwise,
    # center_bearing_rad, max_accel_m_s2}; figure8 {half_length_m, speed_m_s, laps,
    # axis_bearing_rad, max_accel_m_s2}. Land touches down at the takeoff point's d.
    - type: takeoff
      height_m: 1.0
      max_climb_speed_m_s: 0.5
    - type: hover
      duration_s: 10.0
    - type: land
      descent_speed_m_s: 0.2
      touchdown_speed_m_s: 0.1
      sink_m: 0.05

camera:
  mode: push                   # push (GS sends at its rate) | trigger (hexfsw triggers)
  rate_hz: 10.0                # trigger rate (trigger mode)
  clock_offset: estimate       # estimate (time-sync exchanges) | fixed (fixed_offset_s)
  fixed_offset_s: 0.0          # Ground Station clock minus vehicle clock, when fixed
  time_sync_period_s: 0.5      # time-sync request period (estimate mode)
  time_sync_min_exchanges: 8   # exchanges before the estimate is used
  time_sync_step_threshold: 12 # CUSUM of the exchanges' residuals (in fit scatters) above
                               # this: the GS clock was set, restart the fit (0: never)
  gs_read: auto                # when GS packets are read: on_arrival (exact time-sync
                               # stamps) | d_frame (lockstep order) | auto: on_arrival
                               # with --clock monotonic, d_frame with --clock sim

failsafe:
  camera_lost_hold_s: 1.0      # no fused camera this long: hold position on dead reckoning
  camera_lost_land_s: 3.0      # no fused camera this long: descend and land
  camera_inconsistent_fixes: 10   # this many fixes gated in a row: camera inconsistent with the
                               # estimate, hold on dead reckoning, then land (0: off)
  camera_regained_s: 1.0       # in a camera-lost hold, fixes fused again over this long
  camera_regained_max_gap_s: 0.6   # (no gap between two above this) are the camera back:
  on_camera_regained: resume   # resume (rejoin the plan where the hold paused it) | land | hold
  hold_max_s: 15.0             # a failsafe hold this long lands, whatever the camera does
  max_resumes: 3               # the camera back after this many resumes in a flight: land
  rejoin_speed_m_s: 0.3        # the rejoin: minimum jerk from the hold point to the paused
  rejoin_min_s: 2.0            # plan's state at this peak speed, at least this long
  land_rebase_m: 0.5           # a failsafe landing this far from the estimate: land where it is
  dead_reckoning_max_tilt_rad: 0.1   # a failsafe landing on dead reckoning commands at most this tilt
  failsafe_descent_m_s: 0.3    # descent rate of a failsafe landing
  failsafe_touchdown_m_s: 0.1  # its speed at the floor (at most the descent rate)
  slow_descent_thrust_fraction: 0.95   # a landing's time out with no touchdown seen nor the camera's
                               # word: level descent, measured specific force held at this x g
  slow_descent_gain_per_s: 2.0 # its thrust changes by this x m x (specific force error) per s
  slow_descent_touchdown_fraction: 0.75   # thrust below this x m g with the specific force still
                               # at the descent's: the floor carries the vehicle, motors to idle
  d_frame_silence_s: 0.5       # no D frame this long: link lost, exit code 5
  tilt_failure_rad: 1.05       # estimated tilt above this (60 deg) in the air: a tumble...
  tilt_failure_s: 0.3          # ... for this long: motors off (flight termination)
  low_battery_V: 13.2          # board voltage below this (4S at 3.3 V/cell, the FlightCtrl's
  low_battery_s: 2.0           # warning) this long in the air: descend and land (0 V: off),
  low_battery_filter_s: 1.0    # the voltage low-passed with this time constant

log:
  flush_period_s: 0.5          # CSV files flushed at least this often (vehicle time)
  fsync_period_s: 1.0          # every log file fsync'd at least this often, and at the end
  events_reserve_bytes: 65536  # taken for events.log at the start: its lines still fit on a full disk

gs_link:                       # the signed Ground Station link (--gs-key), receiver rules
  link_id: 0                   # hexfsw's own signing link id (Ground Stations use others)
  stale_window_s: 2.0          # signed packets older than this (vs the newest seen) are stale
  max_packets_per_s: 2000      # packets checked per second and connection; more are dropped
  max_packets_burst: 400       # ... back to back (the poses arrive at 10-100 Hz)
  max_bytes_per_drain: 16384   # bytes read per D frame at most, so a flood cannot stall it
  max_pending_connections: 4   # newcomers held while the authenticated peer keeps the link
  pending_timeout_s: 2.0       # a newcomer without a valid signed packet by then is closed
  max_accepts_per_s: 5.0       # connections accepted per second; more are closed at once
  accept_burst: 5              # ... back to back
  time_sync_outstanding: 128   # time-sync requests remembered; a reply must answer one
  report_period_s: 1.0         # rejected packets: one events.log line at most this often
