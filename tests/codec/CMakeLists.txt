pkg_check_modules(CODEC_TEST_FFTW REQUIRED IMPORTED_TARGET fftw3 fftw3f)
cspz_add_test(codec_dct_test SOURCES dct_test.cpp LIBS PkgConfig::CODEC_TEST_FFTW)
cspz_add_test(codec_block_test SOURCES block_codec_test.cpp)
cspz_add_test(codec_compress_test SOURCES compress_test.cpp)
