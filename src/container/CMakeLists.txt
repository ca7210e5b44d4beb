# cspz_container: the .cspz file (doc/format.md) and the codec registry that gives blocks meaning.
add_library(cspz_container STATIC
  format.cpp metadata.cpp container_writer.cpp container_reader.cpp
  codec_registry.cpp raw_codec.cpp box_decoder.cpp raw_pack.cpp)
target_link_libraries(cspz_container PUBLIC cspz_core cspz_io cspz_json_fields nlohmann_json::nlohmann_json
                      PRIVATE xxhash)
target_compile_definitions(cspz_container PRIVATE CSPZ_VERSION="${CSPZ_VERSION}")
target_link_libraries(cspz_all INTERFACE cspz_container)
# The registry (codec_registry.cpp) names the decoders of the codec and mask modules; targets
# defined later in the configure are resolved when CMake generates, and CMake repeats static
# libraries that depend on each other on the link line.
target_link_libraries(cspz_container PUBLIC cspz_codec cspz_mask)

# cspz_json_fields: typed fields read out of JSON with clear errors (json_fields.h), for the
# metadata here and for the robot module's scene and model documents. A target of its own because
# cspz_robot sits below cspz_container (cspz_mask's analytic scheme links cspz_robot): linking all
# of cspz_container into cspz_robot would make the two depend on each other.
add_library(cspz_json_fields STATIC json_fields.cpp)
target_link_libraries(cspz_json_fields PUBLIC cspz_core nlohmann_json::nlohmann_json)
target_link_libraries(cspz_all INTERFACE cspz_json_fields)
