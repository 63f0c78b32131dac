// Private helper of the stage filters: run the body, turn lib/core errors
// into vtkErrorMacro + return 0 (a cancellation into a warning + return 0).
#pragma once

#include <vtkAlgorithm.h>
#include <vtkSetGet.h>

#include <exception>

#include "cagex/mesh/error.h"

namespace cagex::vtk {

template <class Body>
int run_stage(vtkAlgorithm* self, const char* stage, Body&& body) {
  try {
    body();
    return 1;
  } catch (const Error& e) {
    if (e.kind() == ErrorKind::Cancelled) {
      vtkWarningWithObjectMacro(self, << stage << ": cancelled");
    } else {
      vtkErrorWithObjectMacro(self, << stage << ": " << e.what());
    }
  } catch (const std::exception& e) {
    vtkErrorWithObjectMacro(self, << stage << ": " << e.what());
  }
  return 0;
}

}  // namespace cagex::vtk
