"""Command-line interface: ``lipsl <command> [options]``.

The commands, their parser and their error rules are in :mod:`lipsl.cli._app` (one module a
command beside it). Run as the ``lipsl`` script (or ``python -m lipsl.cli``), a command goes to
a warm worker when one runs for this installation and is started in one afterwards otherwise
(:mod:`lipsl.cli._worker`): numba's own start costs about 0.65 s a process, a hand-over a few
tens of milliseconds. ``LIPSL_WORKER=off`` runs every call in its own process.
:func:`main` with an argument list always runs the command in the calling process.

This module imports only :mod:`lipsl.cli._handover` and :mod:`lipsl.cli._worker` (the
standard library): the names of
:mod:`lipsl.cli._app` load on first access (PEP 562).
"""

from __future__ import annotations

import importlib
import sys
from collections.abc import Sequence

from . import _handover, _worker

__all__ = ["main"]

#: Names of :mod:`lipsl.cli._app` that this package offers (loaded on first access).
_APP_NAMES = frozenset(
    {"EXTRAS", "MISSING_EXTRA", "ORDER", "PARAMETER_NAMES_IN_ERRORS", "Parser", "UsageError",
     "build_parser", "command_names", "missing_extra"}
)  # fmt: skip


def __getattr__(name: str):
    """The names of :data:`_APP_NAMES`, from :mod:`lipsl.cli._app`."""
    if name in _APP_NAMES:
        return getattr(importlib.import_module("._app", __name__), name)
    raise AttributeError(f"module 'lipsl.cli' has no attribute {name!r}")


def main(argv: Sequence[str] | None = None) -> int:
    """Run the CLI and return the exit status (0 on any answer, 2 on bad input).

    Parameters
    ----------
    argv : sequence of str, optional
        The arguments after ``lipsl``. None (the script): ``sys.argv``, handed to a warm worker
        when one runs (else run here, and a worker started for the next call). A list: run
        here, always.
    """
    if argv is not None:
        return importlib.import_module("._app", __name__).main(argv)
    try:
        status = _handover.delegate(sys.argv)
        if status is not None:
            return status
        status = importlib.import_module("._app", __name__).main(sys.argv[1:])
        _worker.spawn(sys.argv)
    except ValueError as exc:  # LIPSL_WORKER or LIPSL_WORKER_IDLE
        print(f"lipsl: error: {exc}", file=sys.stderr)
        return 2
    return status


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
