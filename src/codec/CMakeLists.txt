# cspz_codec: the n-dimensional block DCT field codec (transform, quantiser, entropy coder,
# rate control, sparse evaluation) and the compress API of include/cspz/compressor.h.
file(GLOB codec_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
cspz_module(cspz_codec SOURCES ${codec_sources} PUBLIC cspz_container cspz_entropy cspz_fill ${CSPZ_JSON})
# The transform and the entropy coder are the decoder's hot loops.
target_compile_options(cspz_codec PRIVATE $<$<NOT:$<CONFIG:Debug>>:-O3>)
