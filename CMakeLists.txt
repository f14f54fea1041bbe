cmake_minimum_required(VERSION 3.20)
project(ebcs VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()

option(EBCS_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
option(EBCS_BUILD_TESTS "Build the test suite" ON)
option(EBCS_UNIT_TESTS_ONLY "Build only the fast unit tests (used by the sanitizer build)" OFF)
# Debian's python3 (it has snakemake, h5py, numpy, matplotlib): the sweep, the renderer, the
# Python package's extension and their tests. The first python3 on PATH may be another one.
set(EBCS_SYSTEM_PYTHON /usr/bin/python3 CACHE FILEPATH "Debian's python3 (has snakemake, h5py)")

if(EBCS_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
add_compile_options(-Wall -Wextra -Wno-unused-parameter)

# CGAL must not switch the build type or pull in Qt.
set(CGAL_DO_NOT_WARN_ABOUT_CMAKE_BUILD_TYPE TRUE)
set(CGAL_DISABLE_GMP OFF)
find_package(CGAL 5.5 REQUIRED)
find_package(TBB REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(CLI11 REQUIRED)
find_package(tomlplusplus 3 REQUIRED)  # --config files (common/util/cli_config.cpp)
find_package(OpenSSL REQUIRED COMPONENTS Crypto)
# nlohmann-json (header-only): summary.json, verify.json; found here for a clear error if missing.
find_package(nlohmann_json 3.2 REQUIRED)
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(CCD REQUIRED IMPORTED_TARGET ccd)
find_path(PHAT_INCLUDE_DIR phat/compute_persistence_pairs.h REQUIRED)

include(GNUInstallDirs)
add_compile_definitions(EBCS_VERSION="${PROJECT_VERSION}")

add_subdirectory(common)
add_subdirectory(stages)
add_subdirectory(pipelines)
include(cmake/install.cmake)
if(NOT EBCS_UNIT_TESTS_ONLY)
  add_subdirectory(examples)  # the C++ example, built against the in-tree targets
endif()
if(EBCS_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
