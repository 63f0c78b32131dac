#include "interactor_style.h"

#include <vtkObjectFactory.h>

vtkStandardNewMacro(vtkCagexInteractorStyle);

void vtkCagexInteractorStyle::PrintSelf(ostream& os, vtkIndent indent) {
  this->Superclass::PrintSelf(os, indent);
}
