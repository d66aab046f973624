# A tune file naming a key hexfsw does not have (test/sim/app/CMakeLists.txt, cli_tune_bad_key).
name: bad_key
parameters:
  control.lqr.q_position_per_m2: {scale: [0.5, 2]}
evaluation:
  scenarios: [../../../../scenarios/tuning/line_10s.yaml]
  seeds: [1, 2]
validation:
  seeds: [3, 4]
