# cspz_capi: the C API of include/cspz/cspz.h, for embedded planners.
add_library(cspz_capi STATIC cspz_capi.cpp)
target_link_libraries(cspz_capi PUBLIC cspz_reader)
target_link_libraries(cspz_all INTERFACE cspz_capi)
