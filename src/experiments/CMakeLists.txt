# cspz_experiments: the paper's experiments (tables, entropy, slices, roadmaps) as CSV files, and
# the call of the plotting script that turns them into PNGs and report.md.
add_library(cspz_experiments STATIC
  restoration_error.cpp quantised_entropy.cpp csv_table.cpp inchworm_setup.cpp
  entropy_section.cpp slice_section.cpp roadmap_section.cpp paper_options.cpp paper_experiment.cpp
  plot_scripts.cpp pose_table.cpp motion_figure.cpp compressed_map.cpp
  compression_section.cpp zfp_section.cpp)
target_link_libraries(cspz_experiments PUBLIC cspz_core cspz_robot cspz_sampler cspz_planner cspz_reader
                      cspz_container cspz_codec cspz_mask cspz_mapfile cspz_peers
                      nlohmann_json::nlohmann_json fmt::fmt)
target_compile_definitions(cspz_experiments PRIVATE
                           CSPZ_EXPERIMENTS_SCRIPT_DIR="${PROJECT_SOURCE_DIR}/experiments")
target_link_libraries(cspz_all INTERFACE cspz_experiments)
