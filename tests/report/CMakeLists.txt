# The certificate library (src/workflows/dtg/report), in process: the rounding of U, the decision rule,
# SHA-256, the history's trend test and the lab file reader, each against hand-derived values.
dtg_add_test(report_test SOURCES expanded_uncertainty_test.cc decision_rule_test.cc sha256_test.cc
  trend_test.cc repeatability_test.cc request_test.cc lab_file_test.cc lab_key_test.cc
  signature_test.cc
  LIBS dtg_report)
