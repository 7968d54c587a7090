# Study 4 (issue 6): the seed's Table 5 experiment. The same gyro certified on an aligned base
# and on a base turned 10.75 deg about the vertical, the latter corrected with the known turn
# (equivalent to the seed's Table 3 passport, tests/core/model_test.cc), noise set as in
# data/gyros/table2.yaml to reproduce the Table 2 scatter. The seed found the two within 0.18 %
# on scale factors and 0.06 deg/h on drifts (Table 5); docs/studies.md sets the simulated
# distribution of those differences against it.
format: dtg-study/1
name: table5-turned-base
seed: 5
trials: 2000
plan: ../plans/eight-position.yaml
gyro: ../gyros/table2.yaml
latitude_deg: 55.75
height_m: 150
methods: [analytic-passport, analytic-ideal]
vary:
  base_azimuth_deg: [0, 10.75]
plot:
  x: base_azimuth_deg
  parameters: [Kx, Ky, Kxy, Kyx, wgx, wgy, wkvx, wkvy]
  metrics: [rms]
