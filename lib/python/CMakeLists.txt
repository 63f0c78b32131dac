# lib/python: the Python module of lib/core (pybind11), package `cagex`:
# cagex/__init__.py and friends (pure Python) around the compiled cagex._core.
# The package is assembled in the build tree (build/lib/python/cagex), so
# PYTHONPATH=build/lib/python imports it without installing.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  # The system's interpreter: Debian's numpy and pytest are installed for it
  # and Blender runs it (a pyenv or venv python3 earlier on PATH has neither).
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python the cagex module is built for")
endif()
find_package(Python3 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 CONFIG QUIET)
if(NOT pybind11_FOUND)
  message(FATAL_ERROR "lib/python needs pybind11 (Debian: pybind11-dev; scripts/install-deps.sh installs it)")
endif()
execute_process(COMMAND ${Python3_EXECUTABLE} -c "import numpy"
                RESULT_VARIABLE CAGEX_NUMPY_MISSING OUTPUT_QUIET ERROR_QUIET)
if(CAGEX_NUMPY_MISSING)
  message(FATAL_ERROR "lib/python needs numpy for ${Python3_EXECUTABLE} (Debian: python3-numpy; scripts/install-deps.sh installs it)")
endif()

# A Python extension is a shared object: the static core libraries it links
# must be position-independent code.
set_property(TARGET cagex_mesh cagex_quality cagex_coordinates cagex_cage cagex_fit cagex_shape cagex_pipeline cagex_export
             PROPERTY POSITION_INDEPENDENT_CODE ON)

set(CAGEX_PYTHON_DIR ${CMAKE_CURRENT_BINARY_DIR} CACHE INTERNAL "Folder holding the built cagex Python package")
set(CAGEX_PYTHON_PACKAGE ${CMAKE_CURRENT_BINARY_DIR}/cagex)

# NO_EXTRAS: no link-time optimisation or stripping; the bindings are glue
# (the work is in the core libraries), built at -O1: pybind11's templates
# take minutes per file at -O3.
pybind11_add_module(cagex_python MODULE NO_EXTRAS
  src/module.cpp
  src/bind_mesh.cpp
  src/bind_stages.cpp
  src/bind_run.cpp
  src/convert.cpp)
set_target_properties(cagex_python PROPERTIES
  OUTPUT_NAME _core
  LIBRARY_OUTPUT_DIRECTORY ${CAGEX_PYTHON_PACKAGE})
target_include_directories(cagex_python PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(cagex_python PRIVATE cagex_core)
cagex_target_defaults(cagex_python)
target_compile_options(cagex_python PRIVATE -O1)
target_compile_definitions(cagex_python PRIVATE CAGEX_VERSION="${PROJECT_VERSION}")

# The pure-Python part, copied beside the extension.
set(CAGEX_PYTHON_SOURCES __init__.py _errors.py)
foreach(f ${CAGEX_PYTHON_SOURCES})
  configure_file(cagex/${f} ${CAGEX_PYTHON_PACKAGE}/${f} COPYONLY)
endforeach()

# cmake --install: into the interpreter's site-packages below the prefix
# (e.g. <prefix>/lib/python3/dist-packages on Debian), overridable with
# -DCAGEX_PYTHON_INSTALL_DIR=... (relative to the prefix, or absolute).
if(NOT DEFINED CAGEX_PYTHON_INSTALL_DIR)
  execute_process(COMMAND ${Python3_EXECUTABLE} -c
    "import sysconfig; print('lib/' + sysconfig.get_path('platlib').split('/lib/', 1)[1])"
    OUTPUT_VARIABLE CAGEX_PYTHON_PLATLIB OUTPUT_STRIP_TRAILING_WHITESPACE)
  set(CAGEX_PYTHON_INSTALL_DIR ${CAGEX_PYTHON_PLATLIB} CACHE STRING
      "Where cmake --install puts the cagex Python package (relative to the prefix, or absolute)")
endif()
install(TARGETS cagex_python LIBRARY DESTINATION ${CAGEX_PYTHON_INSTALL_DIR}/cagex COMPONENT python)
foreach(f ${CAGEX_PYTHON_SOURCES})
  install(FILES cagex/${f} DESTINATION ${CAGEX_PYTHON_INSTALL_DIR}/cagex COMPONENT python)
endforeach()

# The Blender add-on (lib/python/blender/cagex_blender) as an installable zip
# (Blender: Edit > Preferences > Add-ons > Install...): the add-on and a copy
# of the cagex package beside it (cagex_blender/lib/cagex), used when Blender's
# Python does not find an installed cagex. The compiled module needs the same
# system libraries (Debian 12's VTK, TBB, OpenMesh, SuiteSparse) and Python 3.11.
set(CAGEX_BLENDER_ZIP ${CMAKE_CURRENT_BINARY_DIR}/cagex_blender.zip CACHE INTERNAL "The Blender add-on zip")
set(CAGEX_BLENDER_STAGE ${CMAKE_CURRENT_BINARY_DIR}/blender_stage)
set(CAGEX_BLENDER_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/blender/cagex_blender/__init__.py)
set(CAGEX_PACKAGE_SOURCES)
foreach(f ${CAGEX_PYTHON_SOURCES})
  list(APPEND CAGEX_PACKAGE_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/cagex/${f})
endforeach()
add_custom_command(OUTPUT ${CAGEX_BLENDER_ZIP}
  COMMAND ${CMAKE_COMMAND} -E rm -rf ${CAGEX_BLENDER_STAGE}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${CAGEX_BLENDER_STAGE}/cagex_blender/lib/cagex
  COMMAND ${CMAKE_COMMAND} -E copy ${CAGEX_BLENDER_SOURCES} ${CAGEX_BLENDER_STAGE}/cagex_blender/
  COMMAND ${CMAKE_COMMAND} -E copy $<TARGET_FILE:cagex_python> ${CAGEX_PACKAGE_SOURCES}
          ${CAGEX_BLENDER_STAGE}/cagex_blender/lib/cagex/
  COMMAND ${CMAKE_COMMAND} -E rm -f ${CAGEX_BLENDER_ZIP}
  COMMAND ${CMAKE_COMMAND} -E chdir ${CAGEX_BLENDER_STAGE}
          ${CMAKE_COMMAND} -E tar cf ${CAGEX_BLENDER_ZIP} --format=zip cagex_blender
  DEPENDS cagex_python ${CAGEX_BLENDER_SOURCES} ${CAGEX_PACKAGE_SOURCES}
  COMMENT "Blender add-on zip: ${CAGEX_BLENDER_ZIP}")
add_custom_target(cagex_blender_addon ALL DEPENDS ${CAGEX_BLENDER_ZIP})
install(FILES ${CAGEX_BLENDER_ZIP} DESTINATION share/cage-explorer/blender COMPONENT blender)
