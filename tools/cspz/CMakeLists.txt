# The command-line tool: main.cpp plus one file per subcommand, each registering itself.
file(GLOB cspz_tool_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(cspz ${cspz_tool_sources})
target_link_libraries(cspz PRIVATE cspz_all CLI11::CLI11 fmt::fmt nlohmann_json::nlohmann_json)
target_compile_definitions(cspz PRIVATE CSPZ_VERSION="${CSPZ_VERSION}")
