// Progress and cancellation, the one small callback interface through which
// long computations in lib/core talk to the CLI, the VTK filters and the GUI.
#pragma once

#include <atomic>
#include <string>

namespace cagex {

class Progress {
 public:
  virtual ~Progress() = default;
  // fraction in [0, 1] of the current stage; stage is a short human name.
  virtual void report(const std::string& stage, double fraction) { (void)stage, (void)fraction; }
  // Polled by long loops; when true, the computation throws Error(Cancelled).
  virtual bool cancelled() const { return false; }
};

// Throws Error(ErrorKind::Cancelled) when progress says so. Null is allowed.
void check_cancelled(const Progress* progress, const std::string& stage);
inline void report(Progress* progress, const std::string& stage, double fraction) {
  if (progress) progress->report(stage, fraction);
}

}  // namespace cagex
