# The installed package from outside the tree (run_package_test.sh): with robotics, and the
# core alone built without the robotics packages. Not in the sanitizer builds (the consumers are
# plain builds). It builds the core a second time, the longest test by far: its cost starts it
# first, so that the other tests run beside it.
if(NOT CSPZ_SANITIZE)
  add_test(NAME package_consumer
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_package_test.sh ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}
                   ${CMAKE_CURRENT_BINARY_DIR}/work)
  set_tests_properties(package_consumer PROPERTIES COST 10000 TIMEOUT 1200)
endif()
