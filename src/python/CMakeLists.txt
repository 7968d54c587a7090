# The Python module `dtgcal` (docs/python.md): a package directory dtgcal/ with __init__.py (the
# Python-side API) and the compiled _dtgcal extension (pybind11). Built into
# build/python/dtgcal, so that `PYTHONPATH=build/python` imports the tree's build, and installed
# into DTG_PYTHON_INSTALL_DIR (cmake/DtgPython.cmake). Links the libraries as the CLI does, and
# like the CLI holds no work of its own: each bind_*.cc converts arguments and results.
file(GLOB DTG_PYTHON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
pybind11_add_module(dtgcal_python MODULE NO_EXTRAS ${DTG_PYTHON_SOURCES})
set_target_properties(dtgcal_python PROPERTIES OUTPUT_NAME _dtgcal
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python/dtgcal)
target_include_directories(dtgcal_python PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(dtgcal_python PRIVATE dtg_jobs dtg_report dtg_app dtg_allan dtg_core dtg_sim
  dtg_estimators dtg_study dtg_hw ${DTG_FMT})

file(GLOB DTG_PYTHON_PACKAGE CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/dtgcal/*.py)
foreach(f ${DTG_PYTHON_PACKAGE})
  get_filename_component(_name ${f} NAME)
  configure_file(${f} ${CMAKE_BINARY_DIR}/python/dtgcal/${_name} COPYONLY)
endforeach()

install(TARGETS dtgcal_python LIBRARY DESTINATION ${DTG_PYTHON_INSTALL_DIR}/dtgcal)
install(FILES ${DTG_PYTHON_PACKAGE} DESTINATION ${DTG_PYTHON_INSTALL_DIR}/dtgcal)
