# ebcs-render's tests (Python, Debian's python3 with h5py) and the reports in headless
# Chromium (installed by the test if missing, as root; playwright-core from the npm registry
# into <build>/node). Screenshots are kept in <build>/test-artefacts/.
set(render_env EBCS_BIN_DIR=${PROJECT_BINARY_DIR}/bin EBCS_SOURCE_DIR=${PROJECT_SOURCE_DIR}
  PYTHONPATH=${PROJECT_BINARY_DIR}/python)
add_test(NAME render.Render COMMAND ${EBCS_SYSTEM_PYTHON} -m unittest -v test_render
  WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(render.Render PROPERTIES LABELS render ENVIRONMENT "${render_env}" TIMEOUT 600)
add_test(NAME render.Browser COMMAND ${EBCS_SYSTEM_PYTHON} -m unittest -v test_report_browser
  WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(render.Browser PROPERTIES LABELS "render;browser" ENVIRONMENT "${render_env}"
  TIMEOUT 900)
# The sweep's report at 10,000 cells, on a synthetic sweep folder (no executable runs).
add_test(NAME render.SweepReport COMMAND ${EBCS_SYSTEM_PYTHON} -m unittest -v test_sweep_report
  WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(render.SweepReport PROPERTIES LABELS render ENVIRONMENT "${render_env}"
  TIMEOUT 300)
