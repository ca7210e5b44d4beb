# cspz_reader: the region-of-interest reader over a .cspz file, its block cache, and the C API.
add_library(cspz_reader STATIC block_cache.cpp decode_scratch_pool.cpp section_caches.cpp reader.cpp)
target_link_libraries(cspz_reader PUBLIC cspz_core cspz_container cspz_io)
target_link_libraries(cspz_all INTERFACE cspz_reader)
