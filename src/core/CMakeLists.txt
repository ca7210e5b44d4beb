# cspz_core: status, grid and the other pieces every module uses.
add_library(cspz_core STATIC status.cpp grid.cpp)
target_include_directories(cspz_core PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(cspz_core PUBLIC Threads::Threads)
target_link_libraries(cspz_all INTERFACE cspz_core)
