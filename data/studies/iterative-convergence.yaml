# Study 2 (issue 6): where the iterative (successive approximations) method converges, against
# the seed's claim that it works up to 15 deg. Random misalignment: every angle uniform in
# [-m, m]; the spectral-radius criterion rho(T) < 1 of docs/physics.md section 10 is plotted beside the
# observed convergence. iterative-worst.yaml is the same with the worst sign pattern.
format: dtg-study/1
name: iterative-convergence-random
seed: 2
trials: 300
plan: ../plans/eight-position.yaml
gyro: ../gyros/table2.yaml
latitude_deg: 55.75
height_m: 150
methods: [iterative]
misalignment_pattern: random
vary:
  misalignment_deg: [0, 2, 4, 6, 8, 10, 12, 15, 20, 25, 30]
plot:
  x: misalignment_deg
  metrics: [convergence_rate, predicted_convergence_rate, mean_iterations, mean_spectral_radius]
