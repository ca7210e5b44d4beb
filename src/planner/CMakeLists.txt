# cspz_planner: the roadmap, grid and OMPL planners over a SpaceView.
find_package(ompl 1.5 REQUIRED)
# OMPL's config also lists the Boost libraries it was built with, some of which Debian ships
# without their development symlinks; libompl.so names them itself, so link libompl alone.
find_library(CSPZ_OMPL_LIBRARY NAMES ompl REQUIRED)
cspz_module(cspz_planner SOURCES
  neighbourhood.cpp local_planner.cpp endpoints.cpp path_measure.cpp anchors.cpp roadmap.cpp
  roadmap_comparison.cpp grid_planner.cpp ompl_adapter.cpp ompl_planner.cpp climbing_task.cpp
  inchworm_task.cpp
  PUBLIC cspz_core PRIVATE cspz_robot ${CSPZ_JSON} ${CSPZ_OMPL_LIBRARY})
target_include_directories(cspz_planner SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
