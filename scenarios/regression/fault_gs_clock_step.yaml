name: fault_gs_clock_step
description: >
  Hover at 1 m; at t = 12 s the Ground Station clock jumps 0.1 s ahead. Camera
  stamps then disagree with the vehicle clock until the time-sync estimate follows
  the step (hexfsw's clock-step test restarts the offset fit); shows the delayed
  fusion tolerates a 0.1 s stamp error meanwhile.
  (fault_gs_clock_step_large.yaml steps 0.25 s.)
duration_s: 30
seed: 20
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
  - {type: gs_clock_step, t_s: 12.0, value_s: 0.1}
metrics:
  start_s: 8
expect:
  tracking.n.mean: {min: -0.08, max: 0.08}
  tracking.e.mean: {min: -0.08, max: 0.08}
  tracking.d.mean: {min: -0.05, max: 0.05}
  tracking.n.std: {max: 0.06}
  tracking.e.std: {max: 0.06}
  tracking.d.std: {max: 0.04}
  estimation.n.std: {max: 0.04}
  estimation.e.std: {max: 0.04}
  estimation.d.std: {max: 0.03}
  tracking.n.samples: {min: 900}
  counts.camera_fused: {min: 200}
  counts.fsw_gs_clock_steps: {min: 1, max: 1}
  counts.fsw_gs_offset_s: {min: 0.06, max: 0.14}
