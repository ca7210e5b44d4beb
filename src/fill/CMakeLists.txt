# cspz_fill: values for the forbidden voxels of mixed blocks, before the block DCT.
cspz_module(cspz_fill SOURCES fill.cpp block_stencil.cpp mean_fill.cpp neighbour_fill.cpp harmonic_fill.cpp
            biharmonic_fill.cpp conjugate_gradients.cpp PUBLIC cspz_core)
