# The shared library, one static library per concept folder (layer), in the one-way order of
# docs/design.md: each layer links only the layers below it.
#
#   util       errors, timers, progress, SHA-256, huge pages (no ebcs dependency)
#   geometry   shapes, readers, convex pieces, the embedded scene -> util
#   lift       lifting and radius bounds (header-only)   -> geometry
#   collision  collision checker, depth backends, radii, the scene's checker -> geometry lift
#   complex    padded / periodic complex                 -> geometry lift util
#   persistence filtration, union-find, PHAT             -> complex
#   verify     checked motions, descent, escape planners, verified cages -> collision geometry persistence util
#   cages      cages from voids                          -> collision complex lift persistence verify
#   sampling   the sampling kernel and the SampleSet     -> cages collision lift geometry util
#   io         stage files, HDF5, provenance: reads and writes the records below
#              -> sampling cages complex geometry persistence verify util
#
# The CTest layers.Order (tests/layers/check_layers.py) checks every include against this order.
#
# cli (common/util/cli.*, CLI11) is its own target, ebcs_cli, linked by the executables and the
# tests that include it, never by a library. ebcs_common is an INTERFACE target linking every
# layer (what the stages, pipelines and tests link). Sources are picked up per folder, so adding
# a file never needs an edit here; CGAL headers stay in the few files named *_cgal.cpp.
#
# Installed headers keep their source paths under <prefix>/include/ebcs, so a program includes
# "common/geometry/shape.h" with -I<prefix>/include/ebcs (the exported targets set it).

# ebcs_add_layer(<name> [DEPS layer...] [PRIVATE_LIBS lib...] [PUBLIC_LIBS lib...] [EXCLUDE regex])
function(ebcs_add_layer name)
  cmake_parse_arguments(L "" "EXCLUDE" "DEPS;PRIVATE_LIBS;PUBLIC_LIBS" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${name}/*.cpp)
  if(L_EXCLUDE)
    list(FILTER sources EXCLUDE REGEX "${L_EXCLUDE}")
  endif()
  set(deps "")
  foreach(d ${L_DEPS})
    list(APPEND deps ebcs_${d})
  endforeach()
  if(sources)
    add_library(ebcs_${name} STATIC ${sources})
    target_link_libraries(ebcs_${name} PUBLIC ${deps} ${L_PUBLIC_LIBS} PRIVATE ${L_PRIVATE_LIBS})
    target_include_directories(ebcs_${name} PUBLIC
      $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
      $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/ebcs>)
    set_target_properties(ebcs_${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  else()
    add_library(ebcs_${name} INTERFACE)
    target_link_libraries(ebcs_${name} INTERFACE ${deps} ${L_PUBLIC_LIBS})
    target_include_directories(ebcs_${name} INTERFACE
      $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
      $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/ebcs>)
  endif()
  set_target_properties(ebcs_${name} PROPERTIES EXPORT_NAME ${name})
  add_library(ebcs::${name} ALIAS ebcs_${name})
  set_property(GLOBAL APPEND PROPERTY EBCS_EXPORTED_TARGETS ebcs_${name})
endfunction()

set(EBCS_LAYERS util geometry lift collision complex persistence verify cages sampling io)
ebcs_add_layer(util EXCLUDE ".*/cli(_[a-z]+)?\\.cpp$" PUBLIC_LIBS Threads::Threads PRIVATE_LIBS OpenSSL::Crypto)
ebcs_add_layer(geometry DEPS util PRIVATE_LIBS CGAL::CGAL)
ebcs_add_layer(lift DEPS geometry)
ebcs_add_layer(collision DEPS geometry lift PRIVATE_LIBS CGAL::CGAL PkgConfig::CCD)
ebcs_add_layer(complex DEPS geometry lift util PRIVATE_LIBS CGAL::CGAL TBB::tbb)
ebcs_add_layer(persistence DEPS complex PRIVATE_LIBS TBB::tbb)
target_include_directories(ebcs_persistence PRIVATE ${PHAT_INCLUDE_DIR})
ebcs_add_layer(verify DEPS collision geometry persistence util)
ebcs_add_layer(cages DEPS collision complex lift persistence verify PRIVATE_LIBS TBB::tbb)
# The sampling kernel (colliding poses with sound radii) and its record, the SampleSet.
ebcs_add_layer(sampling DEPS cages collision lift geometry util PRIVATE_LIBS TBB::tbb)
# io reads and writes the records of the layers below it (stage files, HDF5, provenance).
ebcs_add_layer(io DEPS sampling cages complex geometry persistence verify util)
target_include_directories(ebcs_io SYSTEM PRIVATE ${HDF5_C_INCLUDE_DIRS})
target_link_libraries(ebcs_io PRIVATE ${HDF5_C_LIBRARIES})

# A folder added under common/ without a line above still builds (as a layer on top of all
# the others), with a warning to place it in the order.
file(GLOB common_dirs LIST_DIRECTORIES true RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}
  CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(d ${common_dirs})
  if(IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${d} AND NOT d IN_LIST EBCS_LAYERS)
    message(WARNING "common/${d} is not a layer in common/CMakeLists.txt; built on top of all layers")
    ebcs_add_layer(${d} DEPS ${EBCS_LAYERS} PRIVATE_LIBS CGAL::CGAL TBB::tbb)
    list(APPEND EBCS_LAYERS ${d})
  endif()
endforeach()

# Everything but the CLI, for the stages, pipelines and tests.
add_library(ebcs_common INTERFACE)
foreach(l ${EBCS_LAYERS})
  target_link_libraries(ebcs_common INTERFACE ebcs_${l})
endforeach()
set_target_properties(ebcs_common PROPERTIES EXPORT_NAME common)
add_library(ebcs::common ALIAS ebcs_common)
set_property(GLOBAL APPEND PROPERTY EBCS_EXPORTED_TARGETS ebcs_common)

# The command-line helpers (CLI11): executables only; not installed.
# cli.cpp: the shared flags and process set-up; cli_config.cpp: --config files on toml++;
# cli_messages.cpp: what a refused command line is told.
add_library(ebcs_cli STATIC ${CMAKE_CURRENT_SOURCE_DIR}/util/cli.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/util/cli_config.cpp ${CMAKE_CURRENT_SOURCE_DIR}/util/cli_messages.cpp)
target_link_libraries(ebcs_cli PUBLIC ebcs_util CLI11::CLI11 PRIVATE TBB::tbb tomlplusplus::tomlplusplus)

if(EBCS_SANITIZE)
  # CGAL's Arrangement_2 iterators (used by the Boolean set operations) downcast DCEL records in
  # a way UBSan's vptr check reports although it is benign (CGAL issues #5241, #9140). Only the
  # files that use arrangements opt out of that one check.
  set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/geometry/mesh_reader_cgal.cpp
    PROPERTIES COMPILE_OPTIONS -fno-sanitize=vptr)
endif()
