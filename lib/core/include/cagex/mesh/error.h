// Errors raised by lib/core. Every message names the file (when there is one),
// the element (line, face, vertex) and the reason, e.g.
//   "T0.obj: line 12: face 1207 refers to vertex 9001, but the file has 8431 vertices".
#pragma once

#include <stdexcept>
#include <string>

namespace cagex {

// What went wrong, so that tests (and callers) can tell errors apart without
// parsing messages.
enum class ErrorKind {
  FileNotFound,      // path does not exist
  NotAFile,          // path is a directory or special file
  EmptyFile,         // zero bytes, or nothing but comments/white space
  UnknownFormat,     // extension not recognised
  ParseError,        // malformed content (garbage, non-numeric token, bad header)
  Truncated,         // file ends before the declared content
  TooLarge,          // declared element counts impossible for the file size
  IndexOutOfRange,   // face refers to a vertex that does not exist (incl. OBJ index 0)
  DegenerateFace,    // face with fewer than 3 vertices, or repeated vertices
  NonFinite,         // NaN or inf coordinate
  NoFaces,           // mesh without faces where faces are required
  Mismatch,          // S0/S1 vertex counts or face lists differ
  InvalidCage,       // cage open, non-manifold, inconsistently oriented, not enclosing
  InvalidArgument,   // bad parameter value
  NumericalFailure,  // factorisation failed, rank deficiency that cannot be handled
  Cancelled,         // the user cancelled through the Progress callback
  IoError,           // could not write
  Unavailable,       // something the work needs is not there (an X display for rendering)
};

const char* to_string(ErrorKind kind);

class Error : public std::runtime_error {
 public:
  Error(ErrorKind kind, const std::string& message) : std::runtime_error(message), kind_(kind) {}
  ErrorKind kind() const { return kind_; }

 private:
  ErrorKind kind_;
};

}  // namespace cagex
