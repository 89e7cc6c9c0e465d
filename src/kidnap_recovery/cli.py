"""`kidnap_recovery <command>`: the offline tools. Each command lives in commands/<name>.py and
exposes add_parser(subparsers), setting `func(args) -> exit code` on its parser.

Exit codes: 0 success, 1 failure to recover/recognise, 2 bad input (one line on stderr).
"""
import argparse
import importlib
import os
import pkgutil
import re
import sys

from . import commands
from .errors import InputError
from .opencv_check import require_opencv

NUMBERS = re.compile(r"^-(\d+\.?\d*|\.\d+)(,-?(\d+\.?\d*|\.\d+))*$")  # -3, -.5, -3.5,4.2,-1


class _Parser(argparse.ArgumentParser):
    """Usage errors as one line too (argparse prints the whole usage first); exit 2. A value
    that starts with a minus is a value when it is numbers: argparse's own test takes one
    number only, so `mark --start -3.5,4.2` (most maps' origins are negative) read the point as
    an unknown option ("expected one argument")."""

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        self._negative_number_matcher = NUMBERS

    def error(self, message):
        self.exit(2, f"{self.prog}: {message} (see --help)\n")


def build_parser():
    parser = _Parser(prog="kidnap_recovery", description=__doc__.split("\n")[0])
    sub = parser.add_subparsers(dest="command", metavar="command")
    sub.required = True
    for info in sorted(pkgutil.iter_modules(commands.__path__), key=lambda m: m.name):
        importlib.import_module(f"{commands.__name__}.{info.name}").add_parser(sub)
    return parser


def main(argv=None):
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        require_opencv()  # every command's one line, not an AttributeError halfway through
        return int(args.func(args) or 0)
    except InputError as e:
        print(f"kidnap_recovery {args.command}: {e}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        return 130
    except BrokenPipeError:  # `| head` has read enough: stop quietly, as cat would
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())  # no error at exit
        return 141


if __name__ == "__main__":
    sys.exit(main())
