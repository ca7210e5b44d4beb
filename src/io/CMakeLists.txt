# cspz_io: random-access files (memory, mmap) and atomic writes (temp file renamed into place).
add_library(cspz_io STATIC memory_file.cpp posix_file.cpp atomic_file_writer.cpp temp_file.cpp)
target_link_libraries(cspz_io PUBLIC cspz_core)
target_link_libraries(cspz_all INTERFACE cspz_io)
