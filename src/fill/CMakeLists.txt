# cspz_fill: values for the forbidden voxels of mixed blocks, before the block DCT.
add_library(cspz_fill STATIC fill.cpp block_stencil.cpp mean_fill.cpp neighbour_fill.cpp harmonic_fill.cpp
            biharmonic_fill.cpp conjugate_gradients.cpp)
target_link_libraries(cspz_fill PUBLIC cspz_core)
target_link_libraries(cspz_all INTERFACE cspz_fill)
