#include "convert.h"

#include <pybind11/stl.h>

#include <csignal>
#include <mutex>
#include <string>

namespace cagex::python {

py::object to_python(const nlohmann::json& j) {
  using T = nlohmann::json::value_t;
  switch (j.type()) {
    case T::null:
    case T::discarded:
      return py::none();
    case T::boolean:
      return py::bool_(j.get<bool>());
    case T::number_integer:
      return py::int_(j.get<std::int64_t>());
    case T::number_unsigned:
      return py::int_(j.get<std::uint64_t>());
    case T::number_float:
      return py::float_(j.get<double>());
    case T::string:
      return py::str(j.get_ref<const std::string&>());
    case T::array: {
      py::list out;
      for (const auto& x : j) out.append(to_python(x));
      return std::move(out);
    }
    case T::object: {
      py::dict out;
      for (const auto& [k, v] : j.items()) out[py::str(k)] = to_python(v);
      return std::move(out);
    }
    case T::binary:
      break;
  }
  return py::none();
}

namespace {
// The result of PyNumber_Index / PyNumber_Float (new reference or null).
py::object number(PyObject* result) {
  if (!result) throw py::error_already_set();
  return py::reinterpret_steal<py::object>(result);
}
}  // namespace

nlohmann::json to_json(py::handle value) {
  if (value.is_none()) return nullptr;
  if (py::isinstance<py::bool_>(value)) return value.cast<bool>();
  if (py::isinstance<py::int_>(value)) return value.cast<std::int64_t>();
  if (py::isinstance<py::float_>(value)) return value.cast<double>();
  if (py::isinstance<py::str>(value)) return value.cast<std::string>();
  // numpy scalars, os.PathLike
  const py::module_ numbers = py::module_::import("numbers");
  if (py::isinstance(value, numbers.attr("Integral"))) return number(PyNumber_Index(value.ptr())).cast<std::int64_t>();
  if (py::isinstance(value, numbers.attr("Real"))) return number(PyNumber_Float(value.ptr())).cast<double>();
  const py::module_ os = py::module_::import("os");
  if (py::isinstance(value, os.attr("PathLike"))) return os.attr("fspath")(value).cast<std::string>();
  if (py::isinstance<py::sequence>(value) || py::hasattr(value, "tolist")) {
    py::object seq = py::hasattr(value, "tolist") ? value.attr("tolist")() : py::reinterpret_borrow<py::object>(value);
    nlohmann::json out = nlohmann::json::array();
    for (py::handle x : seq) out.push_back(to_json(x));
    return out;
  }
  throw py::type_error("cannot use a " + std::string(py::str(py::type::of(value).attr("__name__"))) +
                       " as a parameter value");
}

const char* error_class_name(ErrorKind kind) {
  switch (kind) {
    case ErrorKind::FileNotFound: return "FileNotFound";
    case ErrorKind::NotAFile: return "NotAFile";
    case ErrorKind::EmptyFile: return "EmptyFile";
    case ErrorKind::UnknownFormat: return "UnknownFormat";
    case ErrorKind::ParseError: return "ParseError";
    case ErrorKind::Truncated: return "Truncated";
    case ErrorKind::TooLarge: return "TooLarge";
    case ErrorKind::IndexOutOfRange: return "IndexOutOfRange";
    case ErrorKind::DegenerateFace: return "DegenerateFace";
    case ErrorKind::NonFinite: return "NonFinite";
    case ErrorKind::NoFaces: return "NoFaces";
    case ErrorKind::Mismatch: return "Mismatch";
    case ErrorKind::InvalidCage: return "InvalidCage";
    case ErrorKind::InvalidArgument: return "InvalidArgument";
    case ErrorKind::NumericalFailure: return "NumericalFailure";
    case ErrorKind::Cancelled: return "Cancelled";
    case ErrorKind::IoError: return "IoError";
    case ErrorKind::Unavailable: return "Unavailable";
  }
  return "Error";
}

// ---- Progress

namespace {
std::mutex g_report_mutex;  // report() may come from worker threads
std::atomic<bool> g_interrupted{false};
extern "C" void on_sigint(int) { g_interrupted.store(true); }
}  // namespace

PythonProgress::PythonProgress(py::object callback) : callback_(std::move(callback)) {}

PythonProgress::~PythonProgress() = default;

void PythonProgress::report(const std::string& stage, double fraction) {
  if (callback_.is_none() || callback_failed_.load()) return;
  std::lock_guard<std::mutex> lock(g_report_mutex);
  const auto now = std::chrono::steady_clock::now();
  const bool edge = fraction <= 0.0 || fraction >= 1.0 || stage != last_stage_;
  if (!edge && now - last_report_ < std::chrono::milliseconds(50)) return;
  last_stage_ = stage;
  last_report_ = now;
  py::gil_scoped_acquire gil;
  try {
    callback_(stage, fraction);
  } catch (py::error_already_set& e) {
    callback_error_.emplace(std::move(e));
    callback_failed_.store(true);
  }
}

bool PythonProgress::cancelled() const { return callback_failed_.load() || InterruptScope::interrupted(); }

void PythonProgress::raise_if_interrupted() {
  if (callback_error_) {
    py::error_already_set e = std::move(*callback_error_);
    callback_error_.reset();
    throw e;
  }
  if (g_interrupted.exchange(false)) {
    PyErr_SetNone(PyExc_KeyboardInterrupt);
    throw py::error_already_set();
  }
}

InterruptScope::InterruptScope() {
  // Signal handlers belong to the main thread of the main interpreter.
  const py::object threading = py::module_::import("threading");
  if (!threading.attr("current_thread")().is(threading.attr("main_thread")())) return;
  g_interrupted.store(false);
  struct sigaction sa {};
  sa.sa_handler = on_sigint;
  sigemptyset(&sa.sa_mask);
  installed_ = sigaction(SIGINT, &sa, &old_) == 0;
}

InterruptScope::~InterruptScope() {
  if (installed_) sigaction(SIGINT, &old_, nullptr);
}

bool InterruptScope::interrupted() { return g_interrupted.load(); }

}  // namespace cagex::python
