# cspz_mapfile: whole .cspz map files (include/cspz/map_file.h): field codec, mask scheme and
# metadata assembled in one place, from a space in memory or a robot sampled as a stream.
add_library(cspz_mapfile STATIC map_file.cpp)
target_link_libraries(cspz_mapfile PUBLIC cspz_core cspz_container cspz_codec cspz_mask cspz_sampler cspz_robot
                      nlohmann_json::nlohmann_json)
target_link_libraries(cspz_all INTERFACE cspz_mapfile)
