# Study 3 (issue 6): what a 10-bit ADC costs against a 14-bit one, across current noise levels:
# scatter of every parameter (the seed's 8-position plan, Table 2 gyro, aligned stand),
# set against the seed's Table 2 one-start standard deviations.
# The seed used 10 bits over +-2 mA (step 3.9 uA, 0.29 deg/h) and recommends 14 bits.
format: dtg-study/1
name: adc-noise
seed: 4
trials: 400
plan: ../plans/eight-position.yaml
gyro: ../gyros/table2.yaml
latitude_deg: 55.75
height_m: 150
methods: [analytic-passport]
vary:
  adc_bits: [10, 14]
  noise_current_sigma_mA: [0.001, 0.002, 0.005, 0.01, 0.02, 0.05]
plot:
  x: noise_current_sigma_mA
  log_x: true
  parameters: [Kx, Ky, Kxy, Kyx, wgx, wgy, wkvx, wkvy]
  metrics: [scatter]
  reference:
    title: seed Table 2, one start (std)
    values: {Kx: 0.1183, Ky: 0.0499, Kxy: 0.0488, Kyx: 0.0982, wgx: 0.0063, wgy: 0.0085,
             wkvx: 0.0057, wkvy: 0.0030}
