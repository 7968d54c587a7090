format: dtg-lab/1
name: Lab
address: Street 1
procedure: {id: P-1, title: Calibration of DTGs}
certificates: {prefix: L-, digits: 3}
signatories:
  - {name: A, role: Head}
current_chain:
  - {instrument: shunt, calibration: cert 1, due: 2027-01-31}
