# cspz_robot: robot models (the built-in inchworm; URDF chains through KDL and FCL) and scenes.
pkg_check_modules(URDFDOM REQUIRED IMPORTED_TARGET urdfdom)
pkg_check_modules(KDL REQUIRED IMPORTED_TARGET orocos-kdl)
pkg_check_modules(FCL REQUIRED IMPORTED_TARGET fcl)
add_library(cspz_robot STATIC
  field_kind.cpp scene.cpp robot_model.cpp
  inchworm_chain.cpp inchworm_model.cpp inchworm_urdf.cpp
  urdf_chain.cpp urdf_collision_plan.cpp urdf_evaluator.cpp urdf_model.cpp)
target_link_libraries(cspz_robot PUBLIC cspz_core nlohmann_json::nlohmann_json
                      PRIVATE cspz_json_fields PkgConfig::URDFDOM PkgConfig::KDL PkgConfig::FCL)
target_link_libraries(cspz_all INTERFACE cspz_robot)
