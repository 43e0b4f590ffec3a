# ABI tier: the exported symbols are exactly the header's WISP_API functions,
# and an installed wisp is usable through find_package(wisp) and pkg-config.
add_test(NAME abi.symbols
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_symbols.py
          $<TARGET_FILE:wisp> ${PROJECT_SOURCE_DIR}/native/include/wisp/wisp.h)
set_tests_properties(abi.symbols PROPERTIES LABELS unit)
add_test(NAME abi.install
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_consumer.sh ${PROJECT_BINARY_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/consumer)
set_tests_properties(abi.install PROPERTIES LABELS unit)
add_test(NAME abi.layers
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_layers.py ${PROJECT_SOURCE_DIR})
set_tests_properties(abi.layers PROPERTIES LABELS unit)
# Adding a phase function, a primitive kind and a density model is one file
# plus one row each: docs/architecture.md's three examples in a scratch copy
# of the source, built (library and command only) and rendered (about 40 s
# on two cores).
add_test(NAME abi.toy_kinds
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/toy_kinds.py ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/toy_kinds)
set_tests_properties(abi.toy_kinds PROPERTIES LABELS unit TIMEOUT 300)
