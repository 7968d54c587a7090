# The Monte Carlo check of `dtgcal plan` (issue 6): 2000 joint fits of the seed's plan repeated at
# four base azimuths with the passport held, against the predicted Cramér–Rao sigmas of
#   dtgcal plan data/plans/four-azimuths.yaml --lat 55.75 --height 150 --gyro data/gyros/table2-white.yaml
# (tests/study/plan_test.cc asserts agreement within 10 %; the scatter's own relative standard
# error is 1/sqrt(2 x 2000) = 1.6 %).
format: dtg-study/1
name: plan-crb
seed: 6
trials: 2000
plan: ../plans/four-azimuths.yaml
gyro: ../gyros/table2-white.yaml
latitude_deg: 55.75
height_m: 150
methods: [joint]
