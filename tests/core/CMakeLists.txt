cspz_add_test(core_test SOURCES grid_test.cpp name_table_test.cpp status_test.cpp)
cspz_add_test(field_test SOURCES field_test.cpp)
