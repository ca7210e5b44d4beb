# cspz_peers: the peer compressors cspz measures itself against, run on cspz's own arrays (zfp,
# fixed-accuracy mode). Used by the paper experiment's zfp section and by the codec benchmark.
find_package(zfp CONFIG REQUIRED)
add_library(cspz_peers STATIC zfp_peer.cpp)
target_include_directories(cspz_peers PUBLIC ${PROJECT_SOURCE_DIR}/bench)
target_link_libraries(cspz_peers PUBLIC cspz PRIVATE zfp::zfp)
