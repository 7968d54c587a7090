# The seed's plan repeated at four base azimuths (0/90/180/270 deg): with a level prior this
# makes the stand passport observable (docs/physics.md sections 8 and 12).
format: dtg-test-plan/1
name: four-azimuths
sample_rate_hz: 100
dwell_s: 60
settle_s: 30
base_azimuths_deg: [0, 90, 180, 270]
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
