# The report's Table I flight as it was flown (Section IV, Figs 22-30, Table II), not
# the clean 2 Hz hover of table1_hover_2hz.yaml:
#
# - hover about n, e, d = 1.5, -0.5, -0.5 for the whole flight, "four and a half
#   minutes" in all (Section IV): takeoff from the floor below, 258 s of hover, landing;
# - the Ground Station "at 10 Hz" with both of its bugs at once: the c_counter that kept
#   one pose packet in five (Section III-B3, so the estimator saw 2 Hz), and the noise
#   scaled by the variance instead of its square root (Section IV: 0.0004 m and
#   0.0003 rad instead of 0.02 m and 0.017 rad); the filter still assumes the intended
#   0.02 m / 0.017 rad (its R_cam, from which the Ground Station drew the noise);
# - 0.1 s image-processing delay before sending and the 0.19 +- 0.06 s wireless link
#   delay the report measured over several flights (Section IV);
# - the flight pack (battery, the default 4S 5000 mAh LiPo from full charge): the rotor
#   speed for a given setpoint falls as the pack sags over 4.5 minutes;
# - the gains kept conservative (Section IV: "We kept the gains conservative so that any
#   spikes in the estimates would not cause drastic position changes"; Section V: "soft
#   gains"): the LQR position weights a quarter of the shipped tuning's, which halves the
#   position gain, and no integrator (Section III-C1: useIntegrator was false "for the
#   results in this report");
# - the vehicle-vs-configuration differences the report itself names, each a physical
#   cause of the simulated vehicle (hexfsw's configuration stays the shipped, nominal
#   one but for the gains above):
#   * the FlightCtrl board does not sit square on the frame (imu.mounting_rpy_rad): the
#     report's phi and theta estimates are biased by -0.019 rad and +0.02 rad
#     (Figs 25 and 26), and Section V notes how the hardware mounting made the vehicle
#     harder to tune; the board here is rolled -0.019 rad and pitched +0.02 rad against
#     the rotor plane, so the board's own attitude loop and hexfsw's estimator level the
#     board, not the thrust axis;
#   * a lateral accelerometer bias (imu.acc_bias_frd_m_s2): the report blames its poor v
#     (Fig. 29, mean error 0.1133 m/s) and so its poor east (Fig. 23) on "a poor choice
#     for the constant lambda_1" in that direction, and then fixes both with lambda_1
#     unchanged by raising the lateral (j_b) accelerometer bias of eq. (21) "after it was
#     observed that the accelerometer had a bias during flight" (Figs 31-34). The board
#     here has a body-y accelerometer residual of 0.05 m/s^2 (one sigma of the simulated
#     board's calibration residual, ImuParams.acc_bias_turn_on_std_m_s2) that hexfsw's
#     predetermined alpha_y (0, as flown) does not know. The filter's lambda_1 stays the
#     report's 0.0001 (Section IV: "lambda_1 = 0.0001 and k_F = 0.00017 ... in both cases").
# - the estimator as the report configured it, where hexfsw's configuration departs
#   from it (docs/estimator.md): Q zero but on the biases (Section III-C1: "all but the
#   last three diagonal entries of Q are left at zero"; hexfsw's velocity process noise
#   off), the z accelerometer unused in the air (Section V: "we have not as yet been
#   able to use the z-axis accelerometer in our IMU-based updates"), and no innovation
#   gate on the camera or the accelerometers (the report fuses every fix, as
#   fig3_no_delay.yaml does). hexfsw's thrust-scale state stays (its process noise, the
#   13th Q entry, kept): without it the report's k_F, which holds at the pack's nominal
#   voltage, leaves a full pack's extra thrust unexplained, and the flight climbed 2 m
#   above its hover point (d estimation error +0.53 m, seeds 1 and 2); its
#   accelerometer-bias states do not (held at 0: the report's alpha_y was predetermined
#   and the flight flew with the bias it had not yet found);
# - the statistics over the whole flight from the takeoff (Fig. 22: "for the whole
#   flight"; Fig. 24: "it took awhile for the estimates to settle"), metrics.start_s 0
#   (the estimation error counts from the takeoff, the tracking error in the hover).
#
# Nothing here is fitted to the report's numbers; docs/paper_results.md
# (`hexsim paper`) sets this flight's statistics beside Tables I and II, and
# table3_offline_10hz (the same record re-run offline with a 10 Hz camera) beside
# Table III. docs/paper_table1.md gives what moves them (table1_sensitivity.sweep.yaml).
name: table1_as_flown
description: Table I as flown, 4.5 min hover, 10 Hz GS with both bugs, tilted board, soft gains, no integrator.
duration_s: 275
seed: 1
initial:
  position_ned_m: [1.5, -0.5, 0.0]
  psi_rad: 0.0
  on_floor: true
rc:
  arm_s: 0.5
  throttle_unit: 220
  extern_switch: true
imu:
  mounting_rpy_rad: [-0.019, 0.02, 0.0]   # Figs 25-26
  acc_bias_frd_m_s2: [0.0, 0.05, 0.0]     # Figs 29, 31-34
ground_station:
  sampling: {rate_hz: 10.0}
  link:
    processing_delay_s: 0.1
    downlink: {mean_s: 0.19, std_s: 0.06}
  noise: {position_std_m: 0.02, heading_std_rad: 0.017}
  faults: {keep_one_in_n: 5, noise_std_as_variance: true}
fsw:
  estimator:                   # as the report's filter (above)
    # hexfsw's accelerometer-bias states held at 0 (P0 1e-12, no process noise): the
    # report's alpha_y was predetermined, as flown
    P0_diag: [0.01, 0.01, 0.01, 0.01, 0.01, 0.01, 0.003, 0.003, 0.01, 0.0001, 0.0001, 0.0001, 0.01, 1e-12, 1e-12]
    Q_diag_psd: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1e-07, 1e-07, 1e-07, 1e-05, 0.0, 0.0]
    R_acc_var_m2_s4: [0.05, 0.05, 1000000.0]   # z: unused
    cam_gate_chi2: 0
    acc_gate_chi2: 0
  control:
    lqr:
      q_pos_per_m2: [1.0, 1.0, 1.5]   # a quarter of the shipped [4, 4, 6]: half the position gain
      use_integrator: false
  failsafe:                    # a 2 Hz camera 0.29 +- 0.06 s late leaves fixes up to ~0.9 s old
    camera_lost_hold_s: 2.0    # in normal operation; one stale or gated fix must not count as lost
    camera_lost_land_s: 4.0
  flight:
    trajectory:
      - {type: takeoff, height_m: 0.28, max_climb_speed_m_s: 0.3}
      - {type: hover, duration_s: 258.0}
      - {type: land, descent_speed_m_s: 0.2, touchdown_speed_m_s: 0.1, sink_m: 0.05}
metrics:
  start_s: 0
