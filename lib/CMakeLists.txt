add_subdirectory(core)
foreach(dir examples vtk)
  add_subdirectory(${dir})
endforeach()
