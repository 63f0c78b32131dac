# cagex_export: the target's animation out of the tool (issue 14): glTF 2.0
# through tinygltf (Debian's libtinygltf-dev, header-only), mesh sequences,
# the animation of a run folder.
add_library(cagex_export STATIC animation_gltf.cpp animation_files.cpp staged_files.cpp)
target_link_libraries(cagex_export PUBLIC cagex_mesh cagex_pipeline PRIVATE cagex_shape nlohmann_json::nlohmann_json)
cagex_target_defaults(cagex_export)
# Header-only: Debian's TinyGLTFConfig.cmake names a shared library the
# package does not ship, so the header is found directly.
find_path(CAGEX_TINYGLTF_INCLUDE_DIR tiny_gltf.h)
if(NOT CAGEX_TINYGLTF_INCLUDE_DIR)
  message(FATAL_ERROR "tiny_gltf.h not found: install libtinygltf-dev (scripts/install-deps.sh)")
endif()
target_include_directories(cagex_export SYSTEM PRIVATE ${CAGEX_TINYGLTF_INCLUDE_DIR})
