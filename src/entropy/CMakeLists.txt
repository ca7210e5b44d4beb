# cspz_entropy: the adaptive binary range coder shared by the field and mask codecs, and the
# logistic mixer of the mask codec.
add_library(cspz_entropy STATIC binary_range_coder.cpp)
target_link_libraries(cspz_entropy PUBLIC cspz_core)
target_link_libraries(cspz_all INTERFACE cspz_entropy)
