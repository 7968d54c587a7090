# dtg_estimators: the seed's solutions, the joint fit, observability.
dtg_add_test(estimators_seed_test SOURCES seed/seed_solvers_test.cc LIBS dtg_estimators dtg_study)
dtg_add_test(estimators_joint_test
             SOURCES joint/residual_test.cc joint/analytic_agreement_test.cc
                     joint/consistency_test.cc joint/passport_test.cc joint/multigyro_test.cc
                     joint/walk_gls_test.cc joint/determinism_test.cc joint/column_layout_test.cc
             LIBS dtg_estimators)
dtg_add_test(estimators_calibrate_test SOURCES calibrate_test.cc stand_uncertainty_test.cc
                                                kinematic_fit_test.cc
             LIBS dtg_estimators)
dtg_add_test(estimators_consistency_test SOURCES consistency/gate_test.cc
             consistency/many_gyros_test.cc LIBS dtg_estimators)
# The geometry diagnosis on rows built with each fault (base, frame, swapped positions).
dtg_add_test(estimators_geometry_diagnosis_test SOURCES consistency/geometry_diagnosis_test.cc
             LIBS dtg_estimators)
dtg_add_test(estimators_noise_terms_test SOURCES noise_terms_test.cc LIBS dtg_estimators dtg_sim)
dtg_add_test(estimators_budget_test SOURCES uncertainty_budget_test.cc LIBS dtg_estimators dtg_sim)
dtg_add_test(estimators_observability_test SOURCES observability/observability_test.cc
             LIBS dtg_estimators)
# Unit tests of the numerical rooms, one per room, each through the room's header alone.
dtg_add_test(estimators_gate_unit_test SOURCES consistency/gate_unit_test.cc
             LIBS dtg_estimators Boost::headers)
dtg_add_test(estimators_statistics_unit_test SOURCES consistency/statistics_unit_test.cc
             LIBS dtg_estimators)
dtg_add_test(estimators_prior_conflict_test SOURCES consistency/prior_conflict_test.cc
             LIBS dtg_estimators)
dtg_add_test(estimators_drift_walk_estimate_test SOURCES consistency/drift_walk_estimate_test.cc
             LIBS dtg_estimators dtg_sim)
dtg_add_test(estimators_residual_analysis_unit_test
             SOURCES consistency/residual_analysis_unit_test.cc LIBS dtg_estimators)
dtg_add_test(estimators_rate_space_fit_unit_test SOURCES joint/rate_space_fit_unit_test.cc
             LIBS dtg_estimators)
dtg_add_test(estimators_gyro_block_residual_unit_test
             SOURCES joint/gyro_block_residual_unit_test.cc LIBS dtg_estimators)
dtg_add_test(estimators_problem_jacobian_unit_test SOURCES joint/problem_jacobian_unit_test.cc
             LIBS dtg_estimators)
dtg_add_test(estimators_joint_linear_map_unit_test SOURCES joint_linear_map_unit_test.cc
             LIBS dtg_estimators)
dtg_add_test(estimators_gauge_variance_unit_test SOURCES joint/gauge_variance_unit_test.cc
             LIBS dtg_estimators)
