# The report's own numbers and claims ("Indoor Navigation Baseline System Report",
# June 2011, Sections II-C3, III-B3 and IV), each with the table, figure or section it
# is taken from, and the run of this folder that reproduces it. `hexsim paper` flies
# those runs and writes docs/paper_results.md from this file; `hexsim report` adds a
# "Compared with the report" section to the report of such a run. Facts only: how a
# figure of ours is computed is the code's (sim/app/paper.h), what the report says is
# here. (`*.values.yaml` files are not scenarios: `hexsim test` leaves them out.)
#
# tables: per table, the run it is compared with (a scenario of this folder, or a
#   replay spec NAME.replay.yaml), the metrics.json section (estimation: estimate minus
#   truth; tracking: truth minus reference) and per row (keyed by our state name) the
#   report's mean and standard deviation.
# findings: per claim, what is measured (sim/app/paper.h, PaperMeasure), on which runs,
#   the report's number when it gives one, and the range a measured value must fall in
#   for the claim to hold (from the report's words; for a number: within a factor of 2).
#   A ratio's `value` is computed from the report's own tables (named in its claim).
#   position_std_ratio is (std n + std e + std d) of the first run over the second's.

tables:
  table1:
    title: Estimation error, online, as flown (camera at 2 Hz through the 1-in-5 bug, noise bug)
    source: Section IV, Table I; Figs 22-30
    run: table1_as_flown
    section: estimation
    rows:
      n:     {label: n,     unit: m,     mean: 0.0048,  std: 0.0371, source: Fig. 22}
      e:     {label: e,     unit: m,     mean: 0.0553,  std: 0.0703, source: Fig. 23}
      d:     {label: d,     unit: m,     mean: -0.053,  std: 0.12,   source: Fig. 24}
      phi:   {label: phi,   unit: rad,   mean: -0.019,  std: 0.0154, source: Fig. 25}
      theta: {label: theta, unit: rad,   mean: 0.02,    std: 0.0111, source: Fig. 26}
      psi:   {label: psi,   unit: rad,   mean: -0.0003, std: 0.0146, source: Fig. 27}
      u:     {label: u,     unit: m/s,   mean: 0.0102,  std: 0.0789, source: Fig. 28}
      v:     {label: v,     unit: m/s,   mean: 0.1133,  std: 0.1233, source: Fig. 29}
      w:     {label: w,     unit: m/s,   mean: -0.1359, std: 0.2765, source: Fig. 30}
  table2:
    title: Position error from control effort, the same flight
    source: Section IV, Table II
    run: table1_as_flown
    section: tracking
    rows:
      n:   {label: North, unit: m,   mean: 0.2075,  std: 0.2413}
      e:   {label: East,  unit: m,   mean: -0.4482, std: 0.2288}
      d:   {label: Down,  unit: m,   mean: 0.0236,  std: 0.6935}
      psi: {label: psi,   unit: rad, mean: 0.0095,  std: 0.0308}
  table3:
    title: Estimation error, offline on the Table I record, camera synthesized at 10 Hz
    source: Section IV, Table III ("from the same dataset as the online data above ... The only difference is that the camera updates occur at 10 Hz")
    run: table3_offline_10hz
    section: estimation
    rows:
      n:     {label: n,     unit: m,   mean: -0.00002, std: 0.0293}
      e:     {label: e,     unit: m,   mean: 0.0028,   std: 0.0327}
      d:     {label: d,     unit: m,   mean: -0.0012,  std: 0.0171}
      phi:   {label: phi,   unit: rad, mean: -0.03,    std: 0.0388}
      theta: {label: theta, unit: rad, mean: 0.0214,   std: 0.0355}
      psi:   {label: psi,   unit: rad, mean: -0.0001,  std: 0.0068}
      u:     {label: u,     unit: m/s, mean: -0.0007,  std: 0.1819}
      v:     {label: v,     unit: m/s, mean: 0.0093,   std: 0.1952}
      w:     {label: w,     unit: m/s, mean: 0.0085,   std: 0.1159}

findings:
  fig5_worse_than_fig3:
    source: Section II-C3, Figs 3 and 5
    claim: the delayed-update estimator "does produce results that are visibly worse than when there is no delay"
    measure: position_std_ratio
    runs: [fig5_delay_handled, fig3_no_delay]
    min: 1.0
  fig4_fails_where_fig5_works:
    source: Section II-C3, Figs 4 and 5
    claim: with the 0.33 s delay handled "the filter is still able to function, in contrast to the filter where the delay is simply ignored"
    measure: position_std_ratio
    runs: [fig4_delay_unhandled, fig5_delay_handled]
    min: 3.0
  counter_bug_rate:
    source: Section III-B3
    claim: the c_counter kept 1 of 5 pose packets, so the estimator used camera measurements "at a rate of about 2 Hz"
    measure: camera_fused_rate_hz
    runs: [bug_counter_1of5]
    value: 2.0
    unit: Hz
  counter_bug_like_2hz:
    source: Sections III-B3 and IV
    claim: the 10 Hz camera with the c_counter bug is the 2 Hz camera (n, e, d std of the bug over the clean 2 Hz flight's)
    measure: position_std_ratio
    runs: [bug_counter_1of5, table1_hover_2hz]
    min: 0.625
    max: 1.6
  variance_bug_position_noise:
    source: Section IV
    claim: the noise scaled by the variance gave position noise of standard deviation 0.0004 m instead of 0.02 m
    measure: camera_noise_position_std
    runs: [bug_variance_noise]
    value: 0.0004
    unit: m
  variance_bug_heading_noise:
    source: Section IV
    claim: and heading noise of 0.0003 rad instead of 0.017 rad
    measure: camera_noise_psi_std
    runs: [bug_variance_noise]
    value: 0.0003
    unit: rad
  variance_bug_flatters:
    source: Sections IV and V
    claim: the noise bug "undoubtedly made our results better than they might have otherwise been" (n, e, d std with the bug over with correct noise, 10 Hz)
    measure: position_std_ratio
    runs: [bug_variance_noise, table3_hover_10hz]
    max: 1.0
  ten_hz_beats_two_hz:
    source: Section IV, Tables I and III
    claim: with camera updates at 10 Hz "we should have excellent estimation performance" (n, e, d std of the 10 Hz flight over the 2 Hz one)
    measure: position_std_ratio
    runs: [table3_hover_10hz, table1_hover_2hz]
    max: 1.0
  rotor_drag_beats_traditional:
    source: Section II-C2
    claim: the rotor-drag accelerometer model (eq. 21-22) estimates u and v better than the traditional rotated-gravity model (u, v RMS of rotor drag over traditional)
    measure: velocity_uv_rms_ratio
    runs: [rotor_drag_vs_traditional_rotor_drag, rotor_drag_vs_traditional_traditional]
    max: 1.0
  table1_v_worse_than_u:
    source: Section IV, Table I; Figs 28-29 ("Estimates of v struggle")
    claim: v is estimated worse than u (std of v over std of u, as flown; the report's 1.56)
    measure: std_ratio_v_u
    runs: [table1_as_flown]
    value: 1.5627
    min: 1.0
  table1_w_worst_velocity:
    source: Section IV, Table I; Fig. 30
    claim: w has the largest error of the velocities (std of w over the larger of u and v, as flown; the report's 2.24)
    measure: std_ratio_w_uv
    runs: [table1_as_flown]
    value: 2.2425
    min: 1.0
  table3_position_below_table1:
    source: Section IV, Tables I and III
    claim: the 10 Hz offline estimate has a smaller position error than the online 2 Hz one (n, e, d std of Table III over Table I; the report's 0.35)
    measure: position_std_ratio
    runs: [table3_offline_10hz, table1_as_flown]
    value: 0.3478
    max: 1.0
