// vtkCagexScalarBarActor: VTK's scalar bar, telling where it drew its title
// and labels (pixel boxes in its viewport), so that the window's tests can
// check that the text is legible and does not overlap in every layout.
#pragma once

#include <vtkScalarBarActor.h>

#include <array>
#include <vector>

class vtkCagexScalarBarActor : public vtkScalarBarActor {
 public:
  static vtkCagexScalarBarActor* New();
  vtkTypeMacro(vtkCagexScalarBarActor, vtkScalarBarActor)
  void PrintSelf(ostream& os, vtkIndent indent) override;

  // {x0, x1, y0, y1} in viewport pixels, as of the last render; the title's
  // box is empty when there is no title.
  using Box = std::array<double, 4>;
  Box GetTitleBox(vtkViewport* viewport);
  std::vector<Box> GetLabelBoxes(vtkViewport* viewport);
  // The colour swatch (the bar itself), in the same pixels.
  Box GetSwatchBox(vtkViewport* viewport);

 protected:
  vtkCagexScalarBarActor() = default;
  ~vtkCagexScalarBarActor() override = default;

 private:
  vtkCagexScalarBarActor(const vtkCagexScalarBarActor&) = delete;
  void operator=(const vtkCagexScalarBarActor&) = delete;
};
