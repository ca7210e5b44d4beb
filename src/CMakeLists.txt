# The library, in three layers, each depending only on those before it (doc/design.md):
#
#   cspz           the core: grid, io, entropy coding, fills, field codecs, mask coders,
#                  container, codec registry, map files, reader, raw files (HDF5, .npy);
#                  no robotics package and no benchmark peer
#   cspz_c         the C API of cspz.h over the reader, for embedded planners
#   cspz_robotics  robot models, scenes, the sampler, planners and the analytic mask's oracle
#
# Each folder is one module and builds one static library (cspz_<module>); cspz and
# cspz_robotics are the modules of their layer together. src/ is on the in-tree include path
# so that modules and tests reach internal headers as "module/header.h"; those live in
# namespace cspz::detail and are not installed.

# cspz_module(NAME SOURCES... [PUBLIC libs...] [PRIVATE libs...]): one module's library.
function(cspz_module name)
  cmake_parse_arguments(M "" "" "SOURCES;PUBLIC;PRIVATE" ${ARGN})
  add_library(${name} STATIC ${M_SOURCES})
  target_link_libraries(${name} PUBLIC ${M_PUBLIC} PRIVATE ${M_PRIVATE})
  set_property(GLOBAL APPEND PROPERTY CSPZ_INSTALLED_TARGETS ${name})
endfunction()

# cspz_hot_sources(FILES...): the library's inner loops, where the tests spend their time (Eigen's
# SVDs, the mask coder's walk): the sanitizer build, unoptimised elsewhere so that it compiles
# fast, optimises these a little (at -O0 they run the tests about ten times slower).
function(cspz_hot_sources)
  if(CSPZ_SANITIZE)
    set_property(SOURCE ${ARGN} APPEND PROPERTY COMPILE_OPTIONS -O1)
  endif()
endfunction()

# Header-only libraries that only internal headers include: in-tree users see them, the
# installed package does not ask for them.
set(CSPZ_JSON $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>)

# The core, from the bottom up.
foreach(module core io entropy fill container codec mask registry mapfile reader rawio)
  add_subdirectory(${module})
endforeach()
add_library(cspz INTERFACE)
target_link_libraries(cspz INTERFACE cspz_core cspz_io cspz_entropy cspz_fill cspz_container cspz_codec cspz_mask
                                     cspz_registry cspz_mapfile cspz_reader cspz_rawio)
set_property(GLOBAL APPEND PROPERTY CSPZ_INSTALLED_TARGETS cspz)

add_subdirectory(capi)

if(CSPZ_BUILD_ROBOTICS)
  foreach(module robot sampler planner)
    add_subdirectory(${module})
  endforeach()
  add_library(cspz_robotics INTERFACE)
  target_link_libraries(cspz_robotics INTERFACE cspz cspz_robot cspz_sampler cspz_planner)
  set_target_properties(cspz_robotics PROPERTIES EXPORT_NAME robotics)
  set_property(GLOBAL APPEND PROPERTY CSPZ_INSTALLED_TARGETS cspz_robotics)
endif()
