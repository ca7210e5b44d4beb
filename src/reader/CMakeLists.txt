# cspz_reader: the region-of-interest reader over a .cspz file and its block cache.
cspz_module(cspz_reader SOURCES block_cache.cpp decode_scratch_pool.cpp resident_tiles.cpp section_caches.cpp reader.cpp PUBLIC cspz_registry)
