# The Table 2 gyro with only independent noise per position mean: white current noise (dithering
# a 14-bit ADC), lock repeatability and turn-on spread, no random walk inside a start. Used where
# the predicted Cramér–Rao sigmas of `dtgcal plan` are checked against Monte Carlo scatter
# (data/studies/plan-crb.yaml): with a random walk the rows of one start are correlated, which
# the per-row sigmas of the measurements file cannot express.
format: dtg-gyro/1
id: GVK6-T2-white
description: seed Table 2 gyro, white noise and lock repeatability only
Kx: 74.932      # deg/h/mA
Ky: 74.437
Kxy: 1.502
Kyx: -1.436
wgx: 2.050      # deg/h/g
wgy: 2.070
wkvx: 0.279
wkvy: 0.260
wh: 0.0         # deg/h/g^2
w0x: -1.103     # deg/h
w0y: -0.874
turn_on_spread_deg_h: 0.03
drift_random_walk_deg_h_per_rth: 0.0
noise_current_sigma_mA: 0.01            # per sample at 100 Hz, per axis
adc_bits: 14
adc_range_mA: 2.0
lock_repeatability_arcsec: 30
