# The jobs (src/workflows/dtg/jobs), in process: certify then its certificate on the sim backend,
# and the job request's checks, before any session is run.
dtg_add_test(jobs_test SOURCES certify_job_test.cc LIBS dtg_jobs)
