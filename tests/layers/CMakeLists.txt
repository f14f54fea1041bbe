# The include graph against the layer order of common/CMakeLists.txt (check_layers.py).
add_test(NAME layers.Order COMMAND ${EBCS_SYSTEM_PYTHON} -m unittest -v test_layers
  WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(layers.Order PROPERTIES LABELS unit
  ENVIRONMENT "EBCS_SOURCE_DIR=${PROJECT_SOURCE_DIR}" TIMEOUT 60)
