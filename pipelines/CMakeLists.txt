# The driver and small tools that are not stages. The libraries are exported as
# ebcs::pipeline_<tool> (the synthesis driver: ebcs::pipeline_synthesize).
# ebcs-verify's sampling-based planners (Debian's libompl-dev). Only libompl itself is linked:
# Debian's omplConfig.cmake also lists Boost .so files that libompl-dev does not install.
find_package(ompl REQUIRED)
find_library(EBCS_OMPL_LIBRARY NAMES ompl PATHS ${OMPL_LIBRARY_DIRS} REQUIRED)
foreach(tool synthesize gripper verify)
  set(dir ${CMAKE_CURRENT_SOURCE_DIR}/${tool})
  file(GLOB lib_sources CONFIGURE_DEPENDS ${dir}/*.cpp)
  list(FILTER lib_sources EXCLUDE REGEX ".*/main\\.cpp$")
  if(lib_sources)
    add_library(ebcs_pipeline_${tool} STATIC ${lib_sources})
    target_link_libraries(ebcs_pipeline_${tool} PUBLIC ebcs_common PRIVATE TBB::tbb)
    foreach(stage sample triangulate filtration persistence)
      if(TARGET ebcs_stage_${stage})
        target_link_libraries(ebcs_pipeline_${tool} PUBLIC ebcs_stage_${stage})
      endif()
    endforeach()
    set_target_properties(ebcs_pipeline_${tool} PROPERTIES EXPORT_NAME pipeline_${tool}
      POSITION_INDEPENDENT_CODE ON)
    add_library(ebcs::pipeline_${tool} ALIAS ebcs_pipeline_${tool})
    set_property(GLOBAL APPEND PROPERTY EBCS_EXPORTED_TARGETS ebcs_pipeline_${tool})
  endif()
  if(tool STREQUAL "verify")
    target_include_directories(ebcs_pipeline_verify SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
    target_link_libraries(ebcs_pipeline_verify PRIVATE ${EBCS_OMPL_LIBRARY})
  endif()
  if(NOT EBCS_UNIT_TESTS_ONLY AND EXISTS ${dir}/main.cpp)
    add_executable(ebcs-${tool} ${dir}/main.cpp)
    if(TARGET ebcs_pipeline_${tool})
      target_link_libraries(ebcs-${tool} PRIVATE ebcs_pipeline_${tool} ebcs_cli)
    else()
      target_link_libraries(ebcs-${tool} PRIVATE ebcs_common ebcs_cli)
    endif()
    set_target_properties(ebcs-${tool} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
    set_property(GLOBAL APPEND PROPERTY EBCS_INSTALLED_PROGRAMS ebcs-${tool})
  endif()
endforeach()
# ebcs-synthesize --verify runs ebcs-verify's library after synthesis (the driver's library
# itself stays free of OMPL).
if(TARGET ebcs-synthesize)
  target_link_libraries(ebcs-synthesize PRIVATE ebcs_pipeline_verify)
endif()

# ebcs-sweep: the sweep workflow's command (Python, on Debian's python3 and snakemake), put
# beside the other executables. The build-tree copy knows the source folder of the workflow;
# an installed copy finds it in <prefix>/share/ebcs/sweep.
if(NOT EBCS_UNIT_TESTS_ONLY)
  set(EBCS_SWEEP_DIR ${CMAKE_CURRENT_SOURCE_DIR}/sweep)
  configure_file(${EBCS_SWEEP_DIR}/ebcs-sweep.in ${PROJECT_BINARY_DIR}/bin/ebcs-sweep @ONLY
    FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE
                     WORLD_READ WORLD_EXECUTE)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${EBCS_SWEEP_DIR}/ebcs-sweep.in)
  install(PROGRAMS ${PROJECT_BINARY_DIR}/bin/ebcs-sweep DESTINATION ${CMAKE_INSTALL_BINDIR})
  install(DIRECTORY ${EBCS_SWEEP_DIR}/ DESTINATION ${CMAKE_INSTALL_DATADIR}/ebcs/sweep
    PATTERN "ebcs-sweep.in" EXCLUDE PATTERN "__pycache__" EXCLUDE
    PATTERN "*.sh" PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE
                               WORLD_READ WORLD_EXECUTE
    PATTERN "*.py" PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE
                               WORLD_READ WORLD_EXECUTE)
endif()

# ebcs-render: pictures and HTML reports (Python, on Debian's python3 with h5py and numpy),
# found like ebcs-sweep: the build-tree copy knows the source folder, an installed copy looks
# in <prefix>/share/ebcs/render.
if(NOT EBCS_UNIT_TESTS_ONLY)
  set(EBCS_RENDER_DIR ${CMAKE_CURRENT_SOURCE_DIR}/render)
  configure_file(${EBCS_RENDER_DIR}/ebcs-render.in ${PROJECT_BINARY_DIR}/bin/ebcs-render @ONLY
    FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE
                     WORLD_READ WORLD_EXECUTE)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${EBCS_RENDER_DIR}/ebcs-render.in)
  install(PROGRAMS ${PROJECT_BINARY_DIR}/bin/ebcs-render DESTINATION ${CMAKE_INSTALL_BINDIR})
  install(DIRECTORY ${EBCS_RENDER_DIR}/ DESTINATION ${CMAKE_INSTALL_DATADIR}/ebcs/render
    PATTERN "ebcs-render.in" EXCLUDE PATTERN "__pycache__" EXCLUDE)
endif()
