# cspz_mapfile: whole .cspz map files (include/cspz/map_file.h): field codec, mask scheme and
# metadata assembled in one place.
cspz_module(cspz_mapfile SOURCES map_file.cpp PUBLIC cspz_registry)
