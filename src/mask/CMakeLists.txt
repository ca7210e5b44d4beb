# cspz_mask: the forbidden-mask codec (lossless, conservative, hull, analytic schemes).
add_library(cspz_mask STATIC
  base64.cpp coarse_block.cpp coded_mask_scheme.cpp context_prior.cpp context_search.cpp mask_codec.cpp
  mask_context_model.cpp mixed_block_coder.cpp mixed_block_context.cpp)
target_link_libraries(cspz_mask PUBLIC cspz_core cspz_entropy nlohmann_json::nlohmann_json)
target_link_libraries(cspz_all INTERFACE cspz_mask)
