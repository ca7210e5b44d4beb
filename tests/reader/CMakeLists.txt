# The reader's tests that need only the reader and what it links (not cspz_all), so that the
# ThreadSanitizer build of scripts/test.sh --tsan compiles no more of the project than they use.
function(cspz_add_reader_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE cspz_reader GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE CSPZ_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()
cspz_add_reader_test(reader_block_cache_test block_cache_test.cpp)
cspz_add_reader_test(reader_test reader_test.cpp)
cspz_add_reader_test(reader_dct_test dct_reader_test.cpp)
cspz_add_reader_test(reader_tt_test tt_reader_test.cpp)
cspz_add_reader_test(reader_resident_mask_test resident_mask_test.cpp)
# Its own executable: it replaces the global operator new.
cspz_add_test(reader_no_alloc_test SOURCES no_alloc_test.cpp)
cspz_add_test(reader_query_cli_test SOURCES query_cli_test.cpp LIBS nlohmann_json::nlohmann_json)
add_dependencies(reader_query_cli_test cspz_tool)
# Samples a robot's map: cspz_all.
cspz_add_test(reader_every_path_test SOURCES every_read_path_test.cpp)
target_include_directories(reader_every_path_test PRIVATE ${PROJECT_SOURCE_DIR}/tests)
