# The seed's 8-position plan (docs/physics.md section 8): frame angle theta = 0 (spin axis up) and
# theta = 90 deg (spin axis horizontal), platform angle phi = 0, 90, 180, 270 deg in each.
# The gyro is switched off to turn the frame (xi), so each theta group is its own start.
format: dtg-test-plan/1
name: eight-position
description: seed plan, positions 1A..1D and 2A..2D, one base azimuth
sample_rate_hz: 100     # torquer-current samples per second
dwell_s: 60             # sampling time per position, s
settle_s: 30            # wait after closing the loop, before sampling, s
base_azimuths_deg: [0]  # turn of the stand's base about the vertical, deg
repeats: 1
starts:
  - id: s1
    positions:
      - {label: 1A, theta_deg: 0, phi_deg: 0}
      - {label: 1B, theta_deg: 0, phi_deg: 90}
      - {label: 1C, theta_deg: 0, phi_deg: 180}
      - {label: 1D, theta_deg: 0, phi_deg: 270}
  - id: s2
    positions:
      - {label: 2A, theta_deg: 90, phi_deg: 0}
      - {label: 2B, theta_deg: 90, phi_deg: 90}
      - {label: 2C, theta_deg: 90, phi_deg: 180}
      - {label: 2D, theta_deg: 90, phi_deg: 270}
