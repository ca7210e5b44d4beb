# cspz_core: status, grid, the in-memory sampled space: what every module uses.
add_library(cspz_core STATIC status.cpp grid.cpp field.cpp)
# src/ is on the include path so that modules and tests reach internal headers as
# "module/header.h"; those live in namespace cspz::detail.
target_include_directories(cspz_core PUBLIC ${PROJECT_SOURCE_DIR}/include ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(cspz_core PUBLIC Threads::Threads)
target_link_libraries(cspz_all INTERFACE cspz_core)
