"""Reading the YAML files users give: safely (no tag builds a Python object), duplicate keys
refused (plain YAML keeps the last one silently), and every failure one line."""
import collections.abc
import math
import reprlib

import yaml


class DuplicateKeyError(yaml.YAMLError):
    pass


class UniqueKeyLoader(getattr(yaml, "CSafeLoader", yaml.SafeLoader)):
    """The safe loader (libyaml's when there: ten times faster) refusing duplicate keys."""

    def construct_mapping(self, node, deep=False):
        seen = set()
        for key_node, _ in node.value:
            if key_node.tag == "tag:yaml.org,2002:merge":
                continue  # `<<: *defaults`: merged keys may be overridden, as YAML means
            key = self.construct_object(key_node, deep=deep)
            if not isinstance(key, collections.abc.Hashable):
                break  # SafeLoader refuses it with its own error
            if key in seen:
                m = key_node.start_mark
                raise DuplicateKeyError(f"duplicate key '{key}' at line {m.line + 1}")
            seen.add(key)
        return super().construct_mapping(node, deep=deep)


def is_number(value):
    """A finite int or float read from YAML (booleans are ints to Python, not to users)."""
    return isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value)


_SHORT = reprlib.Repr()
_SHORT.maxlevel, _SHORT.maxlist, _SHORT.maxdict = 2, 4, 4
_SHORT.maxstring = _SHORT.maxother = 60


def shown(value):
    """A value read from a file, for an error message: its repr cut after a few items, levels
    and characters, so a long string or an alias bomb keeps the message one short line."""
    return _SHORT.repr(value)


def read(path, error):
    """The document in the file `path`; error(message) makes the InputError to raise when it
    cannot be read or is no valid YAML (the message does not name the file)."""
    try:
        with open(path, "rb") as f:
            return yaml.load(f, Loader=UniqueKeyLoader)
    except OSError as e:
        raise error(f"cannot read: {e.strerror}") from None
    except DuplicateKeyError as e:
        raise error(str(e)) from None
    except yaml.YAMLError as e:
        mark = getattr(e, "problem_mark", None)
        where = f" at line {mark.line + 1}, column {mark.column + 1}" if mark else ""
        problem = getattr(e, "problem", None) or str(e).splitlines()[0]
        raise error(f"not valid YAML{where}: {problem}") from None
    except ValueError as e:  # a scalar its tag cannot hold: !!int foo, a 13th month
        raise error(f"not valid YAML: {e}") from None
    except RecursionError:
        raise error("not valid YAML: nested too deeply") from None


def join_key(key, sub):
    """The key path of `sub` inside `key` ("places.A" + "objects" -> "places.A.objects")."""
    return f"{key}.{sub}" if key else sub


def kind(value):
    """What a YAML value is, for messages ("got nothing", "got str")."""
    return "nothing" if value is None else type(value).__name__


class Checker:
    """Base of the files' validators: `error(source, key, message)` is the InputError subclass
    to raise; every message is `source: key.path: what was expected`."""

    error = None

    def __init__(self, source):
        self.source = source

    def fail(self, key, message):
        raise self.error(self.source, key, message)

    def mapping(self, value, key, required=(), optional=()):
        if not isinstance(value, dict):
            self.fail(key or "(top level)", f"expected a mapping, got {kind(value)}")
        for r in required:
            if r not in value:
                self.fail(join_key(key, r), "missing")
        allowed = set(required) | set(optional)
        for k in value:
            if k not in allowed:
                self.fail(join_key(key, str(k)),
                          f"unknown key (expected one of: {', '.join(sorted(allowed))})")
        return value
