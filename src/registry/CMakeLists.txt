# cspz_registry: the codec registry that maps a section's codec id to its decoder, above every
# codec; and what works on any file through it: decoding boxes or the whole space, packing raw.
cspz_module(cspz_registry SOURCES codec_registry.cpp box_decoder.cpp raw_pack.cpp PUBLIC cspz_codec cspz_mask)
