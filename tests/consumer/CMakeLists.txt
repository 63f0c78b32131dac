# A separate project that uses an installed Cage Explorer through its CMake
# package (issue 17): CMAKE_PREFIX_PATH=<prefix> cmake -S tests/consumer -B b
cmake_minimum_required(VERSION 3.22)
project(CageExplorerConsumer LANGUAGES C CXX)
find_package(CageExplorer 0.1 CONFIG REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE CageExplorer::core CageExplorer::vtk)
