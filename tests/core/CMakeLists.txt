dtg_add_test(core_model_test SOURCES model_test.cc)
dtg_add_test(core_io_test SOURCES io_test.cc input_file_test.cc measurement_merge_test.cc
             calibration_json_test.cc measurement_visit_test.cc)
# Labels and packed optionals: the compact rows of a large file (issue 29, item 10).
dtg_add_test(core_compact_values_test SOURCES label_test.cc packed_optional_test.cc)
dtg_add_test(core_parameters_test SOURCES parameters_test.cc ieee813_names_test.cc)
dtg_add_test(core_current_model_test SOURCES current_model_test.cc)
dtg_add_test(core_kinematic_stand_test SOURCES kinematic_stand_test.cc)
# What a file is, by its content, for the readers that refuse another kind (issue 27, item 5).
dtg_add_test(core_file_kind_test SOURCES file_kind_test.cc)
# Outputs as one set, the temporary files' sweep and signal clean-up (issue 29, item 9).
dtg_add_test(core_output_set_test SOURCES output_set_test.cc)
dtg_add_test(core_compensator_test SOURCES compensator_test.cc)
