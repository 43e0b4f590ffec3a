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
# Only native/src/api/ defines or is allowed to call wisp.h's functions: nm
# over every object of the layers below it.
file(GLOB wisp_layer_dirs LIST_DIRECTORIES true ${PROJECT_SOURCE_DIR}/native/src/*)
set(wisp_lower_objects)
foreach(dir ${wisp_layer_dirs})
  get_filename_component(layer ${dir} NAME)
  if(IS_DIRECTORY ${dir} AND NOT layer STREQUAL "api" AND TARGET wisp_${layer})
    list(APPEND wisp_lower_objects "${layer}=$<JOIN:$<TARGET_OBJECTS:wisp_${layer}>,:>")
  endif()
endforeach()
add_test(NAME abi.boundary
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_boundary.py
          ${PROJECT_SOURCE_DIR}/native/include/wisp/wisp.h ${wisp_lower_objects})
set_tests_properties(abi.boundary PROPERTIES LABELS unit)
# The version: CMake's project() is the source; every other statement agrees.
add_test(NAME abi.version
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_version.py
          ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR} ${PROJECT_VERSION})
set_tests_properties(abi.version PROPERTIES LABELS unit)
# Adding a phase function, a primitive kind and a density model is one file
# plus one row each: docs/architecture.md's three examples in a scratch copy
# of the source, built (library and command only) and rendered (about 40 s
# on two cores).
add_test(NAME abi.toy_kinds
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/toy_kinds.py ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/toy_kinds)
set_tests_properties(abi.toy_kinds PROPERTIES LABELS unit TIMEOUT 300)
