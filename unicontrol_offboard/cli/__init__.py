"""The ``unicontrol`` command line: one sub-command per module in this package."""

from __future__ import annotations

import argparse
import os
import sys

from .. import __version__


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="unicontrol",
        description="unicontrol: one physics-based controller (Bulka & Nahon) for many aircraft through PX4")
    parser.add_argument("--version", action="version", version=f"unicontrol {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    sub.required = True
    for mod in _commands():
        mod.add_parser(sub)
    return parser


def _commands():
    import importlib

    mods = []
    for name in ("check_gains", "allocate", "px4_mixer", "missions", "fly", "sweep", "plot"):
        try:
            mods.append(importlib.import_module(f"{__name__}.{name}"))
        except ModuleNotFoundError as exc:
            if exc.name != f"{__name__}.{name}":
                raise
    return mods


class UsageError(Exception):
    """Bad user input: printed without a traceback, exit status 2."""


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return int(args.func(args) or 0)
    except UsageError as exc:
        print(f"unicontrol: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt as exc:  # 128 + signal: 130 SIGINT, 143 SIGTERM (runner.flight.Terminated)
        return getattr(exc, "exit_code", 130)
    except BrokenPipeError:  # `unicontrol … | head`: the reader left; no traceback, and none at exit either
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 141  # 128 + SIGPIPE, as a shell reports a command killed by it


if __name__ == "__main__":
    sys.exit(main())
