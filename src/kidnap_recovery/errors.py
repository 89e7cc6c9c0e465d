"""Errors for bad input: the CLI prints them as one line and exits 2; nodes refuse to start."""


class InputError(ValueError):
    """Bad user input (a file, a field, an argument); str() is the one-line message."""


class MissingDependency(InputError):
    """This interpreter's OpenCV lacks what the package needs (opencv_check.py); handled as bad
    input: one line naming the version found and the command that fixes it, exit 2."""
