# The C++ example as a downstream project of an installed ebcs:
#   cmake -S <prefix>/share/ebcs/examples -B build -DCMAKE_PREFIX_PATH=<prefix>
#   cmake --build build && build/ebcs_example_synthesize_cage part.wkt gripper.wkt 5000
# Inside the ebcs build (add_subdirectory from the top level) it links the in-tree targets.
cmake_minimum_required(VERSION 3.20)
project(ebcs_example LANGUAGES C CXX)

if(NOT TARGET ebcs::stage_persistence)
  set(CMAKE_CXX_STANDARD 17)
  set(CMAKE_CXX_STANDARD_REQUIRED ON)
  if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
    set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
  endif()
  find_package(ebcs 0.1 REQUIRED)
endif()

add_executable(ebcs_example_synthesize_cage synthesize_cage.cpp)
target_link_libraries(ebcs_example_synthesize_cage PRIVATE
  ebcs::stage_sample ebcs::stage_triangulate ebcs::stage_filtration ebcs::stage_persistence)
