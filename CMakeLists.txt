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

option(CSPZ_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
if(CSPZ_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
add_compile_options(-Wall -Wextra -Wno-unused-parameter)

set(CSPZ_VERSION "${PROJECT_VERSION}")
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(fmt REQUIRED)
find_package(CLI11 REQUIRED)
find_package(GTest REQUIRED)

enable_testing()

# Every library module (src/<module>) adds its target to this interface library, so that the
# tool and the tests link the whole of cspz without listing the modules.
add_library(cspz_all INTERFACE)

# cspz_add_test(NAME SOURCES... [LIBS ...]): a GoogleTest executable registered with CTest.
function(cspz_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE cspz_all GTest::gtest GTest::gtest_main ${T_LIBS})
  target_compile_definitions(${name} PRIVATE CSPZ_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             CSPZ_TOOL="$<TARGET_FILE:cspz>")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()
include(GoogleTest)

file(GLOB cspz_modules CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/*/CMakeLists.txt)
foreach(m ${cspz_modules})
  get_filename_component(dir ${m} DIRECTORY)
  add_subdirectory(${dir})
endforeach()

add_subdirectory(tools/cspz)

file(GLOB cspz_test_dirs CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tests/*/CMakeLists.txt)
foreach(m ${cspz_test_dirs})
  get_filename_component(dir ${m} DIRECTORY)
  add_subdirectory(${dir})
endforeach()

if(EXISTS ${PROJECT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()
