# `cmake --install`: the public headers, the libraries, and the package that lets a consumer
# write find_package(cspz) and link cspz::cspz (C++), cspz::cspz_c (the C API) or
# cspz::robotics. The module libraries each layer consists of are installed beside them.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

get_property(cspz_installed_targets GLOBAL PROPERTY CSPZ_INSTALLED_TARGETS)
install(TARGETS ${cspz_installed_targets} EXPORT cspzTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})

set(cspz_robotics_headers collision_census.h planner.h robot.h sampler.h scene.h srdf.h urdf_files.h urdf_meshes.h)
set(cspz_header_filter)
if(NOT CSPZ_BUILD_ROBOTICS)
  foreach(h ${cspz_robotics_headers})
    list(APPEND cspz_header_filter PATTERN ${h} EXCLUDE)
  endforeach()
endif()
install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/cspz DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} ${cspz_header_filter})

set(cspz_config_dir ${CMAKE_INSTALL_LIBDIR}/cmake/cspz)
install(EXPORT cspzTargets NAMESPACE cspz:: DESTINATION ${cspz_config_dir})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/cspzConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/cspzConfig.cmake INSTALL_DESTINATION ${cspz_config_dir})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/cspzConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/cspzConfig.cmake ${PROJECT_BINARY_DIR}/cspzConfigVersion.cmake
        DESTINATION ${cspz_config_dir})
