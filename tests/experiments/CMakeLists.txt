find_package(zfp CONFIG REQUIRED)
cspz_add_test(experiments_metrics_test SOURCES metrics_test.cpp)
# zfp: the zfp section's rows are checked against zfp run here.
cspz_add_test(experiments_paper_test SOURCES paper_runner_test.cpp LIBS zfp::zfp)
cspz_add_test(experiments_motion_test SOURCES motion_test.cpp)
