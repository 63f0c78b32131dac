cmake_minimum_required(VERSION 3.22)
# C is needed: Debian's VTK pulls in MPI's C component.
project(CageExplorer VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(CAGEX_BUILD_TESTS "Build the test suite" ON)
option(CAGEX_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(CAGEX_BUILD_GUI "Build the Qt desktop application" ON)

# Order matters: Eigen and OpenMesh through their own config files before CGAL,
# whose Find modules would otherwise shadow them.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenMesh CONFIG REQUIRED)
find_package(CGAL REQUIRED)
find_package(TBB REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(X11 REQUIRED)  # lib/vtk checks for a display before rendering
find_package(VTK 9.1 REQUIRED COMPONENTS
  CommonCore CommonDataModel CommonExecutionModel CommonTransforms
  FiltersCore FiltersGeneral FiltersModeling FiltersSources FiltersGeometry FiltersHybrid
  ImagingCore ImagingHybrid
  IOCore IOXML IOImage IOGeometry IOPLY IOLegacy IOMovie IOOggTheora
  RenderingCore RenderingOpenGL2 RenderingFreeType RenderingAnnotation
  InteractionStyle InteractionWidgets TestingRendering GUISupportQt
  ChartsCore ViewsContext2D RenderingContext2D RenderingContextOpenGL2)
if(CAGEX_BUILD_GUI)
  find_package(Qt5 5.15 REQUIRED COMPONENTS Core Gui Widgets OpenGL Test)
endif()

set(CAGEX_SHARED_DATA "${CMAKE_SOURCE_DIR}/../shared/data" CACHE PATH
    "Folder of the shared test meshes (tests that need it skip when it is absent)")

# Warnings for the project's own code only (library headers come in as SYSTEM
# through their imported targets).
option(CAGEX_WARNINGS_AS_ERRORS "Treat compiler warnings in the project's code as errors (CI)" OFF)
function(cagex_target_defaults target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow)
  if(CAGEX_WARNINGS_AS_ERRORS)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
  target_compile_features(${target} PUBLIC cxx_std_17)
  if(CAGEX_SANITIZE)
    target_compile_options(${target} PRIVATE -fsanitize=${CAGEX_SANITIZE} -fno-omit-frame-pointer
                                             -fno-sanitize-recover=all)
    target_link_options(${target} PUBLIC -fsanitize=${CAGEX_SANITIZE})
  endif()
endfunction()

# Sanitizer builds (RELIABILITY.md): e.g. -DCAGEX_SANITIZE=address,undefined
# instruments the project's own code (every target made through
# cagex_target_defaults); any report aborts the test that triggered it.
set(CAGEX_SANITIZE "" CACHE STRING "Sanitizers for the project's code, e.g. address,undefined (empty: none)")
# The CGAL translation units are left uninstrumented in sanitizer builds:
# instrumented, each takes many minutes to compile on 2 cores (RELIABILITY.md
# says how to sanitize them too: -DCAGEX_SANITIZE_CGAL=ON).
option(CAGEX_SANITIZE_CGAL "With CAGEX_SANITIZE: instrument the CGAL translation units too (slow to build)" OFF)
function(cagex_cgal_sources)
  if(CAGEX_SANITIZE AND NOT CAGEX_SANITIZE_CGAL)
    set_property(SOURCE ${ARGN} APPEND PROPERTY COMPILE_OPTIONS -fno-sanitize=all)
  endif()
endfunction()
# libFuzzer harnesses of the readers (tests/fuzz): needs clang
# (-DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang).
option(CAGEX_FUZZ "Build the libFuzzer harnesses of the file readers (clang)" OFF)

include(GNUInstallDirs)
add_subdirectory(lib)
  add_subdirectory(app)
if(CAGEX_BUILD_GUI)
  add_subdirectory(ui)
endif()
if(CAGEX_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(CAGEX_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
