# cspz_codec: the n-dimensional block DCT field codec (transform, quantiser, entropy coder,
# rate control, sparse evaluation) and the compress API of include/cspz/compressor.h.
file(GLOB codec_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(cspz_codec STATIC ${codec_sources})
target_link_libraries(cspz_codec PUBLIC cspz_core cspz_entropy PRIVATE nlohmann_json::nlohmann_json)
target_link_libraries(cspz_all INTERFACE cspz_codec)
# The transform and the entropy coder are the decoder's hot loops.
target_compile_options(cspz_codec PRIVATE $<$<NOT:$<CONFIG:Debug>>:-O3>)
