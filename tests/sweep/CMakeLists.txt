# The sweep workflow's tests: Python (Debian's python3 with snakemake, yaml, jsonschema, h5py),
# one CTest test per unittest class so that they run in parallel and report apart.
set(sweep_env EBCS_BIN_DIR=${PROJECT_BINARY_DIR}/bin EBCS_SOURCE_DIR=${PROJECT_SOURCE_DIR}
  PYTHONPATH=${PROJECT_BINARY_DIR}/python)
foreach(case Sweep RunJobs RefinedSweep BadConfigs Failures Version Scaling SweepVerify)
  add_test(NAME sweep.${case}
    COMMAND ${EBCS_SYSTEM_PYTHON} -m unittest -v test_sweep.${case}
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(sweep.${case} PROPERTIES LABELS sweep ENVIRONMENT "${sweep_env}"
    TIMEOUT 900)
endforeach()
# The same sweep on a one-node Slurm cluster started by the test (needs root for apt and the
# daemons; CI runs as root). RUN_SERIAL: it starts daemons and uses every core.
add_test(NAME sweep.Slurm
  COMMAND ${EBCS_SYSTEM_PYTHON} -m unittest -v test_sweep_slurm
  WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(sweep.Slurm PROPERTIES LABELS "sweep;slurm" ENVIRONMENT "${sweep_env}"
  TIMEOUT 1200 RUN_SERIAL TRUE)
# The sweep's progress line (ebcs_sweep.progress): standard library only, no executable.
add_test(NAME sweep.Progress
  COMMAND ${EBCS_SYSTEM_PYTHON} -m unittest -v test_progress
  WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(sweep.Progress PROPERTIES LABELS sweep
  ENVIRONMENT "${sweep_env};PYTHONPATH=${PROJECT_SOURCE_DIR}/pipelines/sweep" TIMEOUT 300)
