name: figure8_heavy_weak
description: >
  The regression figure8 flight (figure8.yaml) on a vehicle that differs from hexfsw's
  configuration: mass 15 % above and k_F 15 % below the configuration together (35 %
  less thrust per mass). hexfsw flies it with its shipped configuration: no failsafe, no
  run of gated camera fixes, estimation within 1.5 x the matched vehicle's, a consistent
  filter (NEES).
duration_s: 40
seed: 13
initial:
  position_ned_m: [0.0, 0.0, 0.0]
  on_floor: true
rc:
  arm_s: 0.5
  throttle_unit: 220
fsw:
  flight:
    trajectory:
      - {type: takeoff, height_m: 1.2, max_climb_speed_m_s: 0.6}
      - {type: hover, duration_s: 3.0}
      - {type: figure8, half_length_m: 1.5, speed_m_s: 1.0, laps: 2,
         axis_bearing_rad: 0.0, max_accel_m_s2: 1.5}
      - {type: hover, duration_s: 3600.0}
      - {type: land, descent_speed_m_s: 0.3, touchdown_speed_m_s: 0.1, sink_m: 0.05}
metrics:
  start_s: 8
vehicle: {mass_kg: 2.3, k_F: 0.0001445}
expect:
  tracking.n.mean: {min: -0.15, max: 0.15}
  tracking.e.mean: {min: -0.15, max: 0.15}
  tracking.d.mean: {min: -0.05, max: 0.05}
  tracking.n.std: {max: 0.2}
  tracking.e.std: {max: 0.2}
  tracking.d.std: {max: 0.05}
  tracking.n.samples: {min: 1300}
  estimation.n.std: {max: 0.048}   # 1.5 x the matched vehicle's 0.0322
  estimation.e.std: {max: 0.057}   # 1.5 x the matched vehicle's 0.0382
  estimation.d.std: {max: 0.027}   # 1.5 x the matched vehicle's 0.0178
  modes.failsafe: {max: 0}
  counts.camera_gated_streak: {max: 2}
  nees.position.in_95: {min: 0.8}
  nees.position.mean: {max: 6.0}
  nees.velocity.in_95: {min: 0.7}
