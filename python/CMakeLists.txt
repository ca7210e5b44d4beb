# The Python module cspz (doc/python.md): the public API of the core and robotics libraries over
# numpy arrays. One file a concept:
#   module.cpp    the module's definition (and install_robot_models at import)
#   errors.*      a Status as a Python exception
#   arrays.*      axes, grids and spaces between numpy and the library
#   map.cpp       cspz.open and Map: the region-of-interest reader
#   compress.cpp  cspz.compress: numpy arrays into a .cspz file
#   sample.cpp    cspz.sample and cspz.sample_urdf: a robot's space into numpy arrays
# `cmake --install BUILD --component python` puts it into CSPZ_PYTHON_INSTALL_DIR (cmake/python.cmake);
# a plain `cmake --install` leaves it out, so an install into a prefix writes nothing outside it.
pybind11_add_module(cspz_python module.cpp errors.cpp arrays.cpp map.cpp compress.cpp sample.cpp)
set_target_properties(cspz_python PROPERTIES OUTPUT_NAME cspz)
target_link_libraries(cspz_python PRIVATE cspz cspz_robotics)
install(TARGETS cspz_python LIBRARY DESTINATION ${CSPZ_PYTHON_INSTALL_DIR} COMPONENT python EXCLUDE_FROM_ALL)
