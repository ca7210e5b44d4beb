cspz_add_test(sampler_test SOURCES sampler_test.cpp)
cspz_add_test(sample_cli_test SOURCES sample_cli_test.cpp)
add_dependencies(sample_cli_test cspz_tool)
