# cspz_sampler: evaluates a robot model over a grid on a thread pool, streaming blocks in order,
# and samples a robot straight into a map file.
cspz_module(cspz_sampler SOURCES sample_space.cpp sample_in_memory.cpp sampling_tiling.cpp sampled_map.cpp
            PUBLIC cspz_robot cspz_mapfile Threads::Threads)
