# Benchmarks: every bench/*.cpp becomes its own executable cspz_<file name>, linked with the
# whole library and Google Benchmark (a file defines main itself, e.g. with BENCHMARK_MAIN()).
find_package(benchmark REQUIRED)
file(GLOB cspz_bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(src ${cspz_bench_sources})
  get_filename_component(name ${src} NAME_WE)
  add_executable(cspz_${name} ${src})
  target_link_libraries(cspz_${name} PRIVATE cspz_all benchmark::benchmark Threads::Threads)
endforeach()
