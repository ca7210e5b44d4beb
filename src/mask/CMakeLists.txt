# cspz_mask: the forbidden-mask codec (lossless, conservative, hull, analytic schemes).
add_library(cspz_mask STATIC
  base64.cpp coarse_block.cpp coded_mask_scheme.cpp context_prior.cpp context_search.cpp mask_codec.cpp
  mask_codec_entries.cpp mask_context_model.cpp mixed_block_coder.cpp mixed_block_context.cpp mixed_block_predictor.cpp prior_table_coder.cpp
  analytic_mask_scheme.cpp
  convex_hull.cpp hull_mask_scheme.cpp)
pkg_check_modules(CSPZ_QHULL REQUIRED IMPORTED_TARGET qhull_r)
target_link_libraries(cspz_mask PUBLIC cspz_core cspz_entropy cspz_robot nlohmann_json::nlohmann_json PRIVATE PkgConfig::CSPZ_QHULL)
target_link_libraries(cspz_all INTERFACE cspz_mask)

# The peer compressors bench/mask_bench.cpp measures the mask codec against (zstd, xz, CRoaring).
# The benchmarks link cspz_all only, so the peers reach them through it.
pkg_check_modules(CSPZ_MASK_PEERS REQUIRED IMPORTED_TARGET libzstd liblzma)
find_package(roaring REQUIRED)
add_library(cspz_mask_peers INTERFACE)
target_link_libraries(cspz_mask_peers INTERFACE PkgConfig::CSPZ_MASK_PEERS roaring::roaring)
target_link_libraries(cspz_all INTERFACE cspz_mask_peers)
