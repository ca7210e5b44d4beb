# Finds the Python the module is built for and pybind11 (sets pybind11_FOUND). The default is
# Debian's system Python, /usr/bin/python3, whose packages (python3-numpy, python3-pytest,
# python3-pybind11) install-deps.sh installs, rather than whatever python3 comes first on PATH;
# -DPython_EXECUTABLE=... picks another. CSPZ_PYTHON_INSTALL_DIR is that Python's site directory
# for platform modules (sysconfig's platlib: /usr/local/lib/python3.11/dist-packages on Debian 12).
include_guard(GLOBAL)
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python the cspz module is built for")
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(Python 3.9 COMPONENTS Interpreter Development.Module QUIET)
if(Python_FOUND)
  find_package(pybind11 2.10 CONFIG QUIET)
endif()
if(pybind11_FOUND AND NOT DEFINED CSPZ_PYTHON_INSTALL_DIR)
  execute_process(COMMAND ${Python_EXECUTABLE} -c "import sysconfig; print(sysconfig.get_path('platlib'))"
                  OUTPUT_VARIABLE cspz_platlib OUTPUT_STRIP_TRAILING_WHITESPACE COMMAND_ERROR_IS_FATAL ANY)
  set(CSPZ_PYTHON_INSTALL_DIR ${cspz_platlib} CACHE PATH "Where cmake --install --component python puts the module")
endif()
