# cspz_container: the .cspz file (doc/format.md) and the codec registry that gives blocks meaning.
add_library(cspz_container STATIC
  format.cpp json_fields.cpp metadata.cpp container_writer.cpp container_reader.cpp
  codec_registry.cpp raw_codec.cpp box_decoder.cpp raw_pack.cpp)
target_link_libraries(cspz_container PUBLIC cspz_core cspz_io nlohmann_json::nlohmann_json PRIVATE xxhash)
target_compile_definitions(cspz_container PRIVATE CSPZ_VERSION="${CSPZ_VERSION}")
target_link_libraries(cspz_all INTERFACE cspz_container)
# The registry (codec_registry.cpp) names the decoders of the codec and mask modules; targets
# defined later in the configure are resolved when CMake generates, and CMake repeats static
# libraries that depend on each other on the link line.
target_link_libraries(cspz_container PUBLIC cspz_codec cspz_mask)
