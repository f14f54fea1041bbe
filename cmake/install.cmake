# `cmake --install <build> --prefix P` (docs/install.md): executables in P/bin, static
# libraries in P/lib, headers in P/include/ebcs/{common,stages,pipelines}/..., configs, data
# and the example program in P/share/ebcs, docs in P/share/doc/ebcs, and find_package(ebcs)
# (P/lib/cmake/ebcs) and pkg-config (P/lib/pkgconfig/ebcs.pc) files. The sweep workflow's
# files are installed by pipelines/CMakeLists.txt.
include(CMakePackageConfigHelpers)

set(EBCS_INSTALL_INCLUDEDIR ${CMAKE_INSTALL_INCLUDEDIR}/ebcs)
set(EBCS_INSTALL_DATADIR ${CMAKE_INSTALL_DATADIR}/ebcs)
set(EBCS_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/ebcs)

get_property(ebcs_programs GLOBAL PROPERTY EBCS_INSTALLED_PROGRAMS)
if(ebcs_programs)
  install(TARGETS ${ebcs_programs} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()

get_property(ebcs_libraries GLOBAL PROPERTY EBCS_EXPORTED_TARGETS)
install(TARGETS ${ebcs_libraries} EXPORT ebcsTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${EBCS_INSTALL_INCLUDEDIR})
install(EXPORT ebcsTargets NAMESPACE ebcs:: DESTINATION ${EBCS_INSTALL_CMAKEDIR})

# Headers keep their source paths. Only the libraries' headers: not the CLI helpers (CLI11;
# cli.h and the executables' shared option definitions, sampling_options.h), the Python
# extension's internals (pipelines/python) or the sweep workflow.
foreach(dir common stages pipelines)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/${dir}/ DESTINATION ${EBCS_INSTALL_INCLUDEDIR}/${dir}
    FILES_MATCHING PATTERN "*.h"
    PATTERN "cli*.h" EXCLUDE PATTERN "sampling_options.h" EXCLUDE PATTERN "sweep" EXCLUDE
    PATTERN "python" EXCLUDE PATTERN "render" EXCLUDE)
endforeach()

install(DIRECTORY ${PROJECT_SOURCE_DIR}/configs/ DESTINATION ${EBCS_INSTALL_DATADIR}/configs)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/data/ DESTINATION ${EBCS_INSTALL_DATADIR}/data)
# The configs name ../examples; the C++ example builds against the installed package.
install(DIRECTORY ${PROJECT_SOURCE_DIR}/examples/ DESTINATION ${EBCS_INSTALL_DATADIR}/examples)
install(FILES ${PROJECT_SOURCE_DIR}/README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR})

configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/ebcsConfig.cmake.in
  ${PROJECT_BINARY_DIR}/ebcsConfig.cmake
  INSTALL_DESTINATION ${EBCS_INSTALL_CMAKEDIR}
  PATH_VARS EBCS_INSTALL_INCLUDEDIR EBCS_INSTALL_DATADIR)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/ebcsConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/ebcsConfig.cmake ${PROJECT_BINARY_DIR}/ebcsConfigVersion.cmake
  DESTINATION ${EBCS_INSTALL_CMAKEDIR})

# pkg-config: relocatable (prefix from the .pc file's own folder). The libraries are static,
# so Libs lists them dependents first, and Requires their third-party dependencies.
set(EBCS_PC_LIBS "")
list(REVERSE ebcs_libraries)
foreach(t ${ebcs_libraries})
  get_target_property(type ${t} TYPE)
  if(type STREQUAL "STATIC_LIBRARY")
    string(APPEND EBCS_PC_LIBS " -l${t}")
  endif()
endforeach()
string(STRIP "${EBCS_PC_LIBS}" EBCS_PC_LIBS)
set(EBCS_PC_REQUIRES "hdf5 libcrypto ccd tbb mpfr gmp")
file(RELATIVE_PATH EBCS_PC_RELATIVE_PREFIX /${CMAKE_INSTALL_LIBDIR}/pkgconfig /)
string(REGEX REPLACE "/$" "" EBCS_PC_RELATIVE_PREFIX "${EBCS_PC_RELATIVE_PREFIX}")
configure_file(${PROJECT_SOURCE_DIR}/cmake/ebcs.pc.in ${PROJECT_BINARY_DIR}/ebcs.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/ebcs.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
