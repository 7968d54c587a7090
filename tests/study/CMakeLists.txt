dtg_add_test(study_test SOURCES study_test.cc LIBS dtg_study)
dtg_add_test(study_plan_test SOURCES plan_test.cc LIBS dtg_study)
