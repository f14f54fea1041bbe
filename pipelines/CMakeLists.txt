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

# ebcs-sweep (the sweep workflow's command, on Debian's python3 and snakemake) and
# ebcs-render (pictures and HTML reports, on Debian's python3 with h5py and numpy) are Python
# front ends put beside the other executables. The build-tree copy knows its source folder;
# an installed copy finds its package in <prefix>/share/ebcs/<folder>.
function(ebcs_python_tool name folder)
  set(dir ${CMAKE_CURRENT_SOURCE_DIR}/${folder})
  string(TOUPPER ${folder} upper)
  set(EBCS_${upper}_DIR ${dir})
  configure_file(${dir}/${name}.in ${PROJECT_BINARY_DIR}/bin/${name} @ONLY
    FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE
                     WORLD_READ WORLD_EXECUTE)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${dir}/${name}.in)
  install(PROGRAMS ${PROJECT_BINARY_DIR}/bin/${name} DESTINATION ${CMAKE_INSTALL_BINDIR})
  install(DIRECTORY ${dir}/ DESTINATION ${CMAKE_INSTALL_DATADIR}/ebcs/${folder}
    PATTERN "${name}.in" EXCLUDE PATTERN "__pycache__" EXCLUDE
    PATTERN "*.py" PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE
                               WORLD_READ WORLD_EXECUTE)
endfunction()
# The Python package (pybind11; not in the sanitizer build, whose libraries need ASan's
# runtime loaded before the interpreter).
if(NOT EBCS_UNIT_TESTS_ONLY)
  add_subdirectory(python)
endif()
if(NOT EBCS_UNIT_TESTS_ONLY)
  ebcs_python_tool(ebcs-sweep sweep)
  ebcs_python_tool(ebcs-render render)
endif()
