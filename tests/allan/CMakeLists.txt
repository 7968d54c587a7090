# Tests of the noise analysis (dtg_allan): closed forms, Monte Carlo checks of the EDF and of the
# intervals' coverage, the noise identification, the IEEE 952 term reading and the samples file.
dtg_add_test(allan_test
  SOURCES allan_variance_test.cc equivalent_dof_test.cc noise_identification_test.cc
          noise_terms_test.cc coverage_test.cc samples_test.cc request_test.cc
          confidence_interval_test.cc pooled_series_test.cc
  LIBS dtg_allan)

# The independent numpy implementation (scripts/allan_reference.py) against dtgcal's JSON, every
# point to 1e-9. Debian's python3 carries numpy and scipy (scripts/setup.sh); a python3 earlier
# on PATH (pyenv) may not.
find_program(DTG_NUMPY_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT DTG_NUMPY_PYTHON)
  find_program(DTG_NUMPY_PYTHON python3)
endif()
add_test(NAME allan_numpy_reference
         COMMAND ${DTG_NUMPY_PYTHON} ${PROJECT_SOURCE_DIR}/scripts/allan_reference.py check
                 --dtgcal $<TARGET_FILE:dtgcal> --workdir ${CMAKE_CURRENT_BINARY_DIR}/numpy_reference)
