# cspz_codec: the n-dimensional block DCT field codec (transform, quantiser, entropy coder,
# rate control, sparse evaluation) and the compress API of include/cspz/compressor.h.
file(GLOB codec_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(cspz_codec STATIC ${codec_sources})
target_link_libraries(cspz_codec PUBLIC cspz_core cspz_entropy cspz_fill nlohmann_json::nlohmann_json)
target_link_libraries(cspz_all INTERFACE cspz_codec)
# The transform and the entropy coder are the decoder's hot loops.
target_compile_options(cspz_codec PRIVATE $<$<NOT:$<CONFIG:Debug>>:-O3>)
# bench/codec_vs_zfp.cpp measures against zfp and zstd, bench/dct_vs_fftw.cpp against FFTW; bench/CMakeLists.txt links every
# benchmark with the library only, so the peers are added here once that target exists.
function(cspz_codec_link_bench_peers)
  if(TARGET cspz_codec_vs_zfp)
    find_package(zfp CONFIG REQUIRED)
    pkg_check_modules(CODEC_BENCH_ZSTD REQUIRED IMPORTED_TARGET libzstd)
    target_link_libraries(cspz_codec_vs_zfp PRIVATE zfp::zfp PkgConfig::CODEC_BENCH_ZSTD)
  endif()
  if(TARGET cspz_dct_vs_fftw)
    pkg_check_modules(CODEC_BENCH_FFTW REQUIRED IMPORTED_TARGET fftw3f)
    target_link_libraries(cspz_dct_vs_fftw PRIVATE PkgConfig::CODEC_BENCH_FFTW)
  endif()
endfunction()
cmake_language(DEFER DIRECTORY ${PROJECT_SOURCE_DIR} CALL cspz_codec_link_bench_peers)
