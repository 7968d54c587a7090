# Study 1 (issue 6): error of K and Wn against unmodelled stand misalignment 0..10 deg, for the
# analytic solution that assumes an ideal stand, the analytic solution given the passport, and
# the joint fit given the passport. Every angle of every position uniform in [-m, m].
format: dtg-study/1
name: misalignment
description: error of K and Wn vs unmodelled misalignment
seed: 1
trials: 200
plan: ../plans/eight-position.yaml
gyro: ../gyros/table2.yaml
latitude_deg: 55.75
height_m: 150
methods: [analytic-ideal, analytic-passport, joint]
misalignment_pattern: random
vary:
  misalignment_deg: [0, 0.5, 1, 2, 4, 6, 8, 10]
plot: {x: misalignment_deg, parameters: [Kx, Kxy, wgx, wkvx], metric: rms}
