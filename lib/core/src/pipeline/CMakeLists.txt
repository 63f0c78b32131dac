# cagex_pipeline: the one parameter description (parameters.cpp), the whole
# run for every target (pipeline.cpp), local cages (local_cages.cpp), whole source sequences (sequence.cpp)
# and project files, metrics and outputs
# (project.cpp); studies of many configurations with their shared stages
# (study.cpp).
add_library(cagex_pipeline STATIC local_cages.cpp parameters.cpp pipeline.cpp project.cpp sequence.cpp run_info.cpp study.cpp)
target_link_libraries(cagex_pipeline
  PUBLIC cagex_fit cagex_cage cagex_coordinates cagex_shape cagex_quality cagex_mesh Eigen3::Eigen
         nlohmann_json::nlohmann_json
  PRIVATE TBB::tbb)
cagex_target_defaults(cagex_pipeline)
# The program's version (metrics.json "run", cagex --version) is the CMake project's.
set_source_files_properties(run_info.cpp PROPERTIES COMPILE_DEFINITIONS CAGEX_VERSION="${PROJECT_VERSION}")
