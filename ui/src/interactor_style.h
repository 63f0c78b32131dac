// vtkCagexInteractorStyle: trackball camera for the window's render views,
// without VTK's built-in keys ('3' stereo, 'w'/'s' wireframe/surface, 'e'/'q'
// exit, 'f' fly to, 'p' pick, 'j'/'t' style switch): the window's menus own
// the keyboard (View > Wireframe, Reset camera, ...), and a stray key must
// not turn a view into magenta stereo or change one view behind the menu's
// back.
#pragma once

#include <vtkInteractorStyleTrackballCamera.h>

class vtkCagexInteractorStyle : public vtkInteractorStyleTrackballCamera {
 public:
  static vtkCagexInteractorStyle* New();
  vtkTypeMacro(vtkCagexInteractorStyle, vtkInteractorStyleTrackballCamera)
  void PrintSelf(ostream& os, vtkIndent indent) override;

  void OnChar() override {}

 protected:
  vtkCagexInteractorStyle() = default;
  ~vtkCagexInteractorStyle() override = default;

 private:
  vtkCagexInteractorStyle(const vtkCagexInteractorStyle&) = delete;
  void operator=(const vtkCagexInteractorStyle&) = delete;
};
