name: takeoff_heavy_slow_link
description: >
  The hover of hover.yaml on a heavy, weak vehicle (2.12 kg, k_F -3.5 %, pack at 79 %)
  behind a slow Ground Station link (0.132 s processing + 0.217 +- 0.06 s downlink, inside
  estimator.max_delay_s), from seed 479 of the dispersed hover sweep. The filter restarts
  at every IMU step while the vehicle rests, so every fix in flight when the takeoff
  begins was imaged before its last restart; those fixes must be fused (the vehicle was
  on the floor) and keep the camera alive. Dropping them as stale set the motors to idle
  at t=1.53 s ("camera lost for 1.02 s before the liftoff"), so the vehicle never flew.
duration_s: 20
seed: 479
vehicle:
  mass_kg: 2.12
  k_F: 0.000164
battery:
  initial_soc: 0.79
initial:
  position_ned_m: [0.0, 0.0, 0.0]
  on_floor: true
rc:
  arm_s: 0.5
  throttle_unit: 220
ground_station:
  link:
    processing_delay_s: 0.132
    downlink: {mean_s: 0.217, std_s: 0.06}
fsw:
  flight:
    trajectory:
      - {type: takeoff, height_m: 1.0, max_climb_speed_m_s: 0.5}
      - {type: hover, duration_s: 3600.0}
      - {type: land, descent_speed_m_s: 0.3, touchdown_speed_m_s: 0.1, sink_m: 0.05}
metrics:
  start_s: 8
expect:
  modes.hover: {min: 10}
  modes.failsafe: {max: 0}
  tracking.n.mean: {min: -0.08, max: 0.08}
  tracking.e.mean: {min: -0.08, max: 0.08}
  tracking.d.mean: {min: -0.05, max: 0.05}
  tracking.n.std: {max: 0.06}
  tracking.e.std: {max: 0.06}
  tracking.d.std: {max: 0.04}
  tracking.n.samples: {min: 500}
  counts.camera_fused: {min: 130}
