find_package(HDF5 REQUIRED COMPONENTS C)
cspz_add_test(cli_test SOURCES cli_test.cpp LIBS ${HDF5_LIBRARIES})
target_include_directories(cli_test PRIVATE ${HDF5_INCLUDE_DIRS})
add_dependencies(cli_test cspz)
