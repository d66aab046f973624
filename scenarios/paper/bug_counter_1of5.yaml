# The report's first bug (Sections III and IV): a counter in the Ground Station software
# passed only every fifth pose packet, so the "10 Hz" camera fed the estimator at 2 Hz.
# This is the table3_hover_10hz.yaml flight with that bug reproduced
# (ground_station.faults.keep_one_in_n: 5); it should behave like the 2 Hz hover of
# table1_hover_2hz.yaml.
name: bug_counter_1of5
description: The Table III hover with the c_counter bug, only 1 of 5 camera packets kept.
duration_s: 50
seed: 1
initial:
  position_ned_m: [1.5, -0.5, 0.0]
  psi_rad: 0.0
  on_floor: true
rc:
  arm_s: 0.5
  throttle_unit: 220
  extern_switch: true
ground_station:
  sampling: {rate_hz: 10.0}
  link:
    processing_delay_s: 0.1
    downlink: {mean_s: 0.19, std_s: 0.06}
  noise: {position_std_m: 0.02, heading_std_rad: 0.017}
  faults: {keep_one_in_n: 5}
fsw:
  failsafe:                    # a 2 Hz camera 0.29 +- 0.06 s late leaves fixes up to ~0.9 s old
    camera_lost_hold_s: 2.0    # in normal operation; one stale or gated fix must not count as lost
    camera_lost_land_s: 4.0
  flight:
    trajectory:
      - {type: takeoff, height_m: 0.28, max_climb_speed_m_s: 0.3}
      - {type: hover, duration_s: 40.0}
      - {type: land, descent_speed_m_s: 0.2, touchdown_speed_m_s: 0.1, sink_m: 0.05}
metrics:
  start_s: 8
