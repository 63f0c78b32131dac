#include "scalar_bar_actor.h"

#include <vtkObjectFactory.h>
#include <vtkScalarBarActorInternal.h>
#include <vtkTextActor.h>

vtkStandardNewMacro(vtkCagexScalarBarActor);

void vtkCagexScalarBarActor::PrintSelf(ostream& os, vtkIndent indent) {
  this->Superclass::PrintSelf(os, indent);
}

namespace {
vtkCagexScalarBarActor::Box box_of(vtkTextActor* actor, vtkViewport* viewport) {
  double b[4] = {0, 0, 0, 0};
  if (!actor || !actor->GetInput() || !*actor->GetInput()) return {{0, 0, 0, 0}};
  // The bar places its text actors by their positions (view pixels); the
  // bounding box is about that anchor.
  actor->GetBoundingBox(viewport, b);
  const int* anchor = actor->GetActualPositionCoordinate()->GetComputedViewportValue(viewport);
  return {{anchor[0] + b[0], anchor[0] + b[1], anchor[1] + b[2], anchor[1] + b[3]}};
}
}  // namespace

vtkCagexScalarBarActor::Box vtkCagexScalarBarActor::GetTitleBox(vtkViewport* viewport) {
  return box_of(this->TitleActor, viewport);
}

std::vector<vtkCagexScalarBarActor::Box> vtkCagexScalarBarActor::GetLabelBoxes(vtkViewport* viewport) {
  std::vector<Box> boxes;
  for (vtkTextActor* label : this->P->TextActors) boxes.push_back(box_of(label, viewport));
  return boxes;
}

vtkCagexScalarBarActor::Box vtkCagexScalarBarActor::GetSwatchBox(vtkViewport* viewport) {
  // The boxes are laid out about the actor's position (P->Frame), vertical
  // bars as (thickness, length) = (width, height).
  const int* origin = this->PositionCoordinate->GetComputedViewportValue(viewport);
  const vtkScalarBarBox& b = this->P->ScalarBarBox;
  const double x0 = origin[0] + b.Posn[0], y0 = origin[1] + b.Posn[1];
  return {{x0, x0 + b.Size[0], y0, y0 + b.Size[1]}};
}
