// Helpers shared by the binding files: JSON <-> Python, the Progress adapter
// (a Python callback, Ctrl-C) and the GIL-free call of a long stage.
#pragma once

#include <pybind11/pybind11.h>

#include <atomic>
#include <csignal>
#include <chrono>
#include <nlohmann/json.hpp>
#include <optional>
#include <utility>

#include "cagex/mesh/error.h"
#include "cagex/mesh/progress.h"

namespace cagex::python {

namespace py = pybind11;

// nlohmann::json -> dict / list / str / float / int / bool / None.
py::object to_python(const nlohmann::json& j);
// The other way, for parameter values: bool, int, float, str, os.PathLike,
// sequences. Raises TypeError for anything else.
nlohmann::json to_json(py::handle value);

// The Python name of an error kind ("FileNotFound", "InvalidArgument", ...),
// the class name in cagex._errors.
const char* error_class_name(ErrorKind kind);

// cagex::Progress for a long call made with the GIL released:
// - report() calls the Python callback callback(stage, fraction) (at most
//   every 50 ms per stage, and always at 0 and 1), taking the GIL; an
//   exception from the callback cancels the computation and is raised again
//   when it has stopped;
// - cancelled() is true after SIGINT (Ctrl-C) while the call runs on the main
//   thread, or after the callback raised.
class PythonProgress : public Progress {
 public:
  explicit PythonProgress(py::object callback);
  ~PythonProgress() override;
  void report(const std::string& stage, double fraction) override;
  bool cancelled() const override;

  // Called with the GIL held after the computation ended with
  // Error(Cancelled): raises KeyboardInterrupt (Ctrl-C) or the callback's
  // exception. Returns when the cancellation came from neither.
  void raise_if_interrupted();

 private:
  py::object callback_;
  std::atomic<bool> callback_failed_{false};
  std::optional<py::error_already_set> callback_error_;
  std::string last_stage_;
  std::chrono::steady_clock::time_point last_report_{};
};

// SIGINT handler of the extension while a long call runs on the main
// thread (Python's own handler only runs between bytecodes, never inside
// C++). Restores the previous handler; a Ctrl-C that arrived is passed back
// to Python as KeyboardInterrupt by PythonProgress::raise_if_interrupted.
class InterruptScope {
 public:
  InterruptScope();
  ~InterruptScope();
  InterruptScope(const InterruptScope&) = delete;
  InterruptScope& operator=(const InterruptScope&) = delete;
  static bool interrupted();

 private:
  bool installed_ = false;
  struct sigaction old_ {};
};

// Runs f() without the GIL, with Ctrl-C and the callback able to cancel it.
// f receives the Progress* to pass on.
// A Ctrl-C that the computation did not poll for is raised when it returns.
template <class F>
auto call_long(py::object callback, F&& f) {
  PythonProgress progress(std::move(callback));
  InterruptScope interrupts;
  using Result = decltype(f(static_cast<Progress*>(nullptr)));
  std::optional<Result> result;
  try {
    py::gil_scoped_release release;
    result.emplace(f(static_cast<Progress*>(&progress)));
  } catch (const Error& e) {
    if (e.kind() == ErrorKind::Cancelled) progress.raise_if_interrupted();
    throw;
  }
  progress.raise_if_interrupted();
  return std::move(*result);
}

}  // namespace cagex::python
