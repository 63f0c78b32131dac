// The mesh formats that lib/vtk reads for the core: .vtp (VTK XML PolyData,
// through vtkXMLPolyDataReader after checks of its own). A program that links
// cagex_vtk calls register_formats() once before reading meshes; after it,
// cagex::read_mesh reads .vtp files like any other format.
#pragma once

#include "cagex/vtk/cagex_vtk_export.h"

namespace cagex::vtk {

// Registers the readers with cagex::register_mesh_reader; idempotent, thread-safe.
CAGEX_VTK_EXPORT void register_formats();

}  // namespace cagex::vtk
