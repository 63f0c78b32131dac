// Export macro of the cagex_vtk classes (a static library: empty), kept so
// that the classes read as VTK classes and can move into a shared module.
#pragma once
#ifndef CAGEX_VTK_EXPORT
#define CAGEX_VTK_EXPORT
#endif
