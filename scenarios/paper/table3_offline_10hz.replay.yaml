# The report's Table III (Section IV): not a second flight but the offline estimator
# re-run on the Table I dataset, "from the same dataset as the online data above, with
# the same parameters (lambda_1 = 0.0001 and k_F = 0.00017) used in both cases. The only
# difference is that the camera updates occur at 10 Hz." So: every seed's record of
# table1_as_flown.yaml, its camera packets made again from the recorded MoCap stream
# through the Ground Station stage at 10 Hz with both bugs gone (every packet kept, the
# noise scaled by its standard deviation: the scenario's 0.02 m, 0.017 rad), the
# scenario's 0.1 s processing and 0.19 +- 0.06 s link delay, spliced into the recorded
# IMU stream and run through the unchanged hexfsw with the flight's configuration
# (`hexsim replay RECORD --out DIR ARGS`, docs/replay.md).
name: table3_offline_10hz
description: Table III, the Table I record re-run offline with a 10 Hz camera and correct noise.
of: table1_as_flown
args: [--camera-rate, "10", --keep-one-in, "1", --noise-std-as-variance, "false", --quiet]
