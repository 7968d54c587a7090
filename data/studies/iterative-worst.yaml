# Study 2b (issue 6): as iterative-convergence.yaml with the worst +-m sign pattern.
# the seed's claim that it works up to 15 deg. Random misalignment: every angle uniform in
# [-m, m]; the spectral-radius criterion rho(T) < 1 of docs/physics.md section 10 is plotted beside the
# observed convergence. iterative-worst.yaml is the same with the worst sign pattern.
format: dtg-study/1
name: iterative-convergence-worst
seed: 3
trials: 300
plan: ../plans/eight-position.yaml
gyro: ../gyros/table2.yaml
latitude_deg: 55.75
height_m: 150
methods: [iterative]
misalignment_pattern: worst
vary:
  misalignment_deg: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 12, 15]
plot:
  x: misalignment_deg
  metrics: [convergence_rate, predicted_convergence_rate, mean_iterations, mean_spectral_radius]
