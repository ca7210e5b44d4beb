# cspz_experiments: the paper's experiments (tables, entropy, slices, roadmaps) as CSV files, and
# the call of the plotting script that turns them into PNGs and report.md. An application of the
# library (the `cspz experiment` subcommand runs it), not part of it.
add_library(cspz_experiments STATIC
  restoration_error.cpp quantised_entropy.cpp csv_table.cpp inchworm_setup.cpp
  entropy_section.cpp slice_section.cpp roadmap_section.cpp paper_options.cpp paper_experiment.cpp
  plot_scripts.cpp pose_table.cpp motion_figure.cpp compressed_map.cpp
  compression_section.cpp zfp_section.cpp)
target_include_directories(cspz_experiments PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(cspz_experiments PUBLIC cspz cspz_robotics cspz_peers nlohmann_json::nlohmann_json fmt::fmt)
target_compile_definitions(cspz_experiments PRIVATE
                           CSPZ_EXPERIMENTS_SCRIPT_DIR="${PROJECT_SOURCE_DIR}/experiments")
