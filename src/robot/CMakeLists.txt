# cspz_robot: robot models (the built-in inchworm; URDF chains through KDL and FCL, SRDF pairs
# through tinyxml, urdfdom's XML parser; mesh files through Assimp), scenes, and the robot models'
# ForbiddenOracle for analytic masks.
pkg_check_modules(CSPZ_URDFDOM REQUIRED IMPORTED_TARGET urdfdom)
pkg_check_modules(CSPZ_KDL REQUIRED IMPORTED_TARGET orocos-kdl)
pkg_check_modules(CSPZ_FCL REQUIRED IMPORTED_TARGET fcl)
pkg_check_modules(CSPZ_TINYXML REQUIRED IMPORTED_TARGET tinyxml)
pkg_check_modules(CSPZ_ASSIMP REQUIRED IMPORTED_TARGET assimp)
cspz_module(cspz_robot SOURCES
  collision_census.cpp field_kind.cpp scene.cpp robot_model.cpp robot_oracle.cpp
  inchworm_chain.cpp inchworm_model.cpp inchworm_urdf.cpp
  srdf.cpp urdf_capsules.cpp urdf_chain.cpp urdf_collision_plan.cpp urdf_evaluator.cpp urdf_files.cpp urdf_meshes.cpp urdf_model.cpp
  PUBLIC cspz_mask PRIVATE cspz_container ${CSPZ_JSON} PkgConfig::CSPZ_URDFDOM PkgConfig::CSPZ_KDL PkgConfig::CSPZ_FCL
  PkgConfig::CSPZ_TINYXML PkgConfig::CSPZ_ASSIMP)
