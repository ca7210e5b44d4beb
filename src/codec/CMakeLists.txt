# cspz_codec: the field codecs: the n-dimensional block DCT (transform, quantiser, entropy coder,
# rate control, sparse evaluation; doc/codec.md), the tensor train (doc/tt.md), and the compress
# API of include/cspz/compressor.h.
file(GLOB codec_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
cspz_module(cspz_codec SOURCES ${codec_sources} PUBLIC cspz_container cspz_entropy cspz_fill ${CSPZ_JSON})
# The tt codec's SVDs and QRs (tt_decompose.cpp, tt_round.cpp, tt_cross.cpp).
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
target_link_libraries(cspz_codec PRIVATE $<BUILD_INTERFACE:Eigen3::Eigen>)
# Their Eigen instantiations stay inside the program: exported, they would take the place of
# the ones OMPL's shared library was built with (another build of the same inline functions, so
# memory allocated by one and freed by the other; AddressSanitizer caught it in cspz plan).
set_source_files_properties(tt_decompose.cpp tt_round.cpp tt_cross.cpp PROPERTIES COMPILE_OPTIONS
                            "-fvisibility=hidden;-fvisibility-inlines-hidden")
cspz_hot_sources(tt_decompose.cpp tt_round.cpp tt_cross.cpp tt_compress.cpp tt_encoder.cpp)
# The transform and the entropy coder are the decoder's hot loops.
target_compile_options(cspz_codec PRIVATE $<$<NOT:$<CONFIG:Debug>>:-O3>)
