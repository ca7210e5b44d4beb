cspz_add_test(mapfile_test SOURCES map_file_test.cpp)
