"""The command line run in this process: ``lipsl <command> [options]``.

Each command lives in its own module of this package and exposes

* ``NAME`` — the command name, ``HELP`` — a one-line description,
* ``add_arguments(parser)`` — declare its options,
* ``run(args) -> int`` — do the work and return the exit status;
* optionally ``FLAG_ALIASES`` — library parameter names that an error message may use for
  one of its options (``{"min_step_time": "--min-duration"}``).

Commands are discovered when the CLI starts (not at import of :mod:`lipsl`); a command line
that names its command imports that command's module only, so that ``lipsl predict`` does not
load what ``lipsl explore`` or ``lipsl validate`` need.
Bad input (a :class:`ValueError` from the library or an argparse error) prints one
line ``lipsl: error: ...`` on stderr, naming the flags as the user typed them, and exits
with status 2, without a traceback. A missing optional extra (matplotlib, ezc3d, ...)
prints one line naming the ``pip install 'lipsl[...]'`` that adds it and exits with
status 1.
"""

from __future__ import annotations

import argparse
import importlib
import os
import pkgutil
import sys
from collections.abc import Sequence

from .. import __version__
from ._common import flag_message

__all__ = ["main"]

#: Preferred order of the commands in ``lipsl --help``; others follow alphabetically.
ORDER = (
    "predict",
    "sweep",
    "simulate",
    "compare",
    "capturability",
    "reproduce",
    "extract",
    "validate",
    "explore",
    "worker",
)


#: Optional extra that provides each third-party module the commands may need.
EXTRAS = {"matplotlib": "plot", "PIL": "plot", "ezc3d": "c3d", "quadprog": "qp", "casadi": "check"}
#: Exit status of a missing optional extra.
MISSING_EXTRA = 1
#: Commands whose error messages still name the library parameters, not the flags (their
#: own tests expect that; to be removed when they move to flag names).
PARAMETER_NAMES_IN_ERRORS = frozenset({"extract", "validate", "explore"})


class UsageError(Exception):
    """Raised instead of argparse's exit so that the message stays on one line."""


class Parser(argparse.ArgumentParser):
    """Argument parser whose errors are one line on stderr and exit status 2."""

    def error(self, message: str):  # noqa: D102
        raise UsageError(f"{self.prog}: {message}")


def command_names() -> list[str]:
    """Names of the commands (the public modules of this package), in :data:`ORDER`."""
    names = [
        m.name
        for m in pkgutil.iter_modules([os.path.dirname(__file__)])
        if not m.name.startswith("_") and m.name != "__main__"
    ]
    names.sort(key=lambda n: (ORDER.index(n) if n in ORDER else len(ORDER), n))
    return names


def _commands(only: str | None = None):
    names = [only] if only is not None else command_names()
    return [importlib.import_module(f"{__package__}.{n}") for n in names]


def _named_command(argv: Sequence[str]) -> str | None:
    """The command an argument list names (its first word), if it is one of ours."""
    first = next((a for a in argv if not a.startswith("-")), None)
    if first is None or any(a in ("-h", "--help", "--version") for a in argv[: argv.index(first)]):
        return None
    return first if first in command_names() else None


def build_parser(only: str | None = None) -> Parser:
    """Build the top-level parser with every discovered command (or only the one named)."""
    parser = Parser(
        prog="lipsl",
        description=(
            "Predict where and when to step to recover balance after a push or pull, "
            "with the Linear Inverted Pendulum plus Swing Leg model (Zhang & Fu). "
            "SI units throughout: m, s, kg, N, N m."
        ),
    )
    parser.add_argument("--version", action="version", version=f"lipsl {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=Parser)
    for module in _commands(only):
        p = sub.add_parser(module.NAME, help=module.HELP, description=module.HELP)
        module.add_arguments(p)
        flags: dict[str, str] = {}
        for action in p._actions if module.NAME not in PARAMETER_NAMES_IN_ERRORS else ():
            longs = [o for o in action.option_strings if o.startswith("--")]
            if longs and action.help != argparse.SUPPRESS:
                flags.setdefault(action.dest, longs[0])
        flags.update(getattr(module, "FLAG_ALIASES", {}))
        p.set_defaults(_run=module.run, _flags=flags)
    return parser


def missing_extra(exc: ImportError) -> str:
    """One line for a missing optional module, naming the extra that installs it."""
    message = str(exc)
    if "pip install 'lipsl[" in message:
        return message
    root = (exc.name or "").split(".")[0]
    if root in EXTRAS:
        return f"{root} is not installed: pip install 'lipsl[{EXTRAS[root]}]'"
    return message


def main(argv: Sequence[str] | None = None) -> int:
    """Run the CLI and return the exit status (0 on any answer, 2 on bad input)."""
    argv = sys.argv[1:] if argv is None else list(argv)
    parser = build_parser(_named_command(argv))
    args = None
    try:
        args = parser.parse_args(argv)
        if getattr(args, "_run", None) is None:
            parser.print_help()
            return 2
        return int(args._run(args) or 0)
    except UsageError as exc:
        print(f"{exc}", file=sys.stderr)
        return 2
    except ValueError as exc:
        print(f"lipsl: error: {flag_message(str(exc), args)}", file=sys.stderr)
        return 2
    except ImportError as exc:
        print(f"lipsl: error: {missing_extra(exc)}", file=sys.stderr)
        return MISSING_EXTRA
    except KeyboardInterrupt:
        print("lipsl: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:
        return 0
