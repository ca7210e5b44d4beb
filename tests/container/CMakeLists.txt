cspz_add_test(file_test SOURCES file_test.cpp)
cspz_add_test(container_test SOURCES container_test.cpp LIBS xxhash)
cspz_add_test(codec_test SOURCES codec_test.cpp)
cspz_add_test(corruption_test SOURCES corruption_test.cpp)
