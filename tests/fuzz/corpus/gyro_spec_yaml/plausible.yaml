# A gyro specification with plausible ranges (docs/formats.md), one of them without limits.
format: dtg-gyro-spec/1
parameters:
  Kx: {nominal: 75.0, tolerance: 0.5, plausible: [50, 100]}
  wgx: {plausible: [-.inf, 10]}
  w0x: {nominal: 0.0, tolerance: 2.0}
