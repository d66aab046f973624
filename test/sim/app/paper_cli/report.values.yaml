# A miniature of scenarios/paper/report.values.yaml for the command-line tests: one
# table and two findings on the one run of this folder (the numbers are Table I's).
tables:
  table1:
    title: Estimation error
    source: Table I
    run: hover_short_paper
    section: estimation
    rows:
      n: {label: n, unit: m, mean: 0.0048, std: 0.0371}
      d: {label: d, unit: m, mean: -0.053, std: 0.12}
findings:
  fused_camera:
    source: Section III-B3
    claim: camera fixes are fused
    measure: camera_fused_rate_hz
    runs: [hover_short_paper]
    min: 1.0
  noise_injected:
    source: Section IV
    claim: the camera noise is the intended one
    measure: camera_noise_position_std
    runs: [hover_short_paper]
    value: 0.02
    unit: m
