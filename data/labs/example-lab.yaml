# dtg-lab/1: an example lab file (docs/formats.md#lab-file-yaml). Every name, address, number and
# date below is invented for the example; a lab replaces them with its own. Give it as
# `dtgcal certify --lab` or `dtgcal report --lab`: the archive keeps it, and later reports of the
# same archive use it without the option.
format: dtg-lab/1
name: Example Gyro Calibration Laboratory
address: |
  12 Example Street
  101000 Example City
accreditation: none (example lab)
# Where the calibrations are done, when not at the address above.
work_location: Stand room 2, building 3, 12 Example Street, 101000 Example City
# Where the site's latitude, height and gravity come from (the traceability of the Earth rate and
# of g on the certificate).
site_survey: >-
  latitude and height of stand room 2 from the geodetic survey EX-GS-2025-07 (example);
  g from WGS84 normal gravity unless the site file states a gravimetric value
procedure:
  id: EX-CP-DTG-01
  title: Calibration of two-axis dynamically tuned gyroscopes on a two-axis stand
certificates:
  prefix: EX-2026-      # numbers EX-2026-0001, EX-2026-0002, ... kept by the archive
  digits: 4
signatories:
  - name: A. N. Example
    role: Head of laboratory
  - name: B. M. Sample
    role: Quality manager
# The chain that measures the torquer currents, each instrument with its own calibration.
current_chain:
  - instrument: precision shunt 100 ohm, serial EX-R-0042 (example)
    calibration: certificate EX-CAL-2025-118, Example Metrology Institute
    due: 2027-06-30
  - instrument: 6.5-digit digital voltmeter, serial EX-DVM-7 (example)
    calibration: certificate EX-CAL-2025-204, Example Metrology Institute
    due: 2027-11-30
customer:
  name: Example Navigation Systems (default customer)
  address: 1 Sample Avenue, 101001 Example City
# The lab's decision rule for statements of conformity (ILAC-G8:09/2019): guarded acceptance with
# the guard band w = U, non-binary (PASS, CONDITIONAL PASS, CONDITIONAL FAIL, FAIL).
decision_rule:
  rule: guarded-acceptance
  guard_band_U: 1.0
  non_binary: true
