# A plan with 45-degree frame positions (theta 0, 45, 90 deg, platform 0/90/180/270 deg) at four
# base azimuths: the three values of nz separate wh from wgx, wgy. The starts of
# tests/support/tilted_plan.h (the kinematic passport's tests), which runs them at 0 and 180 deg
# only; there a passport estimated from the plan's own data leaves one direction (Kxy, Kyx with
# a common gamma) undetermined, here none (docs/plans.md, "Free vs kinematic passport").
format: dtg-test-plan/1
name: tilted-45
sample_rate_hz: 100
dwell_s: 60
settle_s: 30
base_azimuths_deg: [0, 90, 180, 270]
starts:
  - id: t0
    positions:
      - {label: 0A, theta_deg: 0, phi_deg: 0}
      - {label: 0B, theta_deg: 0, phi_deg: 90}
      - {label: 0C, theta_deg: 0, phi_deg: 180}
      - {label: 0D, theta_deg: 0, phi_deg: 270}
  - id: t45
    positions:
      - {label: TA, theta_deg: 45, phi_deg: 0}
      - {label: TB, theta_deg: 45, phi_deg: 90}
      - {label: TC, theta_deg: 45, phi_deg: 180}
      - {label: TD, theta_deg: 45, phi_deg: 270}
  - id: t90
    positions:
      - {label: NA, theta_deg: 90, phi_deg: 0}
      - {label: NB, theta_deg: 90, phi_deg: 90}
      - {label: NC, theta_deg: 90, phi_deg: 180}
      - {label: ND, theta_deg: 90, phi_deg: 270}
