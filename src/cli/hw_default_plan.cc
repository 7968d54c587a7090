// The shipped eight-position plan (data/plans/eight-position.yaml), embedded so that
// `dtgcal certify --backend sim` works from any directory; the file in the source tree is
// preferred when it can be found next to the executable.
namespace dtg::cli {

extern const char* const kEmbeddedEightPositionPlan;
const char* const kEmbeddedEightPositionPlan = R"yaml(# embedded copy of data/plans/eight-position.yaml
format: dtg-test-plan/1
name: eight-position
description: seed plan, positions 1A..1D and 2A..2D, one base azimuth
sample_rate_hz: 100
dwell_s: 60
settle_s: 30
base_azimuths_deg: [0]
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
)yaml";

}  // namespace dtg::cli
