# The Python module's tests (pytest), one CTest test a file, on the module of this build and the
# cspz tool (CSPZ_TOOL), with the Python the module is built for.
if(CSPZ_BUILD_PYTHON)
  file(GLOB cspz_python_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.py)
  foreach(test ${cspz_python_tests})
    get_filename_component(name ${test} NAME_WE)
    add_test(NAME python_${name} COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${test})
    set_tests_properties(
      python_${name}
      PROPERTIES ENVIRONMENT
                 "PYTHONPATH=$<TARGET_FILE_DIR:cspz_python>;CSPZ_TOOL=$<TARGET_FILE:cspz_tool>;CSPZ_SOURCE_DIR=${PROJECT_SOURCE_DIR};CSPZ_BUILD_DIR=${PROJECT_BINARY_DIR};MPLBACKEND=Agg"
                 TIMEOUT 300)
  endforeach()
endif()
