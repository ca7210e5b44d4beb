# cspz_robot: robot models (the built-in inchworm; URDF chains through KDL and FCL) and scenes.
add_library(cspz_robot STATIC
  field_kind.cpp json_fields.cpp scene.cpp robot_model.cpp
  inchworm_chain.cpp inchworm_model.cpp)
target_link_libraries(cspz_robot PUBLIC cspz_core nlohmann_json::nlohmann_json)
target_link_libraries(cspz_all INTERFACE cspz_robot)
