# cspz_rawio: raw spaces on disk, the HDF5 layout of doc/design.md and .npy.
find_package(HDF5 REQUIRED COMPONENTS C)
cspz_module(cspz_rawio SOURCES hdf5_util.cpp raw_writer.cpp hdf5_raw_file.cpp reader_process.cpp raw_reader.cpp raw_space.cpp npy_format.cpp npy_space.cpp
            space_check.cpp PUBLIC cspz_container PRIVATE ${HDF5_LIBRARIES})
target_include_directories(cspz_rawio PRIVATE ${HDF5_INCLUDE_DIRS})
target_compile_definitions(cspz_rawio PRIVATE ${HDF5_DEFINITIONS})
