"""The exceptions of lib/core: one class per cagex::ErrorKind, same messages.

Every class derives from cagex.Error; the ones about bad input also derive
from ValueError, file errors from OSError / FileNotFoundError, so ordinary
``except ValueError`` / ``except OSError`` code catches them too. ``kind``
is the ErrorKind's name. Ctrl-C during a long call raises KeyboardInterrupt,
not Cancelled.
"""


class Error(Exception):
    """Base of every error raised by lib/core (cagex::Error)."""

    kind = "Error"


def _kind(name, *bases, doc):
    if not any(issubclass(b, Error) for b in bases):
        bases = (Error,) + bases
    cls = type(name, bases, {"__doc__": doc, "kind": name})
    globals()[name] = cls
    return cls


class InvalidInput(Error, ValueError):
    """Bad input data (a mesh file's content, a cage, a source pair)."""

    kind = "InvalidInput"


_kind("FileNotFound", FileNotFoundError, doc="The path does not exist.")
_kind("NotAFile", OSError, doc="The path is a folder or a special file.")
_kind("IoError", OSError, doc="A file could not be written.")
for _name, _doc in [
    ("EmptyFile", "Zero bytes, or nothing but comments and white space."),
    ("UnknownFormat", "The file extension is not a mesh format."),
    ("ParseError", "Malformed content (names the line)."),
    ("Truncated", "The file ends before its declared content."),
    ("TooLarge", "Declared element counts impossible for the file size."),
    ("IndexOutOfRange", "A face refers to a vertex that does not exist."),
    ("DegenerateFace", "A face with fewer than 3 vertices."),
    ("NonFinite", "A NaN or infinite coordinate."),
    ("NoFaces", "A mesh without faces where faces are needed."),
    ("Mismatch", "Vertex counts or face lists that must agree differ (S0/S1, a reference)."),
    ("InvalidCage", "The cage is open, non-manifold, wrongly oriented or does not enclose."),
]:
    _kind(_name, InvalidInput, doc=_doc)
_kind("InvalidArgument", ValueError, doc="A bad parameter value (the message names the keyword and key).")
_kind("NumericalFailure", ArithmeticError, doc="A factorisation failed, or a rank deficiency that cannot be handled.")
_kind("Cancelled", doc="The computation was cancelled (by the progress callback).")
_kind("Unavailable", RuntimeError, doc="Something the work needs is not there (an X display).")

del _name, _doc

__all__ = ["Error", "InvalidInput", "FileNotFound", "NotAFile", "IoError", "EmptyFile", "UnknownFormat",
           "ParseError", "Truncated", "TooLarge", "IndexOutOfRange", "DegenerateFace", "NonFinite", "NoFaces",
           "Mismatch", "InvalidCage", "InvalidArgument", "NumericalFailure", "Cancelled", "Unavailable"]
