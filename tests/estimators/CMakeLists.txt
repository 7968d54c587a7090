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
dtg_add_test(estimators_noise_terms_test SOURCES noise_terms_test.cc LIBS dtg_estimators dtg_sim)
dtg_add_test(estimators_budget_test SOURCES uncertainty_budget_test.cc LIBS dtg_estimators dtg_sim)
dtg_add_test(estimators_observability_test SOURCES observability/observability_test.cc
             LIBS dtg_estimators)
