# Slurm tier (label slurm): a private single-node Slurm cluster (munged,
# slurmctld, slurmd in a temporary folder, tests/slurm/cluster.py) runs
# `wisp farm slurm` job files; the outputs must equal single-machine runs
# byte for byte.  run_tier.py installs the Debian packages when they are
# missing and exits 77 (skipped, with the reason) only when they cannot be.
if(TARGET wisp_cli)
  find_program(WISP_SLURM_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
  add_test(NAME slurm.tier
    COMMAND ${WISP_SLURM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/run_tier.py ${CMAKE_CURRENT_SOURCE_DIR}/test_slurm.py
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(slurm.tier PROPERTIES LABELS slurm TIMEOUT 900 SKIP_RETURN_CODE 77
    RUN_SERIAL TRUE
    ENVIRONMENT "WISP_BIN=$<TARGET_FILE:wisp_cli>;WISP_LIBRARY=$<TARGET_FILE:wisp>;WISP_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endif()
