cspz_add_test(reader_block_cache_test SOURCES block_cache_test.cpp)
cspz_add_test(reader_test SOURCES reader_test.cpp)
# Its own executable: it replaces the global operator new.
cspz_add_test(reader_no_alloc_test SOURCES no_alloc_test.cpp)
cspz_add_test(reader_query_cli_test SOURCES query_cli_test.cpp LIBS nlohmann_json::nlohmann_json)
add_dependencies(reader_query_cli_test cspz)
cspz_add_test(reader_dct_test SOURCES dct_reader_test.cpp)
