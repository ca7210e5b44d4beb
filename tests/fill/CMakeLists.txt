find_package(Eigen3 3.3 REQUIRED NO_MODULE)
cspz_add_test(fill_test SOURCES fill_test.cpp fill_reference.cpp LIBS Eigen3::Eigen)
