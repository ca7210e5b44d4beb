# cspz_rawio: raw spaces on disk, the HDF5 layout of DESIGN.md §3 and .npy.
find_package(HDF5 REQUIRED COMPONENTS C)
add_library(cspz_rawio STATIC hdf5_util.cpp raw_writer.cpp raw_reader.cpp raw_space.cpp npy_format.cpp npy_space.cpp
  space_check.cpp)
target_include_directories(cspz_rawio PRIVATE ${HDF5_INCLUDE_DIRS})
target_compile_definitions(cspz_rawio PRIVATE ${HDF5_DEFINITIONS})
target_link_libraries(cspz_rawio PUBLIC cspz_core cspz_io cspz_container PRIVATE ${HDF5_LIBRARIES})
target_link_libraries(cspz_all INTERFACE cspz_rawio)
