# cspz_io: random-access files (memory, mmap) and atomic writes (temp file renamed into place).
cspz_module(cspz_io SOURCES memory_file.cpp posix_file.cpp atomic_file_writer.cpp temp_file.cpp PUBLIC cspz_core)
