cmake_minimum_required(VERSION 3.25)
project(cspz VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_C_STANDARD 99)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()
# No fused multiply-add where the source has a multiply and an add: the encoder verifies the
# values that the decoder's own float operations give, which every read path then serves
# (doc/codec.md, "One guarantee on every path"). GCC's ISO mode already does so; clang fuses
# within an expression by default.
add_compile_options(-ffp-contract=off)

# What to build. The core library is always built; doc/design.md says what each part holds.
include(CMakeDependentOption)
option(CSPZ_FUZZ "Build the libFuzzer targets of tests/fuzz alone (clang; doc/fuzzing.md)" OFF)
option(CSPZ_BUILD_ROBOTICS "Build cspz_robotics: robot models (URDF via urdfdom, KDL, FCL), sampler, planners (OMPL)" ON)
cmake_dependent_option(CSPZ_BUILD_TOOLS "Build the cspz command-line tool and the paper's experiments" ON
                       "CSPZ_BUILD_ROBOTICS;NOT CSPZ_FUZZ" OFF)
cmake_dependent_option(CSPZ_BUILD_TESTS "Build the tests (they run the command-line tool)" ${PROJECT_IS_TOP_LEVEL}
                       "CSPZ_BUILD_TOOLS" OFF)
cmake_dependent_option(CSPZ_BUILD_BENCH "Build the benchmarks and their peer compressors" ${PROJECT_IS_TOP_LEVEL}
                       "CSPZ_BUILD_TOOLS" OFF)
option(CSPZ_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
# The Python module (python/): built by default when pybind11 and the Python it is built for are
# found (scripts/install-deps.sh installs them), never by default under the sanitizers (an
# instrumented module needs their runtime preloaded into python3).
set(cspz_python_default OFF)
if(PROJECT_IS_TOP_LEVEL AND CSPZ_BUILD_ROBOTICS AND NOT CSPZ_SANITIZE)
  include(cmake/python.cmake)
  set(cspz_python_default ${pybind11_FOUND})
endif()
cmake_dependent_option(CSPZ_BUILD_PYTHON "Build the Python module cspz (pybind11, numpy)" ${cspz_python_default}
                       "CSPZ_BUILD_ROBOTICS" OFF)

if(CSPZ_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "CSPZ_FUZZ needs clang (libFuzzer): CC=clang-14 CXX=clang++-14, or scripts/fuzz.sh")
  endif()
  # Coverage for libFuzzer in every library; the targets link libFuzzer (tests/fuzz).
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
if(CSPZ_SANITIZE OR CSPZ_FUZZ)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
add_compile_options(-Wall -Wextra -Wno-unused-parameter)
# LLVM's linker, when installed (scripts/install-deps.sh installs lld): about three times faster
# than GNU ld on the tests' and the tool's links, which the sanitizer builds make large.
if(PROJECT_IS_TOP_LEVEL AND CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  find_program(CSPZ_LLD ld.lld)
  if(CSPZ_LLD)
    add_link_options(-fuse-ld=lld)
  endif()
endif()

if(CSPZ_BUILD_PYTHON)
  # The module is a shared object that links the static libraries.
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
endif()

set(CSPZ_VERSION "${PROJECT_VERSION}")
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
find_package(nlohmann_json REQUIRED)

# The libraries: cspz (the core), cspz_c (the C API), cspz_robotics; src/CMakeLists.txt.
add_subdirectory(src)
include(cmake/install.cmake)

# Applications, outside the library: the tool, the paper's experiments, benchmarks and peers.
if(CSPZ_BUILD_TOOLS OR CSPZ_BUILD_BENCH)
  find_package(fmt REQUIRED)
  find_package(CLI11 REQUIRED)
  add_subdirectory(bench/peers)
  add_subdirectory(experiments)
  add_subdirectory(tools/cspz)
  # Everything in-tree at once, for the tests and the benchmarks.
  add_library(cspz_all INTERFACE)
  target_link_libraries(cspz_all INTERFACE cspz cspz_c cspz_robotics cspz_experiments cspz_peers)
endif()

if(CSPZ_BUILD_PYTHON)
  include(cmake/python.cmake)
  if(NOT pybind11_FOUND)
    message(FATAL_ERROR "CSPZ_BUILD_PYTHON needs pybind11 (pybind11-dev, python3-pybind11) and ${Python_EXECUTABLE} "
                        "with its headers (python3-dev); scripts/install-deps.sh installs them")
  endif()
  add_subdirectory(python)
endif()

if(CSPZ_BUILD_TESTS)
  find_package(GTest REQUIRED)
  include(GoogleTest)
  enable_testing()
  # cspz_add_test(NAME SOURCES... [LIBS ...]): a GoogleTest executable registered with CTest.
  function(cspz_add_test name)
    cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
    add_executable(${name} ${T_SOURCES})
    target_link_libraries(${name} PRIVATE cspz_all GTest::gtest GTest::gtest_main ${T_LIBS})
    target_compile_definitions(${name} PRIVATE CSPZ_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                               CSPZ_TOOL="$<TARGET_FILE:cspz_tool>")
    # Under the sanitizers, the system libraries' own leaks (tests/fuzz/lsan.supp: urdfdom's on a
    # cyclic URDF, libhdf5's on a damaged file) are not cspz's.
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
                         PROPERTIES TIMEOUT 600 ENVIRONMENT
                                    "LSAN_OPTIONS=suppressions=${PROJECT_SOURCE_DIR}/tests/fuzz/lsan.supp")
  endfunction()
  file(GLOB cspz_test_dirs CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tests/*/CMakeLists.txt)
  foreach(m ${cspz_test_dirs})
    get_filename_component(dir ${m} DIRECTORY)
    add_subdirectory(${dir})
  endforeach()
  add_subdirectory(bench/peers/tests)
endif()

if(CSPZ_BUILD_BENCH)
  add_subdirectory(bench)
endif()

if(CSPZ_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
