find_package(HDF5 REQUIRED COMPONENTS C)
cspz_add_test(rawio_test SOURCES hdf5_test.cpp npy_test.cpp reader_process_test.cpp LIBS ${HDF5_LIBRARIES})
target_include_directories(rawio_test PRIVATE ${HDF5_INCLUDE_DIRS})
