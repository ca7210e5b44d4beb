# cspz_mask: the forbidden-mask codec (lossless, conservative, hull, analytic schemes). The hull
# scheme's encoder needs qhull; without it, encoding a hull mask is kUnsupported (decoding needs
# no qhull). The analytic scheme asks the installed ForbiddenOracle (cspz/forbidden_oracle.h).
pkg_check_modules(CSPZ_QHULL IMPORTED_TARGET qhull_r)
if(CSPZ_QHULL_FOUND)
  set(hull_builder convex_hull_qhull.cpp)
else()
  set(hull_builder convex_hull_unavailable.cpp)
endif()
cspz_module(cspz_mask SOURCES
  base64.cpp coarse_block.cpp mask_block_class.cpp coded_mask_scheme.cpp context_prior.cpp context_search.cpp mask_codec.cpp
  mask_codec_entries.cpp mask_context_model.cpp mixed_block_coder.cpp mixed_block_context.cpp mixed_block_predictor.cpp
  prior_table_coder.cpp mask_cells.cpp cell_records.cpp cell_tile_walk.cpp cell_tile_coder.cpp tile_directory.cpp tiled_mask_scheme.cpp analytic_mask_scheme.cpp
  forbidden_oracle.cpp hull_mask_scheme.cpp convex_hull.cpp
  ${hull_builder}
  PUBLIC cspz_container cspz_entropy ${CSPZ_JSON})
cspz_hot_sources(mixed_block_coder.cpp context_search.cpp mask_cells.cpp cell_records.cpp cell_tile_walk.cpp cell_tile_coder.cpp)
if(CSPZ_QHULL_FOUND)
  target_link_libraries(cspz_mask PRIVATE PkgConfig::CSPZ_QHULL)
endif()
set(CSPZ_WITH_QHULL ${CSPZ_QHULL_FOUND} CACHE INTERNAL "whether the hull mask scheme has qhull")
