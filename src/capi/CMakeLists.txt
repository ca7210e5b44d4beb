# cspz_c: the C API of include/cspz/cspz.h, for embedded planners: the reader and nothing else.
cspz_module(cspz_c SOURCES cspz_capi.cpp PUBLIC cspz_reader)
