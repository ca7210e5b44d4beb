# Benchmarks: every bench/*.cpp becomes its own executable cspz_<file name>, linked with the
# whole library and Google Benchmark (a file defines main itself, e.g. with BENCHMARK_MAIN()),
# and with the peers it measures against.
find_package(benchmark REQUIRED)
find_package(zfp CONFIG REQUIRED)
find_package(roaring REQUIRED)
pkg_check_modules(CSPZ_BENCH_PEERS REQUIRED IMPORTED_TARGET libzstd liblzma)
pkg_check_modules(CSPZ_BENCH_FFTW REQUIRED IMPORTED_TARGET fftw3f)
file(GLOB cspz_bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(src ${cspz_bench_sources})
  get_filename_component(name ${src} NAME_WE)
  add_executable(cspz_${name} ${src})
  target_link_libraries(cspz_${name} PRIVATE cspz_all benchmark::benchmark Threads::Threads)
endforeach()
target_link_libraries(cspz_codec_vs_zfp PRIVATE zfp::zfp PkgConfig::CSPZ_BENCH_PEERS)
target_link_libraries(cspz_mask_bench PRIVATE PkgConfig::CSPZ_BENCH_PEERS roaring::roaring)
target_link_libraries(cspz_dct_vs_fftw PRIVATE PkgConfig::CSPZ_BENCH_FFTW)
