# The Python package's tests (pytest, Debian's python3-pytest), on the package built into
# <build>/python. Each file is its own CTest test, so they run in parallel and report apart.
set(python_env PYTHONPATH=${PROJECT_BINARY_DIR}/python EBCS_BIN_DIR=${PROJECT_BINARY_DIR}/bin
  EBCS_BUILD_DIR=${PROJECT_BINARY_DIR} EBCS_SOURCE_DIR=${PROJECT_SOURCE_DIR}
  EBCS_ARTEFACTS=${PROJECT_BINARY_DIR}/test-artefacts)
file(GLOB python_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.py)
foreach(t ${python_tests})
  get_filename_component(name ${t} NAME_WE)
  string(REGEX REPLACE "^test_" "" short ${name})
  add_test(NAME python.${short}
    COMMAND ${EBCS_SYSTEM_PYTHON} -m pytest -q -p no:cacheprovider ${t}
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(python.${short} PROPERTIES LABELS python ENVIRONMENT "${python_env}"
    TIMEOUT 600)
endforeach()
