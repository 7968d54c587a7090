# The GVK-6 of the seed's Table 2 (one start, means; docs/physics.md section 14), as a simulator input.
# Noise levels are chosen so that an 8-position session in one start scatters like the seed's
# "4 measurements in one start" standard deviations (Table 2, second column): see
# docs/simulator.md for the calculation.
format: dtg-gyro/1
id: GVK6-T2
description: seed Table 2 gyro, 10-bit ADC as in the seed's experiment
Kx: 74.932      # deg/h/mA
Ky: 74.437
Kxy: 1.502
Kyx: -1.436
wgx: 2.050      # deg/h/g
wgy: 2.070
wkvx: 0.279
wkvy: 0.260
wh: 0.0         # deg/h/g^2
w0x: -1.103     # deg/h, mean of the seed's w0x1, w0x2
w0y: -0.874     # deg/h, mean of w0y1, w0y2
turn_on_spread_deg_h: 0.03              # 1-sigma per start (Table 2, 4 starts: 0.016..0.075)
drift_random_walk_deg_h_per_rth: 0.01   # deg/h per root hour
noise_current_sigma_mA: 0.01            # per sample at the plan's rate (100 Hz), per axis
adc_bits: 10
adc_range_mA: 2.0                       # full scale +-2 mA: step 3.9 uA (0.29 deg/h)
lock_repeatability_arcsec: 30           # seed's stand: 30 arcsec or better
