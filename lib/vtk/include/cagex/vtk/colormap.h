// Lookup tables for the colour-map names of cagex/quality/quality.h.
#pragma once

#include <vtkSmartPointer.h>

#include <string>

class vtkLookupTable;

namespace cagex::vtk {

// "cool_warm" (Moreland 2009 diverging), "viridis" (sequential), "inverted"
// (0 grey, 1 red); an unknown name gives viridis. range: [lo, hi], lo < hi.
vtkSmartPointer<vtkLookupTable> make_lookup_table(const std::string& colormap, double lo, double hi,
                                                  int colours = 256);

}  // namespace cagex::vtk
