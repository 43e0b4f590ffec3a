# The add-on's bpy-free core (blender_addon/wisp_clouds/core/) under a plain
# Python: Debian's python3 with pytest, no Blender.  The package is found
# on PYTHONPATH (blender_addon/), the binding by the add-on's own dev-mode
# rule (native/python beside it), the library from this build.
find_program(WISP_SYSTEM_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
add_test(NAME addon.core
  COMMAND ${WISP_SYSTEM_PYTHON} -m pytest ${CMAKE_CURRENT_SOURCE_DIR} -q -p no:cacheprovider
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(addon.core PROPERTIES LABELS "python;addon-core" TIMEOUT 120
  ENVIRONMENT "WISP_LIBRARY=$<TARGET_FILE:wisp>;PYTHONPATH=${PROJECT_SOURCE_DIR}/blender_addon;OMP_NUM_THREADS=2")
