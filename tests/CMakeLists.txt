# Test tiers by label (STYLE.md): unit, cli, python, blender, povray, slow.
# Every tests/native/test_<name>.c is one executable and one CTest test.
file(GLOB WISP_NATIVE_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/native/test_*.c)
foreach(src ${WISP_NATIVE_TESTS})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_compile_options(${name} PRIVATE -Wall -Wextra)
  # Tests may include private headers to check internals against the API.
  target_include_directories(${name} PRIVATE ${WISP_PRIVATE_INCLUDE_DIRS} ${CMAKE_CURRENT_SOURCE_DIR}/native
    ${WISP_OPENEXR_INCLUDE_DIRS})
  target_link_libraries(${name} PRIVATE wisp_static m)
  target_compile_definitions(${name} PRIVATE
    WISP_SOURCE_DIR="${PROJECT_SOURCE_DIR}" WISP_BINARY_DIR="${PROJECT_BINARY_DIR}")
  add_test(NAME native.${name} COMMAND ${name})
  set_tests_properties(native.${name} PROPERTIES LABELS unit WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
endforeach()

# Further tiers register themselves from their folders' CMake files.
foreach(tier abi cli examples python addon_core blender povray reliability fuzz slurm)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${tier}/CMakeLists.txt)
    add_subdirectory(${tier})
  endif()
endforeach()
add_subdirectory(cycles)
