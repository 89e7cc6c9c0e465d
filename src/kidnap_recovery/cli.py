"""`kidnap_recovery <command>`: the offline tools. Each command lives in commands/<name>.py and
exposes add_parser(subparsers), setting `func(args) -> exit code` on its parser.

Exit codes: 0 success, 1 failure to recover/recognise, 2 bad input (one line on stderr).
"""
import argparse
import importlib
import pkgutil
import sys

from . import commands
from .errors import InputError


def build_parser():
    parser = argparse.ArgumentParser(prog="kidnap_recovery", description=__doc__.split("\n")[0])
    sub = parser.add_subparsers(dest="command", metavar="command")
    sub.required = True
    for info in sorted(pkgutil.iter_modules(commands.__path__), key=lambda m: m.name):
        importlib.import_module(f"{commands.__name__}.{info.name}").add_parser(sub)
    return parser


def main(argv=None):
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return int(args.func(args) or 0)
    except InputError as e:
        print(f"kidnap_recovery {args.command}: {e}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        return 130


if __name__ == "__main__":
    sys.exit(main())
