# addon.cmake: the two Blender packages of the add-on, each holding
# blender_addon/wisp_clouds + the Python binding vendored as wisp/ + the
# build's libwisp.so beside the binding (where its loader looks after
# WISP_LIBRARY):
#   addon_zip            build/wisp_clouds.zip, the legacy add-on for Blender
#                        3.x (Preferences > Add-ons > Install; bl_info in
#                        __init__.py): one top folder wisp_clouds/.
#   addon_extension_zip  build/wisp_clouds-<version>.zip, the extension for
#                        Blender 4.2+ (Install from Disk): the package's files
#                        at the zip's root beside blender_manifest.toml, which
#                        is configured from blender_addon/blender_manifest.toml.in
#                        with the project's version.
# Included from the top CMakeLists.txt; the same file runs in script mode
# (cmake -P) to stage and zip at build time, so new .py files are picked up
# without re-configuring.
if(CMAKE_SCRIPT_MODE_FILE)
  # -DSRC=<source dir> -DLIB=<libwisp file> -DSTAGE=<dir> -DZIP=<output>
  # [-DSTRIP=<strip>] [-DMANIFEST=<configured blender_manifest.toml>]
  # Without MANIFEST: the legacy layout (wisp_clouds/ inside the zip).
  file(REMOVE_RECURSE ${STAGE})
  if(MANIFEST)
    set(pkg ${STAGE})
  else()
    set(pkg ${STAGE}/wisp_clouds)
  endif()
  file(MAKE_DIRECTORY ${pkg}/wisp)
  file(GLOB addon_files ${SRC}/blender_addon/wisp_clouds/*.py)
  file(COPY ${addon_files} DESTINATION ${pkg})
  # the bpy-free core, a sub-package
  file(MAKE_DIRECTORY ${pkg}/core)
  file(GLOB core_files ${SRC}/blender_addon/wisp_clouds/core/*.py)
  file(COPY ${core_files} DESTINATION ${pkg}/core)
  if(MANIFEST)
    file(COPY_FILE ${MANIFEST} ${pkg}/blender_manifest.toml)
  endif()
  file(GLOB binding_files ${SRC}/native/python/wisp/*.py)
  file(COPY ${binding_files} DESTINATION ${pkg}/wisp)
  # The real file, not the SONAME symlink chain: a zip keeps no symlinks.
  file(COPY_FILE ${LIB} ${pkg}/wisp/libwisp.so)
  if(STRIP)
    # Debug info is most of the file; an artist's install does not need it.
    # The GNU build-id note stays, so a test can tell which build it is.
    execute_process(COMMAND ${STRIP} --strip-debug ${pkg}/wisp/libwisp.so)
  endif()
  file(REMOVE ${ZIP})
  file(GLOB top RELATIVE ${STAGE} ${STAGE}/*)
  execute_process(COMMAND ${CMAKE_COMMAND} -E tar cf ${ZIP} --format=zip ${top}
                  WORKING_DIRECTORY ${STAGE} RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "addon zip: zipping failed (${rc})")
  endif()
  return()
endif()

set(WISP_ADDON_ZIP ${PROJECT_BINARY_DIR}/wisp_clouds.zip)
add_custom_target(addon_zip
  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DLIB=$<TARGET_FILE:wisp>
          -DSTAGE=${PROJECT_BINARY_DIR}/addon_stage -DZIP=${WISP_ADDON_ZIP} -DSTRIP=${CMAKE_STRIP}
          -P ${CMAKE_CURRENT_LIST_DIR}/addon.cmake
  DEPENDS wisp
  BYPRODUCTS ${WISP_ADDON_ZIP}
  COMMENT "Packaging the Blender add-on: ${WISP_ADDON_ZIP}"
  VERBATIM)

set(WISP_ADDON_MANIFEST ${PROJECT_BINARY_DIR}/blender_manifest.toml)
configure_file(${PROJECT_SOURCE_DIR}/blender_addon/blender_manifest.toml.in
               ${WISP_ADDON_MANIFEST} @ONLY)
set(WISP_ADDON_EXTENSION_ZIP ${PROJECT_BINARY_DIR}/wisp_clouds-${PROJECT_VERSION}.zip)
add_custom_target(addon_extension_zip
  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DLIB=$<TARGET_FILE:wisp>
          -DSTAGE=${PROJECT_BINARY_DIR}/addon_extension_stage -DZIP=${WISP_ADDON_EXTENSION_ZIP}
          -DSTRIP=${CMAKE_STRIP} -DMANIFEST=${WISP_ADDON_MANIFEST}
          -P ${CMAKE_CURRENT_LIST_DIR}/addon.cmake
  DEPENDS wisp ${WISP_ADDON_MANIFEST}
  BYPRODUCTS ${WISP_ADDON_EXTENSION_ZIP}
  COMMENT "Packaging the Blender extension: ${WISP_ADDON_EXTENSION_ZIP}"
  VERBATIM)
