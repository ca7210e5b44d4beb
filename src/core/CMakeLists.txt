# cspz_core: status, grid, the in-memory sampled space: what every module uses.
cspz_module(cspz_core SOURCES status.cpp grid.cpp field.cpp PUBLIC Threads::Threads)
target_include_directories(cspz_core PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
                                            $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src> $<INSTALL_INTERFACE:include>)
