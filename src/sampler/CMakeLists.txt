# cspz_sampler: evaluates a robot model over a grid on a thread pool, streaming blocks in order.
add_library(cspz_sampler STATIC sample_space.cpp sample_in_memory.cpp sampling_tiling.cpp)
target_link_libraries(cspz_sampler PUBLIC cspz_core cspz_robot Threads::Threads)
target_link_libraries(cspz_all INTERFACE cspz_sampler)
