# libFuzzer harnesses of every reader (issue 19; RELIABILITY.md), built with
# -DCAGEX_FUZZ=ON in a clang build of its own (scripts/fuzz.sh):
#   fuzz_obj fuzz_off fuzz_ply fuzz_stl fuzz_om   the core's readers, in memory
#   fuzz_vtp                                      lib/vtk's .vtp reader (through a file)
#   fuzz_project fuzz_cage                        project files and cage files
# The readers are instrumented (coverage, AddressSanitizer, UBSan): cagex_mesh
# and the sources compiled into the harnesses below. The rest of the core
# (CGAL, the stages) is linked uninstrumented, which keeps this build short.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "CAGEX_FUZZ needs clang and libclang-rt-14-dev: "
                      "-DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++")
endif()
set(CAGEX_FUZZ_SANITIZERS address,undefined)
set(CAGEX_FUZZ_FLAGS -fsanitize=fuzzer-no-link,${CAGEX_FUZZ_SANITIZERS} -fno-sanitize-recover=all
                     -fno-omit-frame-pointer)
target_compile_options(cagex_mesh PRIVATE ${CAGEX_FUZZ_FLAGS})
# The readers outside cagex_mesh, instrumented, compiled once for every harness.
add_library(cagex_fuzz_readers OBJECT
  ${PROJECT_SOURCE_DIR}/lib/vtk/src/vtp_reader.cxx
  ${PROJECT_SOURCE_DIR}/lib/core/src/pipeline/project.cpp
  ${PROJECT_SOURCE_DIR}/lib/core/src/pipeline/parameters.cpp
  ${PROJECT_SOURCE_DIR}/lib/core/src/cage/cage_file.cpp)
target_include_directories(cagex_fuzz_readers PRIVATE ${PROJECT_SOURCE_DIR}/lib/vtk/include)
target_compile_options(cagex_fuzz_readers PRIVATE ${CAGEX_FUZZ_FLAGS})
target_link_libraries(cagex_fuzz_readers PRIVATE cagex_pipeline VTK::IOXML VTK::CommonDataModel VTK::CommonCore
                                                 nlohmann_json::nlohmann_json)
target_compile_features(cagex_fuzz_readers PRIVATE cxx_std_17)
foreach(format obj off ply stl om vtp project cage)
  set(t fuzz_${format})
  add_executable(${t} fuzz_reader.cpp $<TARGET_OBJECTS:cagex_fuzz_readers>)
  target_compile_definitions(${t} PRIVATE CAGEX_FUZZ_FORMAT=${format})
  target_include_directories(${t} PRIVATE ${PROJECT_SOURCE_DIR}/lib/vtk/include)
  target_compile_options(${t} PRIVATE -fsanitize=fuzzer,${CAGEX_FUZZ_SANITIZERS} -fno-sanitize-recover=all
                                      -fno-omit-frame-pointer)
  target_link_options(${t} PRIVATE -fsanitize=fuzzer,${CAGEX_FUZZ_SANITIZERS})
  target_link_libraries(${t} PRIVATE cagex_pipeline VTK::IOXML VTK::CommonDataModel VTK::CommonCore
                                     nlohmann_json::nlohmann_json)
  target_compile_features(${t} PRIVATE cxx_std_17)
endforeach()
