# libwisp: one source file per concept, one folder per layer (src/*/README.md,
# docs/architecture.md).  Each folder's globs keep its list in one place.
find_package(PkgConfig REQUIRED)
pkg_check_modules(CJSON REQUIRED IMPORTED_TARGET libcjson)
find_package(PNG REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS C)
find_library(MATH_LIBRARY m REQUIRED)
# OpenEXR (io_exr.c) through its C core alone: OpenEXR.pc gives the headers;
# of its libraries only OpenEXRCore (C, needs only zlib) is linked, not the
# C++ ones, which would cost every process their loading.
pkg_check_modules(OPENEXR REQUIRED OpenEXR>=3.1)
find_library(WISP_OPENEXRCORE_LIBRARY NAMES OpenEXRCore OpenEXRCore-3_1
  HINTS ${OPENEXR_LIBRARY_DIRS} REQUIRED)
# for the tests that read wisp's EXR files through the library themselves
set(WISP_OPENEXR_INCLUDE_DIRS "${OPENEXR_INCLUDE_DIRS}" CACHE INTERNAL "OpenEXR headers")

configure_file(include/wisp/version.h.in ${CMAKE_CURRENT_BINARY_DIR}/include/wisp/version.h @ONLY)

set(WISP_CXX_SOURCES)
set(WISP_HAVE_OPENVDB 0)
# OpenVDB block (owner: io_vdb.cpp).  Order: an OpenVDB CMake config package;
# else Debian's FindOpenVDB.cmake (it hard-requires Boost.Iostreams, so only
# when that is present); else the headers and libraries found by hand.  The
# headers include Boost (Debian's libopenvdb-dev does not depend on
# libboost-dev), so Boost's headers are checked too: without them wisp builds
# without the module and wisp_has_openvdb() is false.  io_vdb.cpp is not in
# the library: it is the module libwisp_vdb.so, opened on first use
# (vdb_module.h: loading OpenVDB cost every process 83 ms).
if(WISP_WITH_OPENVDB)
  find_package(OpenVDB QUIET CONFIG)
  if(NOT OpenVDB_FOUND)
    find_path(WISP_OPENVDB_MODULE_DIR FindOpenVDB.cmake
      PATHS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/cmake/OpenVDB /usr/local/lib/cmake/OpenVDB
            /usr/lib/cmake/OpenVDB NO_DEFAULT_PATH)
    find_package(Boost QUIET COMPONENTS iostreams)
    if(WISP_OPENVDB_MODULE_DIR AND Boost_FOUND)
      list(APPEND CMAKE_MODULE_PATH ${WISP_OPENVDB_MODULE_DIR})
      find_package(OpenVDB QUIET MODULE)
    endif()
  endif()
  if(NOT OpenVDB_FOUND)
    find_path(OPENVDB_INCLUDE_DIR openvdb/openvdb.h)
    find_path(WISP_BOOST_INCLUDE_DIR boost/numeric/conversion/conversion_traits.hpp)
    find_library(OPENVDB_LIBRARY openvdb)
    find_library(WISP_TBB_LIBRARY tbb)
    find_library(WISP_IMATH_LIBRARY NAMES Imath-3_1 Imath)
    if(NOT WISP_IMATH_LIBRARY)
      set(WISP_IMATH_LIBRARY "")
    endif()
    if(OPENVDB_INCLUDE_DIR AND WISP_BOOST_INCLUDE_DIR AND OPENVDB_LIBRARY AND WISP_TBB_LIBRARY)
      # An imported target named as OpenVDB's own config would name it, so
      # the link lines below and install(EXPORT) treat both cases alike.
      # OpenVDB's half type calls into Imath; the linker needs it named.
      add_library(OpenVDB::openvdb INTERFACE IMPORTED)
      set_target_properties(OpenVDB::openvdb PROPERTIES
        INTERFACE_INCLUDE_DIRECTORIES "${OPENVDB_INCLUDE_DIR};${WISP_BOOST_INCLUDE_DIR}"
        INTERFACE_LINK_LIBRARIES "${OPENVDB_LIBRARY};${WISP_TBB_LIBRARY};${WISP_IMATH_LIBRARY}")
      set(OpenVDB_FOUND TRUE)
    elseif(OPENVDB_INCLUDE_DIR AND NOT WISP_BOOST_INCLUDE_DIR)
      message(STATUS "wisp: OpenVDB headers found but not Boost's (install libboost-dev): building without OpenVDB")
    endif()
  endif()
  if(OpenVDB_FOUND AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/src/io/io_vdb.cpp)
    set(WISP_HAVE_OPENVDB 1)
  endif()
endif()
message(STATUS "wisp: OpenVDB support: ${WISP_HAVE_OPENVDB}")

# The layers, lowest first, each with its rank.  A layer's sources see only
# its own folder and the folders of lower rank, so an upward #include (or one
# across layers of the same rank) fails to compile.  Tests and fuzz targets,
# which may read any private header, get every folder
# (WISP_PRIVATE_INCLUDE_DIRS).
set(WISP_LAYERS base:0 noise:1 phase:1 shape:1 io:1 density:2 scene:3 march:4 render:5 api:6)
set(WISP_PRIVATE_INCLUDE_DIRS)
foreach(entry ${WISP_LAYERS})
  string(REPLACE ":" ";" pair ${entry})
  list(GET pair 0 name)
  list(APPEND WISP_PRIVATE_INCLUDE_DIRS ${CMAKE_CURRENT_SOURCE_DIR}/src/${name})
endforeach()
set(WISP_PRIVATE_INCLUDE_DIRS "${WISP_PRIVATE_INCLUDE_DIRS}" CACHE INTERNAL "every layer folder of native/src")
set(WISP_LAYER_OBJECTS)
foreach(entry ${WISP_LAYERS})
  string(REPLACE ":" ";" pair ${entry})
  list(GET pair 0 name)
  list(GET pair 1 rank)
  set(dirs ${CMAKE_CURRENT_SOURCE_DIR}/src/${name})
  foreach(other ${WISP_LAYERS})
    string(REPLACE ":" ";" opair ${other})
    list(GET opair 0 oname)
    list(GET opair 1 orank)
    if(orank LESS rank)
      list(APPEND dirs ${CMAKE_CURRENT_SOURCE_DIR}/src/${oname})
    endif()
  endforeach()
  file(GLOB layer_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/${name}/*.c)
  add_library(wisp_${name} OBJECT ${layer_sources})
  set_target_properties(wisp_${name} PROPERTIES POSITION_INDEPENDENT_CODE ON
    C_VISIBILITY_PRESET hidden CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
  target_compile_definitions(wisp_${name} PRIVATE WISP_BUILDING_LIBRARY)
  target_compile_options(wisp_${name} PRIVATE $<$<COMPILE_LANGUAGE:C>:-Wall -Wextra -Wshadow -Wstrict-prototypes>)
  target_include_directories(wisp_${name} PRIVATE
    ${CMAKE_CURRENT_SOURCE_DIR}/include ${CMAKE_CURRENT_BINARY_DIR}/include ${dirs} ${OPENEXR_INCLUDE_DIRS})
  target_link_libraries(wisp_${name} PRIVATE PkgConfig::CJSON PNG::PNG OpenMP::OpenMP_C ${MATH_LIBRARY})
  list(APPEND WISP_LAYER_OBJECTS $<TARGET_OBJECTS:wisp_${name}>)
endforeach()

# The OpenVDB module (vdb_module.h), beside libwisp.so in the build tree and
# when installed, where vdb_loader.c looks for it first.
if(WISP_HAVE_OPENVDB)
  add_library(wisp_vdb MODULE ${CMAKE_CURRENT_SOURCE_DIR}/src/io/io_vdb.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/src/io/vdb_preflight.cpp)
  set_target_properties(wisp_vdb PROPERTIES PREFIX "lib" OUTPUT_NAME wisp_vdb
    LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
    CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
  target_include_directories(wisp_vdb PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/include
    ${CMAKE_CURRENT_BINARY_DIR}/include ${CMAKE_CURRENT_SOURCE_DIR}/src/io ${CMAKE_CURRENT_SOURCE_DIR}/src/base)
  target_compile_definitions(wisp_vdb PRIVATE WISP_BUILDING_LIBRARY)
  target_link_libraries(wisp_vdb PRIVATE OpenVDB::openvdb)
  # nothing of libwisp may be linked in: it all comes through the host table
  target_link_options(wisp_vdb PRIVATE -Wl,--no-undefined)
  target_compile_definitions(wisp_io PRIVATE
    WISP_VDB_MODULE_BUILD_PATH="$<TARGET_FILE:wisp_vdb>")
  add_dependencies(wisp_io wisp_vdb)
  install(TARGETS wisp_vdb LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
endif()

add_library(wisp SHARED ${WISP_LAYER_OBJECTS})
add_library(wisp::wisp ALIAS wisp)
set_target_properties(wisp PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
target_include_directories(wisp PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(wisp PRIVATE PkgConfig::CJSON PNG::PNG OpenMP::OpenMP_C ${WISP_OPENEXRCORE_LIBRARY}
  ${MATH_LIBRARY} ${CMAKE_DL_LIBS})
target_link_options(wisp PRIVATE -Wl,--no-undefined)

add_library(wisp_static STATIC ${WISP_LAYER_OBJECTS})
set_target_properties(wisp_static PROPERTIES OUTPUT_NAME wisp)
target_include_directories(wisp_static PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_definitions(wisp_static INTERFACE WISP_STATIC)
target_link_libraries(wisp_static PUBLIC PkgConfig::CJSON PNG::PNG OpenMP::OpenMP_C
  ${WISP_OPENEXRCORE_LIBRARY} ${MATH_LIBRARY} ${CMAKE_DL_LIBS})

if(WISP_BUILD_CLI)
  file(GLOB WISP_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.c)
  add_executable(wisp_cli ${WISP_CLI_SOURCES})
  set_target_properties(wisp_cli PROPERTIES OUTPUT_NAME wisp RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
  target_compile_options(wisp_cli PRIVATE -Wall -Wextra)
  # cJSON also for the CLI itself: wisp info reads a df3's side file (cmd_info.c)
  target_link_libraries(wisp_cli PRIVATE wisp PkgConfig::CJSON ${MATH_LIBRARY})
  install(TARGETS wisp_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()

# Installation: headers, libraries, wisp.pc and the CMake package wisp::wisp.
install(FILES include/wisp/wisp.h ${CMAKE_CURRENT_BINARY_DIR}/include/wisp/version.h
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/wisp)
install(TARGETS wisp wisp_static EXPORT wispTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(EXPORT wispTargets NAMESPACE wisp:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/wisp)
include(CMakePackageConfigHelpers)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/wispConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/wispConfig.cmake INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/wisp)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/wispConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/wispConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/wispConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/wisp)
configure_file(${PROJECT_SOURCE_DIR}/cmake/wisp.pc.in ${CMAKE_CURRENT_BINARY_DIR}/wisp.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/wisp.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
