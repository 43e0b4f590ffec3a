# CLI tier: the wisp command's verbs, driven by pytest with Debian's python3.
# One CTest test per tests/cli/test_cli_*.py so that they run in parallel.
if(TARGET wisp_cli)
  find_program(WISP_CLI_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
  if(NOT WISP_CLI_PYTHON)
    find_program(WISP_CLI_PYTHON python3)
  endif()
  file(GLOB WISP_CLI_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_cli_*.py)
  foreach(src ${WISP_CLI_TESTS})
    get_filename_component(name ${src} NAME_WE)
    add_test(NAME cli.${name}
      COMMAND ${WISP_CLI_PYTHON} -m pytest ${src} -q -p no:cacheprovider
      WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
    set_tests_properties(cli.${name} PROPERTIES LABELS cli TIMEOUT 300
      ENVIRONMENT "WISP_BIN=$<TARGET_FILE:wisp_cli>;WISP_LIB=$<TARGET_FILE:wisp>;WISP_SOURCE_DIR=${PROJECT_SOURCE_DIR};OMP_NUM_THREADS=2")
  endforeach()
  # These make their data with pyopenvdb in the pytest process and drive
  # only the wisp command: pyopenvdb aborts with the sanitizer tier's ASan
  # runtime preloaded into python3 (OpenVDB and TBB are not instrumented),
  # while the command they test is instrumented on its own.
  foreach(t test_cli_vdb test_cli_fire test_cli_import_sequence)
    if(TEST cli.${t})
      set_property(TEST cli.${t} APPEND PROPERTY ENVIRONMENT "LD_PRELOAD=")
    endif()
  endforeach()
endif()
