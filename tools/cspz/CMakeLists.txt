# The command-line tool `cspz`: main.cpp plus one file per subcommand, each registering itself.
# It uses the public API of the libraries (and the paper's experiments, an application of its own).
file(GLOB cspz_tool_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(cspz_tool ${cspz_tool_sources})
set_target_properties(cspz_tool PROPERTIES OUTPUT_NAME cspz)
target_link_libraries(cspz_tool PRIVATE cspz cspz_c cspz_robotics cspz_experiments CLI11::CLI11 fmt::fmt
                                        nlohmann_json::nlohmann_json)
target_compile_definitions(cspz_tool PRIVATE CSPZ_VERSION="${CSPZ_VERSION}")
install(TARGETS cspz_tool RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
