# The Python package `ebcs` (docs/python.md): a pybind11 extension, ebcs._ebcs, on the same
# library targets the executables use, plus the pure-Python modules beside it. Built into
# <build>/python/ebcs (PYTHONPATH=<build>/python) and installed into
# <prefix>/${EBCS_PYTHON_INSTALL_DIR} (Debian's python3 reads /usr/local/lib/python3/dist-packages
# and /usr/lib/python3/dist-packages). Built for Debian's python3 (EBCS_SYSTEM_PYTHON), whose
# matplotlib, numpy and h5py the package and the tests use.
set(PYBIND11_FINDPYTHON ON)
set(Python_EXECUTABLE ${EBCS_SYSTEM_PYTHON})
find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.6 CONFIG REQUIRED)
set(EBCS_PYTHON_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/python3/dist-packages CACHE STRING
  "Where `cmake --install` puts the Python package ebcs (relative to the prefix)")

set(package_dir ${PROJECT_BINARY_DIR}/python/ebcs)
file(GLOB module_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
pybind11_add_module(ebcs_python_extension MODULE ${module_sources})
target_link_libraries(ebcs_python_extension PRIVATE ebcs_pipeline_synthesize ebcs_pipeline_verify
  ebcs_common TBB::tbb)
target_include_directories(ebcs_python_extension SYSTEM PRIVATE ${HDF5_C_INCLUDE_DIRS})
set_target_properties(ebcs_python_extension PROPERTIES OUTPUT_NAME _ebcs
  LIBRARY_OUTPUT_DIRECTORY ${package_dir})

# The pure-Python modules, stubs and marker, copied beside the extension at build time.
file(GLOB python_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/ebcs/*.py
  ${CMAKE_CURRENT_SOURCE_DIR}/ebcs/*.pyi ${CMAKE_CURRENT_SOURCE_DIR}/ebcs/py.typed)
set(copied "")
foreach(f ${python_files})
  get_filename_component(name ${f} NAME)
  add_custom_command(OUTPUT ${package_dir}/${name}
    COMMAND ${CMAKE_COMMAND} -E copy_if_different ${f} ${package_dir}/${name}
    DEPENDS ${f} VERBATIM)
  list(APPEND copied ${package_dir}/${name})
endforeach()
add_custom_target(ebcs_python ALL DEPENDS ${copied} ebcs_python_extension)

install(TARGETS ebcs_python_extension LIBRARY DESTINATION ${EBCS_PYTHON_INSTALL_DIR}/ebcs)
install(FILES ${python_files} DESTINATION ${EBCS_PYTHON_INSTALL_DIR}/ebcs)
