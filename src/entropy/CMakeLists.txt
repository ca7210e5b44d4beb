# cspz_entropy: the adaptive binary range coder shared by the field and mask codecs, and the
# logistic mixer of the mask codec.
cspz_module(cspz_entropy SOURCES binary_range_coder.cpp PUBLIC cspz_core)
