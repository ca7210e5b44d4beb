cspz_add_test(mask_test SOURCES mask_lossless_test.cpp mask_context_test.cpp)
