"""Errors for bad input: the CLI prints them as one line and exits 2; nodes refuse to start."""


class InputError(ValueError):
    """Bad user input (a file, a field, an argument); str() is the one-line message."""
