# A specification of the GVK-6 (the seed's gyro): acceptance limits for the certificate's
# decision and plausible ranges (sign and magnitude) outside which solve and certify refuse a
# result as a mistake of the set-up (docs/formats.md, gyro specification YAML).
# Where the numbers come from: the design scale factor 75 deg/h/mA (data/gvk6_constants.md) and
# the seed's Table 2 gyro (data/gyros/table2.yaml: Kx 74.932, Ky 74.437, Kxy 1.502, Kyx -1.436,
# wg ~2.06, wkv ~0.27 deg/h/g, w0 ~-1 deg/h). Plausible: K between 2/3 and 4/3 of the design
# value and positive (a reversed axis gives -75); cross-couplings up to 10 deg/h/mA (a 7.6 deg
# misalignment); drifts up to 10 deg/h/g or deg/h, a few times what a working DTG of this size
# shows (a swap of the spin-up pair on the seed's plan gives wgx = 2 w_b - wgx, 22.8 at Moscow).
format: dtg-gyro-spec/1
name: GVK-6 acceptance
parameters:
  Kx: {nominal: 75.0, tolerance: 1.0, plausible: [50, 100]}     # deg/h/mA
  Ky: {nominal: 75.0, tolerance: 1.0, plausible: [50, 100]}     # deg/h/mA
  Kxy: {nominal: 0.0, tolerance: 3.0, plausible: [-10, 10]}     # deg/h/mA
  Kyx: {nominal: 0.0, tolerance: 3.0, plausible: [-10, 10]}     # deg/h/mA
  wgx: {nominal: 0.0, tolerance: 3.0, plausible: [-10, 10]}     # deg/h/g
  wgy: {nominal: 0.0, tolerance: 3.0, plausible: [-10, 10]}     # deg/h/g
  wkvx: {nominal: 0.0, tolerance: 1.0, plausible: [-5, 5]}      # deg/h/g
  wkvy: {nominal: 0.0, tolerance: 1.0, plausible: [-5, 5]}      # deg/h/g
  w0x: {nominal: 0.0, tolerance: 2.0, plausible: [-10, 10]}     # deg/h, every start
  w0y: {nominal: 0.0, tolerance: 2.0, plausible: [-10, 10]}     # deg/h, every start
