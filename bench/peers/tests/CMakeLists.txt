find_package(zfp CONFIG REQUIRED)
cspz_add_test(zfp_peer_test SOURCES zfp_peer_test.cpp LIBS zfp::zfp)
