# A project outside the cspz tree that uses an installed cspz through find_package, as a user's
# would. tests/package/run_package_test.sh configures, builds and runs it.
cmake_minimum_required(VERSION 3.25)
project(cspz_consumer LANGUAGES C CXX)
set(CMAKE_CXX_STANDARD 20)
option(EXPECT_ROBOTICS "The installed cspz was built with CSPZ_BUILD_ROBOTICS" ON)

find_package(cspz 0.1 REQUIRED)

# C++: write a map through the core, read it back.
add_executable(write_and_read write_and_read.cpp)
target_link_libraries(write_and_read PRIVATE cspz::cspz)

# C: the file through the C API alone.
add_executable(read_c read_c.c)
target_link_libraries(read_c PRIVATE cspz::cspz_c m)
set_target_properties(read_c PROPERTIES LINKER_LANGUAGE CXX)

if(EXPECT_ROBOTICS)
  if(NOT TARGET cspz::robotics)
    message(FATAL_ERROR "cspz::robotics is missing from a package built with robotics")
  endif()
  add_executable(robot_map robot_map.cpp)
  target_link_libraries(robot_map PRIVATE cspz::robotics)
elseif(TARGET cspz::robotics OR cspz_ROBOTICS_FOUND)
  message(FATAL_ERROR "a package built without robotics exports cspz::robotics")
endif()
