# The fuzz targets (doc/fuzzing.md): each <target>_fuzz.cpp defines LLVMFuzzerTestOneInput over
# one input format, seeded by corpus/<target>/.
#   CSPZ_FUZZ=ON (clang): libFuzzer executables fuzz_<target>, which scripts/fuzz.sh runs;
#   otherwise: each linked with replay_main.cpp instead, and a test fuzz_replay_<target> that
#   runs every file of its corpus (a regression test of every input the fuzzer kept).
# Each target links the modules it reads through, no more (a fuzz build compiles only those).
add_library(cspz_fuzz_block_input STATIC block_input.cpp)
target_link_libraries(cspz_fuzz_block_input PUBLIC cspz_registry)

function(cspz_fuzz_target name)
  cmake_parse_arguments(F "" "" "LIBS" ${ARGN})
  add_executable(fuzz_${name} ${name}_fuzz.cpp)
  target_link_libraries(fuzz_${name} PRIVATE ${F_LIBS})
  if(CSPZ_FUZZ)
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  else()
    target_sources(fuzz_${name} PRIVATE replay_main.cpp)
    add_test(NAME fuzz_replay_${name} COMMAND fuzz_${name} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
    # The sanitizer build replays the corpus under LeakSanitizer too: the system libraries' own
    # leaks (lsan.supp) are not cspz's (urdfdom leaks on the corpus's cyclic URDF).
    set_tests_properties(fuzz_replay_${name} PROPERTIES ENVIRONMENT
                                                        "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp")
  endif()
endfunction()

cspz_fuzz_target(container LIBS cspz_reader cspz_robot)
cspz_fuzz_target(field_block LIBS cspz_fuzz_block_input)
cspz_fuzz_target(mask_block LIBS cspz_fuzz_block_input)
cspz_fuzz_target(npy LIBS cspz_rawio)
cspz_fuzz_target(hdf5 LIBS cspz_rawio)
cspz_fuzz_target(robot_json LIBS cspz_robot)
cspz_fuzz_target(scene_json LIBS cspz_robot)
cspz_fuzz_target(urdf LIBS cspz_robot)
# The container target's mutator reseals checksums with the tests' container helpers.
if(CSPZ_FUZZ)
  target_sources(fuzz_container PRIVATE container_mutator.cpp)
  target_include_directories(fuzz_container PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_link_libraries(fuzz_container PRIVATE xxhash)
endif()
