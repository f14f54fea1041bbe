# The installed package as a downstream project sees it (test_install.sh): cmake --install to a
# temporary prefix, find_package(ebcs) builds examples/, pkg-config compiles a tiny program.
add_test(NAME install.downstream
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_install.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} 5000)
set_tests_properties(install.downstream PROPERTIES LABELS integration TIMEOUT 600)
