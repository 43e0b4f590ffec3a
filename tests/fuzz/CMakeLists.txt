# Fuzz tier: one target per surface that takes hostile input (README.md
# lists them; docs/reliability.md says what each covers).
#
# In every build: fuzz_replay_<t> (the target + fuzz_replay.c's main, linked
# to wisp_static) replays corpus/<t>/ and regressions/<t>/ as the tests
# fuzz.replay.<t> (labels unit, replay), so a saved crash stays fixed under
# any compiler and under ASan in scripts/sanitize.sh.
#
# With -DWISP_FUZZ=ON (clang only; scripts/fuzz.sh does it all):
# fuzz_<t> is a libFuzzer binary over a copy of the library compiled with
# -fsanitize=fuzzer-no-link,address,undefined, and fuzz.run.<t> (label fuzz)
# is a bounded run of WISP_FUZZ_SECONDS seconds from the seed corpus.
set(WISP_FUZZ_TARGETS scene df3 params pfm png brick build weather)
# The .vdb target needs the OpenVDB module (native/CMakeLists.txt).
if(TARGET wisp_vdb)
  list(APPEND WISP_FUZZ_TARGETS vdb)
endif()
set(WISP_FUZZ_SECONDS 30 CACHE STRING "Seconds of each bounded libFuzzer run (tests labelled fuzz)")

# Seeds beyond corpus/<t>/: the project's own scene files and bad inputs
# (read only; whatever they hold when the tests run).
set(fuzz_extra_scene)
foreach(d examples tests/povray/scenes tests/data/bad)
  if(IS_DIRECTORY ${PROJECT_SOURCE_DIR}/${d})
    list(APPEND fuzz_extra_scene ${PROJECT_SOURCE_DIR}/${d})
  endif()
endforeach()
set(fuzz_extra_df3)
if(IS_DIRECTORY ${PROJECT_SOURCE_DIR}/tests/data/bad)
  list(APPEND fuzz_extra_df3 ${PROJECT_SOURCE_DIR}/tests/data/bad)
endif()
set(fuzz_extra_params)
set(fuzz_extra_build)
set(fuzz_extra_brick)
if(IS_DIRECTORY ${PROJECT_SOURCE_DIR}/tests/data/bad)
  list(APPEND fuzz_extra_brick ${PROJECT_SOURCE_DIR}/tests/data/bad)
endif()
# The files fuzz_make_seeds makes (seeds/<t>/) stay whole: libpng's and
# OpenVDB's code is not instrumented, so a minimised corpus would drop the
# layouts that only they tell apart.
set(fuzz_extra_pfm ${CMAKE_CURRENT_SOURCE_DIR}/seeds/pfm)
set(fuzz_extra_png ${CMAKE_CURRENT_SOURCE_DIR}/seeds/png)
set(fuzz_extra_vdb ${CMAKE_CURRENT_SOURCE_DIR}/seeds/vdb)
# The weather map target reads its own grey maps and every PNG layout.
set(fuzz_extra_weather ${CMAKE_CURRENT_SOURCE_DIR}/seeds/weather ${CMAKE_CURRENT_SOURCE_DIR}/seeds/png)

# fuzz_vdb's operator new, which throws above the memory ceiling
# (fuzz_vdb_new.cpp says why), in its replay too: the same outcome for an
# impossible claim in every build, ASan's included.
set(fuzz_more_vdb fuzz_vdb_new.cpp)
foreach(t ${WISP_FUZZ_TARGETS})
  add_executable(fuzz_replay_${t} fuzz_${t}.c fuzz_replay.c ${fuzz_more_${t}})
  target_compile_options(fuzz_replay_${t} PRIVATE -Wall -Wextra)
  target_include_directories(fuzz_replay_${t} PRIVATE ${WISP_PRIVATE_INCLUDE_DIRS})
  target_link_libraries(fuzz_replay_${t} PRIVATE wisp_static m)
  add_test(NAME fuzz.replay.${t}
    COMMAND fuzz_replay_${t} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${t} ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${t}
            ${fuzz_extra_${t}})
  set_tests_properties(fuzz.replay.${t} PROPERTIES LABELS "unit;replay" TIMEOUT 120)
endforeach()

# scene.dict is generated from the reader's tables (gen_scene_dict.py);
# fuzz.dict fails when the checked-in file is not what the tables give.
add_executable(fuzz_scene_words fuzz_scene_words.c)
target_compile_options(fuzz_scene_words PRIVATE -Wall -Wextra)
target_link_libraries(fuzz_scene_words PRIVATE wisp_static m)
add_test(NAME fuzz.dict
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/gen_scene_dict.py --check
          ${CMAKE_CURRENT_SOURCE_DIR}/scene.dict $<TARGET_FILE:fuzz_scene_words>
          ${PROJECT_SOURCE_DIR}/native/src/scene/scene_json.c)
set_tests_properties(fuzz.dict PROPERTIES LABELS "unit;replay" TIMEOUT 60)

# The seed corpora of pfm, png and vdb (fuzz_make_seeds.c says how).
find_package(PNG REQUIRED)
add_executable(fuzz_make_seeds fuzz_make_seeds.c)
target_compile_options(fuzz_make_seeds PRIVATE -Wall -Wextra)
target_link_libraries(fuzz_make_seeds PRIVATE wisp_static PNG::PNG m)

if(WISP_FUZZ)
  if(NOT CMAKE_C_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "WISP_FUZZ=ON needs clang (libFuzzer): cmake -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ ...")
  endif()
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(FUZZ_CJSON REQUIRED IMPORTED_TARGET libcjson)
  find_package(PNG REQUIRED)
  find_package(OpenMP REQUIRED COMPONENTS C)
  # The sanitizers of the fuzz build: ASan + UBSan (the bounded runs, CI),
  # or UBSan alone for throughput (WISP_FUZZ_SANITIZE=undefined, the
  # build-fuzz-ubsan of a long campaign: tests/fuzz/campaign.sh), whose
  # corpus is then replayed under ASan + UBSan by fuzz.replay.<t>.
  set(WISP_FUZZ_SANITIZE "address,undefined" CACHE STRING "Sanitizers of the fuzz build: address,undefined or undefined")
  if(NOT WISP_FUZZ_SANITIZE MATCHES "^(address,undefined|undefined)$")
    message(FATAL_ERROR "WISP_FUZZ_SANITIZE is \"${WISP_FUZZ_SANITIZE}\"; use address,undefined or undefined")
  endif()
  set(fuzz_flags -fsanitize=${WISP_FUZZ_SANITIZE} -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g)

  # The library again, instrumented for coverage.  Its .vdb calls go to the
  # module named by WISP_VDB_MODULE (wisp_fuzz_vdb below, for fuzz_vdb).
  file(GLOB fuzz_lib_sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/native/src/*/*.c)
  add_library(wisp_fuzz_lib STATIC ${fuzz_lib_sources})
  target_compile_options(wisp_fuzz_lib PRIVATE -fsanitize=fuzzer-no-link ${fuzz_flags}
    -fsanitize-coverage-ignorelist=${CMAKE_CURRENT_SOURCE_DIR}/coverage_ignore.txt)
  # Smaller set-up tables, same code (each is exact, or only changes noise
  # values, at any size): CLOUD_CELLS (the cloud model's culling cells) 2
  # a side and MARCH_SKIP_RES (the marcher's empty-space cells) 4 instead of
  # 32, NOISE_LATTICE_N (Ebert's value lattice) 8 instead of 64,
  # LAYER_MAP_CAP (a cloud layer's procedural maps) 4 texels across instead
  # of up to 2048, MARCH_MAX_STEPS (steps of one march segment at most) 64
  # instead of 65536, MARCH_MAJORANT_RES (the path integrator's majorant
  # cells) 4 a side instead of 32, PHASE_QUAD (Simpson intervals of a
  # phase's mean cosine; values only) 64 instead of 4096 (the two were half
  # of a fuzz_build run).  At full size they cost tens of milliseconds an input
  # under ASan (a 1 MiB noise table per committed volume, 32^3 cell tests
  # per cloud and per render, a layer's 32 x 32 maps were 60 % of a
  # fuzz_params run), a layer's maps up to seconds, and a segment that hits
  # the step cap (a shadow ray of inf length) a second per render.
  # PUBLIC, so that the targets, which read private headers, see the same
  # struct layouts.
  target_compile_definitions(wisp_fuzz_lib PRIVATE WISP_BUILDING_LIBRARY WISP_HAVE_OPENVDB=0
    PUBLIC WISP_STATIC CLOUD_CELLS=2 MARCH_SKIP_RES=4 NOISE_LATTICE_N=8 LAYER_MAP_CAP=4
    MARCH_MAX_STEPS=64 MARCH_MAJORANT_RES=4 PHASE_QUAD=64)
  # The marcher and the renderer keep edge coverage but not comparison
  # tracing (-fsanitize-coverage=trace-cmp): their loop bounds and float
  # tests say nothing a mutation could use, and their callbacks were a
  # third of a fuzz_scene run (perf).  The readers, where comparisons with
  # the input's bytes guide the fuzzer, keep it.
  file(GLOB fuzz_nocmp_sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/native/src/march/*.c
    ${PROJECT_SOURCE_DIR}/native/src/render/*.c)
  set_source_files_properties(${fuzz_nocmp_sources} TARGET_DIRECTORY wisp_fuzz_lib
    PROPERTIES COMPILE_OPTIONS -fno-sanitize-coverage=trace-cmp)
  target_include_directories(wisp_fuzz_lib
    PUBLIC ${PROJECT_SOURCE_DIR}/native/include ${PROJECT_BINARY_DIR}/native/include
    PRIVATE ${WISP_PRIVATE_INCLUDE_DIRS} ${WISP_OPENEXR_INCLUDE_DIRS})
  target_link_libraries(wisp_fuzz_lib PUBLIC PkgConfig::FUZZ_CJSON PNG::PNG OpenMP::OpenMP_C
    ${WISP_OPENEXRCORE_LIBRARY} m)

  # fuzz_scene also gets the structure-aware mutator (fuzz_scene_mutator.c),
  # whose words are the dictionary's.
  set(fuzz_more_scene fuzz_scene_mutator.c)
  # The OpenVDB module again, instrumented like the library, for fuzz_vdb
  # (handed to the loader as WISP_VDB_MODULE).  OpenVDB itself is the
  # system's, uninstrumented.  No --no-undefined: the sanitizer runtimes are
  # in the executable.
  if(vdb IN_LIST WISP_FUZZ_TARGETS)
    find_path(FUZZ_OPENVDB_INCLUDE_DIR openvdb/openvdb.h)
    find_library(FUZZ_OPENVDB_LIBRARY openvdb)
    find_library(FUZZ_TBB_LIBRARY tbb)
    find_library(FUZZ_IMATH_LIBRARY NAMES Imath-3_1 Imath)
    if(NOT FUZZ_IMATH_LIBRARY)
      set(FUZZ_IMATH_LIBRARY "")
    endif()
    add_library(wisp_fuzz_vdb MODULE ${PROJECT_SOURCE_DIR}/native/src/io/io_vdb.cpp
      ${PROJECT_SOURCE_DIR}/native/src/io/vdb_preflight.cpp)
    set_target_properties(wisp_fuzz_vdb PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
    target_compile_options(wisp_fuzz_vdb PRIVATE -fsanitize=fuzzer-no-link ${fuzz_flags}
      -fsanitize-ignorelist=${CMAKE_CURRENT_SOURCE_DIR}/sanitize_ignore.txt
      -fsanitize-coverage-ignorelist=${CMAKE_CURRENT_SOURCE_DIR}/coverage_ignore.txt)
    target_link_options(wisp_fuzz_vdb PRIVATE -fsanitize=${WISP_FUZZ_SANITIZE})
    target_compile_definitions(wisp_fuzz_vdb PRIVATE WISP_BUILDING_LIBRARY)
    target_include_directories(wisp_fuzz_vdb PRIVATE ${PROJECT_SOURCE_DIR}/native/include
      ${PROJECT_BINARY_DIR}/native/include ${WISP_PRIVATE_INCLUDE_DIRS} ${FUZZ_OPENVDB_INCLUDE_DIR})
    target_link_libraries(wisp_fuzz_vdb PRIVATE ${FUZZ_OPENVDB_LIBRARY} ${FUZZ_TBB_LIBRARY} ${FUZZ_IMATH_LIBRARY})
  endif()

  foreach(t ${WISP_FUZZ_TARGETS})
    add_executable(fuzz_${t} fuzz_${t}.c ${fuzz_more_${t}})
    target_compile_options(fuzz_${t} PRIVATE -fsanitize=fuzzer ${fuzz_flags} -Wall -Wextra)
    target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer ${fuzz_flags})
    target_include_directories(fuzz_${t} PRIVATE ${WISP_PRIVATE_INCLUDE_DIRS})
    target_link_libraries(fuzz_${t} PRIVATE wisp_fuzz_lib)
    target_compile_definitions(fuzz_${t} PRIVATE FUZZ_SCENE_DICT="${CMAKE_CURRENT_SOURCE_DIR}/scene.dict")
    if(t STREQUAL vdb)
      target_compile_definitions(fuzz_vdb PRIVATE FUZZ_VDB_MODULE="$<TARGET_FILE:wisp_fuzz_vdb>")
      add_dependencies(fuzz_vdb wisp_fuzz_vdb)
      target_link_libraries(fuzz_vdb PRIVATE ${CMAKE_DL_LIBS})
      # Linked by clang++, so that the executable carries UBSan's C++ runtime
      # (the module's -fsanitize=vptr checks call into it).
      set_target_properties(fuzz_vdb PROPERTIES LINKER_LANGUAGE CXX)
      # The module's coverage callbacks (libFuzzer's __sancov_lowest_stack
      # and the rest) resolve to the executable's: exported, as ASan's
      # runtime would export them but a UBSan-only build does not.
      set_target_properties(fuzz_vdb PROPERTIES ENABLE_EXPORTS ON)
    endif()
    add_test(NAME fuzz.run.${t}
      COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_bounded.sh $<TARGET_FILE:fuzz_${t}> ${t}
              ${WISP_FUZZ_SECONDS} ${CMAKE_CURRENT_BINARY_DIR}/work/${t} ${CMAKE_CURRENT_SOURCE_DIR}
              ${fuzz_extra_${t}})
    math(EXPR fuzz_timeout "${WISP_FUZZ_SECONDS} + 120")
    set_tests_properties(fuzz.run.${t} PROPERTIES LABELS fuzz TIMEOUT ${fuzz_timeout})
  endforeach()
endif()
