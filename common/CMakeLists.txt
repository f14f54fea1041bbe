# The shared library every stage is built on. Sources are picked up per concept folder so
# that adding a file never needs an edit here; CGAL headers stay in the few files named *_cgal.cpp.
file(GLOB_RECURSE EBCS_COMMON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(ebcs_common STATIC ${EBCS_COMMON_SOURCES})
target_include_directories(ebcs_common PUBLIC ${PROJECT_SOURCE_DIR} ${PHAT_INCLUDE_DIR})
target_include_directories(ebcs_common SYSTEM PUBLIC ${HDF5_C_INCLUDE_DIRS})
target_link_libraries(ebcs_common PUBLIC CGAL::CGAL TBB::tbb Eigen3::Eigen ${HDF5_C_LIBRARIES}
  PkgConfig::CCD Threads::Threads CLI11::CLI11)
if(EBCS_SANITIZE)
  # CGAL's Arrangement_2 iterators (used by the Boolean set operations) downcast DCEL records in
  # a way UBSan's vptr check reports although it is benign (CGAL issues #5241, #9140). Only the
  # files that use arrangements opt out of that one check.
  set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/geometry/mesh_reader_cgal.cpp
    PROPERTIES COMPILE_OPTIONS -fno-sanitize=vptr)
endif()
