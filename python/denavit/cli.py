"""The ``denavit`` command line.

``denavit report [ROBOT] [--q ...]`` is the main job; other subcommands come from the modules in
``denavit.commands`` (each defines ``register(subparsers)``; modules may also define
``report_section(robot, q, args)`` to add a section to ``denavit report``).

Conventions: SI units, radians unless ``--deg`` is given; Jacobian rows ``[linear; angular]``;
gravity ``[0, 0, -9.81]`` m/s^2 unless the robot says otherwise; joint order as ``joint_names``.
"""

from __future__ import annotations

import argparse
import importlib
import sys

from . import DenavitError

# Subcommand modules, in the order `denavit --help` lists them. A module that is not present
# (an optional feature) is skipped.
COMMAND_MODULES = ("report", "singularities", "ik", "dynamics", "drives", "batch", "export_urdf", "symbolic", "plot", "view")


def _modules():
    for name in COMMAND_MODULES:
        try:
            yield importlib.import_module(f"denavit.commands.{name}")
        except ModuleNotFoundError as e:  # optional command not installed
            if e.name != f"denavit.commands.{name}":
                raise


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="denavit",
        description=__doc__.split("\n\n")[0] + "\n\n" + __doc__.split("\n\n")[-1],
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    sub = p.add_subparsers(dest="command", metavar="COMMAND")
    for m in _modules():
        m.register(sub)
    return p


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    if not getattr(args, "func", None):
        parser.print_help()
        return 2
    try:
        return int(args.func(args) or 0)
    except DenavitError as e:
        print(f"denavit: error: {type(e).__name__}: {e}", file=sys.stderr)
        return 1
    except (OSError, ValueError, OverflowError, MemoryError) as e:
        # user errors (bad values, files, sizes) read as one line, never a traceback
        print(f"denavit: error: {type(e).__name__ + ': ' if isinstance(e, MemoryError) else ''}{e}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        print("denavit: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
