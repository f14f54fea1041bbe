# tests/unit/<layer>/test_*.cpp: fast library tests, grouped by the layer of common/ they test
# (labelled unit and unit.<layer>: ctest -L unit.geometry), also built and run under ASan+UBSan.
# tests/integration/test_*.cpp: tests that run the executables or larger pipelines (Release).
# Each file is its own GoogleTest executable, so a change rebuilds one test.
find_package(GTest REQUIRED)
include(GoogleTest)

# What a test or bench uses beyond the library's interface: the third-party headers some tests
# include directly, and the CLI helpers (ebcs_cli, CLI11; tests are executables, and reading
# each source to link it only where included would reconfigure on every test edit).
function(ebcs_test_link_extras name src)
  target_link_libraries(${name} PRIVATE ebcs_cli CGAL::CGAL TBB::tbb ${HDF5_C_LIBRARIES})
  target_include_directories(${name} SYSTEM PRIVATE ${HDF5_C_INCLUDE_DIRS} ${PHAT_INCLUDE_DIR})
endfunction()

function(ebcs_add_tests kind)
  file(GLOB_RECURSE test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${kind}/test_*.cpp)
  foreach(src ${test_sources})
    get_filename_component(name ${src} NAME_WE)
    file(RELATIVE_PATH rel ${CMAKE_CURRENT_SOURCE_DIR}/${kind} ${src})
    get_filename_component(group ${rel} DIRECTORY)
    add_executable(${name} ${src} ${CMAKE_CURRENT_SOURCE_DIR}/support/test_support.cpp)
    target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    target_link_libraries(${name} PRIVATE ebcs_common GTest::gtest GTest::gtest_main)
    ebcs_test_link_extras(${name} ${src})
    foreach(lib ebcs_stage_sample ebcs_stage_triangulate ebcs_stage_filtration
                ebcs_stage_persistence ebcs_pipeline_synthesize ebcs_pipeline_gripper)
      if(TARGET ${lib})
        target_link_libraries(${name} PRIVATE ${lib})
      endif()
    endforeach()
    target_compile_definitions(${name} PRIVATE
      EBCS_BIN_DIR="${PROJECT_BINARY_DIR}/bin"
      EBCS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    set(props LABELS ${kind})
    if(name STREQUAL "test_scale_invariance")
      list(APPEND props TIMEOUT 300)  # its runs once hung; each also has its own timeout
    endif()
    gtest_discover_tests(${name} PROPERTIES ${props} DISCOVERY_TIMEOUT 60)
    if(group)
      # The layer's label beside the kind's (a list does not pass through PROPERTIES above):
      # set on the discovered tests after gtest's include file has added them.
      set(labels_file ${CMAKE_CURRENT_BINARY_DIR}/${name}_labels.cmake)
      file(WRITE ${labels_file}
        "if(${name}_TESTS)\n  set_tests_properties(\${${name}_TESTS} PROPERTIES LABELS \"${kind};${kind}.${group}\")\nendif()\n")
      set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${labels_file})
    endif()
  endforeach()
endfunction()

ebcs_add_tests(unit)
add_subdirectory(layers)
if(NOT EBCS_UNIT_TESTS_ONLY)
  ebcs_add_tests(integration)
  add_subdirectory(install)
  add_subdirectory(sweep)
  add_subdirectory(render)
  add_subdirectory(python)
endif()

# Benchmarks (not tests): plain executables that print measured figures and ratios. Build
# with `cmake --build build/release --target bench` and run the scripts in scripts/.
if(NOT EBCS_UNIT_TESTS_ONLY)
  add_custom_target(bench)
  file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench/bench_*.cpp)
  foreach(src ${bench_sources})
    get_filename_component(name ${src} NAME_WE)
    add_executable(${name} EXCLUDE_FROM_ALL ${src} ${CMAKE_CURRENT_SOURCE_DIR}/support/test_support.cpp)
    target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    target_link_libraries(${name} PRIVATE ebcs_common)
    ebcs_test_link_extras(${name} ${src})
    foreach(lib ebcs_stage_sample ebcs_stage_triangulate ebcs_stage_filtration
                ebcs_stage_persistence ebcs_pipeline_synthesize)
      if(TARGET ${lib})
        target_link_libraries(${name} PRIVATE ${lib})
      endif()
    endforeach()
    target_compile_definitions(${name} PRIVATE
      EBCS_BIN_DIR="${PROJECT_BINARY_DIR}/bin"
      EBCS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
    add_dependencies(bench ${name})
  endforeach()
endif()
