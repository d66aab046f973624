# The report's Table III (Section IV): not a second flight but the offline estimator
# re-run on the Table I dataset, "from the same dataset as the online data above, with
# the same parameters (lambda_1 = 0.0001 and k_F = 0.00017) used in both cases. The only
# difference is that the camera updates occur at 10 Hz." So: every seed's record of
# table1_as_flown.yaml, its camera packets synthesized again from the recorded MoCap
# stream through the Ground Station stage at 10 Hz with both bugs gone (every packet
# kept, the noise scaled by its standard deviation: 0.02 m, 0.017 rad), the same 0.1 s
# processing and 0.19 +- 0.06 s link delay, spliced into the recorded IMU stream and
# run through the unchanged hexfsw estimator (`hexsim replay`).
name: table3_offline_10hz
description: Table III, the Table I record re-run offline with a 10 Hz camera and correct noise.
of: table1_as_flown
args: [--camera-rate, "10",
       --set, ground_station.faults.keep_one_in_n=1,
       --set, ground_station.faults.noise_std_as_variance=false]
