#include "cagex/vtk/colormap.h"

#include <vtkColorTransferFunction.h>
#include <vtkLookupTable.h>

namespace cagex::vtk {

vtkSmartPointer<vtkLookupTable> make_lookup_table(const std::string& colormap, double lo, double hi,
                                                  int colours) {
  auto lut = vtkSmartPointer<vtkLookupTable>::New();
  if (!(hi > lo)) hi = lo + 1.0;
  if (colormap == "inverted") {
    lut->SetNumberOfTableValues(2);
    lut->SetTableValue(0, 0.82, 0.82, 0.80, 1.0);
    lut->SetTableValue(1, 0.86, 0.10, 0.10, 1.0);
    lut->SetTableRange(lo, hi);
    lut->Build();
    return lut;
  }
  auto ctf = vtkSmartPointer<vtkColorTransferFunction>::New();
  if (colormap == "cool_warm") {
    // Moreland, "Diverging Color Maps for Scientific Visualization", 2009.
    ctf->SetColorSpaceToDiverging();
    ctf->AddRGBPoint(0.0, 0.230, 0.299, 0.754);
    ctf->AddRGBPoint(0.5, 0.865, 0.865, 0.865);
    ctf->AddRGBPoint(1.0, 0.706, 0.016, 0.150);
  } else {
    // viridis (matplotlib), ten samples at i / 9.
    const unsigned hex[10] = {0x440154, 0x482878, 0x3e4989, 0x31688e, 0x26828e,
                              0x1f9e89, 0x35b779, 0x6ece58, 0xb5de2b, 0xfde725};
    ctf->SetColorSpaceToRGB();
    for (int i = 0; i < 10; ++i)
      ctf->AddRGBPoint(i / 9.0, ((hex[i] >> 16) & 0xff) / 255.0, ((hex[i] >> 8) & 0xff) / 255.0,
                       (hex[i] & 0xff) / 255.0);
  }
  lut->SetNumberOfTableValues(colours);
  for (int i = 0; i < colours; ++i) {
    double rgb[3];
    ctf->GetColor(static_cast<double>(i) / (colours - 1), rgb);
    lut->SetTableValue(i, rgb[0], rgb[1], rgb[2], 1.0);
  }
  lut->SetTableRange(lo, hi);
  lut->SetNanColor(0.5, 0.5, 0.5, 1.0);
  lut->UseBelowRangeColorOff();
  lut->UseAboveRangeColorOff();
  lut->Build();
  return lut;
}

}  // namespace cagex::vtk
