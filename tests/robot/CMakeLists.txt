cspz_add_test(inchworm_test SOURCES inchworm_torque_test.cpp inchworm_collision_test.cpp scene_test.cpp)
cspz_add_test(urdf_test SOURCES urdf_inchworm_test.cpp urdf_arm_test.cpp)
find_package(Eigen3 REQUIRED NO_MODULE)
target_link_libraries(urdf_test PRIVATE Eigen3::Eigen)
pkg_check_modules(CSPZ_TEST_FCL REQUIRED IMPORTED_TARGET fcl)
cspz_add_test(srdf_test SOURCES srdf_test.cpp srdf_cli_test.cpp LIBS Eigen3::Eigen PkgConfig::CSPZ_TEST_FCL
              nlohmann_json::nlohmann_json)
add_dependencies(srdf_test cspz_tool)
