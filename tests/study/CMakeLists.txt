dtg_add_test(study_test SOURCES study_test.cc LIBS dtg_study)
