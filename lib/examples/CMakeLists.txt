# cagex_examples: the procedural generator of the bundled example creatures
# (resources/examples). Uses VTK's imaging/mesh filters inside its .cpp files
# only; returns cagex::SurfaceMesh.
add_library(cagex_examples STATIC
  src/creatures.cpp
  src/surface.cpp
  src/skinning.cpp
  src/quads.cpp
  src/example_set.cpp)
target_include_directories(cagex_examples PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                                 $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(cagex_examples
  PUBLIC cagex_mesh
  PRIVATE VTK::CommonCore VTK::CommonDataModel VTK::FiltersCore VTK::FiltersModeling TBB::tbb)
cagex_target_defaults(cagex_examples)
