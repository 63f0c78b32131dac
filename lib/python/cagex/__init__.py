"""Cage Explorer in Python: lib/core's meshes, cages, coordinates, fit,
transfer, detail optimisation, interpolation and quality measures on numpy
arrays, and the whole run with the command line's parameters.

    import cagex
    r = cagex.run(s0="quadruped-rest.obj", s1="quadruped-gallop.obj",
                  t0="longneck-rest.obj", interpolation_frames=5, fit_weight=0.2)
    r.targets[0].result.V      # (M, 3) float64, the transferred, detail-restored target
    r.targets[0].frames        # the interpolation path, list of (M, 3)

Arrays: positions are (N, 3) float64 in model units; results are views on
the C++ data (no copy) kept alive by the object they came from. Errors are
cagex.Error subclasses (cagex.InvalidArgument, cagex.ParseError, ...) with
lib/core's messages. Long stages release the GIL, take an optional
progress(stage, fraction) callback (raise in it to cancel) and stop on
Ctrl-C with KeyboardInterrupt.
"""

import inspect as _inspect

from . import _core
from ._core import *  # noqa: F401,F403  (Mesh, read_mesh, build_cage, ...)
from ._core import __version__, parameter_table
from ._errors import *  # noqa: F401,F403
from ._errors import __all__ as _error_names

_TABLE = parameter_table()


def defaults():
    """Every run() keyword with its default (the parameter table's)."""
    return {p["name"]: p["default"] for p in _TABLE}


def run(*, s0, s1, t0, reference=None, sequence_reference=None, out=None, progress=None, **params):
    """The whole run of `cagex run` (paper Sec. 3): align S0/S1 onto T0, one
    cage around both, coordinates, fit (Eq. 4), transfer, detail
    optimisation (Eq. 5), interpolation (Eq. 6), checks and measures.

    s0, s1: the source in its rest and posed form (paths or cagex.Mesh, same
    vertices and faces); s1 may be a list, a whole source sequence transferred
    frame by frame (RunResult.sequence), and its paths are taken as
    `cagex run --s1` takes them (a file, a folder, a printf pattern such as
    "gallop/%02d.obj" or a glob); t0: the target (a path or Mesh, or a list of them:
    one cage for all); reference: optional known answers, one per target;
    sequence_reference: with a source sequence and one target, the target's
    known answer per frame (paths, taken as s1's, or Meshes), as
    `cagex run --sequence-reference`: SequenceTarget.reference_error;
    out: a folder to write what `cagex run --out` writes (else nothing is
    written); progress: optional callable progress(stage, fraction).
    **params: the parameter table's keys with '.' as '_' (the dotted key
    works too), same defaults, ranges and messages as the command line.
    Returns a cagex.RunResult.
    """
    return _core._run(s0, s1, t0, reference, sequence_reference, out, params, progress)


def _describe(p):
    if p["type"] == "choice":
        what = " | ".join(p["choices"])
    elif p["minimum"] is not None:
        what = "{} in [{}, {}]".format(p["type"], p["minimum"], p["maximum"])
    else:
        what = p["type"]
    cli = " (cagex run {})".format(p["cli"]) if p["cli"] else " (project key only)"
    return "    {} = {!r}: {}; {}.{}".format(p["name"], p["default"], what, p["help"], cli)


run.__doc__ += "\n    Parameters (keyword = default: type; help):\n" + "\n".join(_describe(p) for p in _TABLE) + "\n"
run.__signature__ = _inspect.Signature(
    [_inspect.Parameter(n, _inspect.Parameter.KEYWORD_ONLY, default=d)
     for n, d in [("s0", _inspect.Parameter.empty), ("s1", _inspect.Parameter.empty),
                  ("t0", _inspect.Parameter.empty), ("reference", None), ("out", None), ("progress", None)]]
    + [_inspect.Parameter(p["name"], _inspect.Parameter.KEYWORD_ONLY, default=p["default"]) for p in _TABLE])

__all__ = [n for n in dir(_core) if not n.startswith("_")] + list(_error_names) + ["run", "defaults"]
