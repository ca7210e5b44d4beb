find_package(Eigen3 3.3 REQUIRED NO_MODULE)
cspz_add_test(fill_test SOURCES fill_test.cpp fill_reference.cpp LIBS Eigen3::Eigen)

# A measurement for BENCHMARKS.md ("## Fill"), built but not run by CTest.
pkg_check_modules(FFTW3 REQUIRED IMPORTED_TARGET fftw3)
add_executable(fill_measure fill_measure.cpp)
target_link_libraries(fill_measure PRIVATE cspz_all PkgConfig::FFTW3)
