cspz_add_test(sampler_test SOURCES sampler_test.cpp)
