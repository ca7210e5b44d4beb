# The C API from C: a test written in C99 and compiled as C reads a file that a small C++
# program writes first (a CTest fixture).
add_executable(capi_write_fixture write_fixture.cpp)
target_include_directories(capi_write_fixture PRIVATE ${PROJECT_SOURCE_DIR}/tests/reader)
target_link_libraries(capi_write_fixture PRIVATE cspz_all)

add_executable(capi_test capi_test.c)
set_source_files_properties(capi_test.c PROPERTIES LANGUAGE C)
target_compile_options(capi_test PRIVATE -std=c99 -pedantic-errors)
target_compile_definitions(capi_test PRIVATE _POSIX_C_SOURCE=200112L)
target_link_libraries(capi_test PRIVATE cspz_c m)
set_target_properties(capi_test PROPERTIES LINKER_LANGUAGE CXX)

set(capi_fixture ${CMAKE_CURRENT_BINARY_DIR}/capi_fixture.cspz)
add_test(NAME capi_write_fixture COMMAND capi_write_fixture ${capi_fixture})
set_tests_properties(capi_write_fixture PROPERTIES FIXTURES_SETUP capi_file)
add_test(NAME capi_test COMMAND capi_test ${capi_fixture})
set_tests_properties(capi_test PROPERTIES FIXTURES_REQUIRED capi_file)

# The C API allocates nothing after cspz_open (its own executable: it replaces operator new).
cspz_add_test(capi_no_alloc_test SOURCES capi_no_alloc_test.cpp)
target_include_directories(capi_no_alloc_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/reader)

# No function of the C API throws, even when the heap runs out (its own executable: it replaces
# operator new).
cspz_add_test(capi_no_throw_test SOURCES capi_no_throw_test.cpp)
target_include_directories(capi_no_throw_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/reader)
