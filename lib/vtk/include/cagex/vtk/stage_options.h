// The stage filters' parameters are lib/core's option structs, whole
// (pipeline.h, parameters.h): their defaults are the core's, and a filter is
// marked modified only when its options change (option_equality.h).
#pragma once

#include "cagex/pipeline/option_equality.h"

// In a stage filter's class: SetOptions / GetOptions over the member Options.
#define cagexStageOptionsMacro(Type)                  \
  void SetOptions(const Type& options) {              \
    if (options != this->Options) {                   \
      this->Options = options;                        \
      this->Modified();                               \
    }                                                 \
  }                                                   \
  const Type& GetOptions() const { return this->Options; }
