# hexgs configuration template for a real MoCap room; every key is shown with its
# default. Copy it, fill in the axes of your room and rigid body, and check the
# mapping on the ground before the first flight (docs/flying_the_hexakopter.md).
mocap:
  # Which MoCap world axis points north, east and down in the room's NED frame.
  # Example: Motive's default Y-up frame with x toward the room's "north" wall:
  #   {north: +x, east: +z, down: -y}. The three must form a right-handed frame.
  world_axes: {north: +x, east: -y, down: -z}
  # Which axis of the MoCap rigid body points forward, right and down on the vehicle
  # (define the rigid body with the vehicle level and its front toward +x to keep this simple).
  body_axes: {forward: +x, right: -y, down: -z}
  # The room's NED origin, as MoCap coordinates already turned into NED axes [m].
  ned_origin_m: [0.0, 0.0, 0.0]
  # receive: a sample is valid at its arrival minus latency_s (MoCap clock unknown);
  # source: keep the MoCap frame times, offset by the smallest transit seen.
  sample_time: receive
  latency_s: 0.0          # MoCap exposure-to-datagram latency [s] (Cortex/Motive report it)
  # Frame numbers: a frame up to reorder_window_frames behind the newest is late and
  # dropped; one further behind or after more than max_gap_frames missing frames restarts the numbering
  # (the MoCap bridge was restarted). source: a frame whose time puts it more than
  # source_resync_s before its arrival restarts the clock offset.
  reorder_window_frames: 100
  max_gap_frames: 10000
  source_resync_s: 1.0

ground_station:           # the emulator's Ground Station stage; keys as in a scenario
  mode: push              # push (rate_hz) | trigger (answer hexfsw's camera triggers)
  sampling:
    rate_hz: 10.0
    phase_s: 0.0
    velocity_cutoff_hz: 2.0
    trigger_buffer_s: 2.0
    trigger_max_mismatch_s: 0.05
  # Synthetic corruption for experiments only; all off for flying.
  link:
    processing_delay_s: 0.0
    turnaround_s: 0.0
    drop_probability: 0.0
    outage_rate_hz: 0.0
    outage_mean_s: 1.0
    allow_reordering: false
    downlink: {mean_s: 0.0, std_s: 0.0}
    uplink: {mean_s: 0.0, std_s: 0.0}
  noise: {position_std_m: 0.0, heading_std_rad: 0.0, attitude_std_rad: 0.0}
  clock: {offset_s: 0.0, drift_ppm: 0.0}
  faults: {keep_one_in_n: 1, noise_std_as_variance: false}
  seed: 1
