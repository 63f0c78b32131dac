#include "cagex/mesh/error.h"

#include "cagex/mesh/progress.h"

namespace cagex {

const char* to_string(ErrorKind kind) {
  switch (kind) {
    case ErrorKind::FileNotFound: return "file not found";
    case ErrorKind::NotAFile: return "not a regular file";
    case ErrorKind::EmptyFile: return "empty file";
    case ErrorKind::UnknownFormat: return "unknown format";
    case ErrorKind::ParseError: return "parse error";
    case ErrorKind::Truncated: return "truncated file";
    case ErrorKind::TooLarge: return "declared size too large";
    case ErrorKind::IndexOutOfRange: return "index out of range";
    case ErrorKind::DegenerateFace: return "degenerate face";
    case ErrorKind::NonFinite: return "non-finite coordinate";
    case ErrorKind::NoFaces: return "no faces";
    case ErrorKind::Mismatch: return "mismatch";
    case ErrorKind::InvalidCage: return "invalid cage";
    case ErrorKind::InvalidArgument: return "invalid argument";
    case ErrorKind::NumericalFailure: return "numerical failure";
    case ErrorKind::Cancelled: return "cancelled";
    case ErrorKind::IoError: return "I/O error";
    case ErrorKind::Unavailable: return "unavailable";
  }
  return "error";
}

void check_cancelled(const Progress* progress, const std::string& stage) {
  if (progress && progress->cancelled())
    throw Error(ErrorKind::Cancelled, stage + ": cancelled");
}

}  // namespace cagex
