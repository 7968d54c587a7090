format: dtg-lab/1
name: Lab
address: Street 1
procedure: {id: P-1, title: Calibration of DTGs}
certificates: {prefix: L-, digits: 3}
signatories:
  - {name: A, role: Head}
equipment_policy: {past_due: refuse}
