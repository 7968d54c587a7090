# The application library (src/workflows/dtg/app), in process: backend specs, session runs and certify on
# the sim backend, resume, the shipped-data lookup, the gyro specification and the plausibility
# check against it.
dtg_add_test(app_test SOURCES backend_test.cc certify_test.cc session_run_test.cc shipped_data_test.cc
  kinematic_passport_test.cc stand_time_test.cc gyro_spec_test.cc plausibility_test.cc
  LIBS dtg_app)
# The workflow requests' Validate and entries (export, sessions, emulator, backend, allan, the
# plan workflows' file inputs).
dtg_add_test(app_requests_test SOURCES requests_test.cc plan_requests_test.cc LIBS dtg_app)
# The plan report's unobservable parameters are its null directions' (issue 25).
dtg_add_test(app_plan_unobservable_test SOURCES plan_unobservable_test.cc LIBS dtg_app)
