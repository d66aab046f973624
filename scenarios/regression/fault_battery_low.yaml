name: fault_battery_low
description: >
  The hover of hover.yaml on a 4S 1500 mAh pack that starts at 15 % charge: under the
  hover's 18 A the terminal voltage falls through the FlightCtrl's 13.2 V warning within
  half a minute. Shows hexfsw reading the board's Voltage, holding the hover on a pack
  whose thrust per motor unit sags (the thrust scale follows it), and landing when the
  voltage has stayed below failsafe.low_battery_V for low_battery_s, with a clean
  touchdown; a flight that keeps hovering on an empty pack, or drops, fails.
duration_s: 45
seed: 3
initial:
  position_ned_m: [0.0, 0.0, 0.0]
  on_floor: true
rc:
  arm_s: 0.5
  throttle_unit: 220
battery: {capacity_mAh: 1500, initial_soc: 0.15}
fsw:
  flight:
    trajectory:
      - {type: takeoff, height_m: 1.0, max_climb_speed_m_s: 0.5}
      - {type: hover, duration_s: 3600.0}
      - {type: land, descent_speed_m_s: 0.3, touchdown_speed_m_s: 0.1, sink_m: 0.05}
metrics:
  start_s: 8
expect:
  tracking.n.mean: {min: -0.05, max: 0.05}
  tracking.e.mean: {min: -0.05, max: 0.05}
  tracking.d.mean: {min: -0.05, max: 0.05}
  tracking.n.std: {max: 0.06}
  tracking.e.std: {max: 0.06}
  tracking.d.std: {max: 0.06}
  modes.failsafe: {min: 0.5, max: 10}
  final.on_ground: {min: 1}
  touchdown.climb_after_contact_m: {max: 0.005}
  touchdown.idle_after_contact_s: {max: 0.5}
  touchdown.height_at_idle_m: {max: 0.02}
  counts.camera_gated_streak: {max: 2}
