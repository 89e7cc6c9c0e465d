"""A seeded mutation fuzzer for the files users give the CLI (no hypothesis here).

`variants(text, n, seed)` yields (description, bytes) pairs: n corruptions of a valid file, half
made on the parsed tree (delete a key, change a type, insert an unknown key, swap a reference,
empty a container...) and half on the text (truncate, random bytes, duplicate or drop lines,
break indentation, YAML syntax garbage, a code-loading tag...); `binary_variants` the same for a
binary file (a bag). `check_loader` runs a loader on each and fails on anything but success or a
one-line InputError naming the file.
"""
import copy
import random

import yaml

from kidnap_recovery.errors import InputError

# Values of every kind a loader must expect where it wants another.
ODD_VALUES = [None, True, False, 0, -1, 1e300, -1e300, float("nan"), float("inf"), "", " ",
              "x", "1.5", "é\u202e", "a" * 5000, [], [1, 2], [[]], {}, {"k": "v"}, 10 ** 40, 0.0,
              -0.0, 2 ** 31, "../../../../etc/passwd", "/dev/zero", "images", "images/empty.png",
              "images/corrupt.png", "images/tiny.png", "images/missing.png"]
# Text that YAML may read as syntax, a tag or an alias; the first would run code if loaded
# unsafely (test_no_file_runs_code shows it does not).
GARBAGE = ["!!python/object/apply:os.system ['touch PWNED']", "!!python/name:os.system",
           "!!binary AAAA", "&a", "*a", "*undefined", "{", "}", "[", "]", ": :", "- ", "? ", "|",
           ">", "%YAML 9.9", "---", "...", "\t", "\x00", "\ufeff", "'", '"', "#", "@", "`",
           "!!int foo", "!!float bar", "!!set {a, b}", "!!omap [a: 1]", "<<: *a", "~",
           "key: [unclosed", "1e999", ".nan", "-.inf", "0x1F", "0o17", "2001-12-14"]
_DUMPER = getattr(yaml, "CSafeDumper", yaml.SafeDumper)  # libyaml's: the world file is big


def _paths(node, prefix=()):
    """Every (path, value) in a parsed YAML tree, the root included."""
    yield prefix, node
    if isinstance(node, dict):
        for k, v in node.items():
            yield from _paths(v, prefix + (k,))
    elif isinstance(node, list):
        for i, v in enumerate(node):
            yield from _paths(v, prefix + (i,))


def _strings(tree):
    return sorted({v for _, v in _paths(tree) if isinstance(v, str)} |
                  {p[-1] for p, _ in _paths(tree) if p and isinstance(p[-1], str)})


def _parent(tree, path):
    node = tree
    for k in path[:-1]:
        node = node[k]
    return node


def _tree_mutation(rng, tree):
    tree = copy.deepcopy(tree)
    path, value = rng.choice(list(_paths(tree)))
    if not path:
        return "root replaced", rng.choice(ODD_VALUES + [[tree], "text"])
    parent, key = _parent(tree, path), path[-1]
    where = ".".join(map(str, path))
    op = rng.randrange(7)
    if op == 0:
        del parent[key]
        return f"delete {where}", tree
    if op == 1:
        parent[key] = rng.choice(ODD_VALUES)
        return f"retype {where} -> {parent[key]!r:.40}", tree
    if op == 2 and isinstance(value, (dict, list)):
        parent[key] = type(value)()
        return f"empty {where}", tree
    if op == 3 and isinstance(value, dict):
        value[rng.choice(ODD_VALUES[1:4] + ["bogus", 7, 1.5])] = rng.choice(ODD_VALUES)
        return f"unknown key in {where}", tree
    if op == 4 and isinstance(value, list) and value:
        value.append(copy.deepcopy(rng.choice(value)))
        return f"duplicate item in {where}", tree
    if op == 5 and isinstance(parent, dict) and isinstance(key, str):
        other = rng.choice(_strings(tree))
        parent[other] = parent.pop(key)
        return f"rename {where} -> {other}", tree
    # swap a reference: a string (id, path, kind) becomes another one of the file; or the value
    # is wrapped in a list (an id in brackets, a number where a list is not expected)
    parent[key] = (rng.choice(_strings(tree)) if isinstance(value, str) and rng.random() < 0.7
                   else [value])
    return f"swap {where} -> {parent[key]!r:.40}", tree


def _text_mutation(rng, text):
    lines = text.splitlines(keepends=True)
    i = rng.randrange(len(lines))
    op = rng.randrange(8)
    if op == 0:
        n = rng.randrange(len(text))
        return f"truncate at {n}", text[:n].encode()
    if op == 1:
        data = bytearray(text.encode())
        for _ in range(rng.randint(1, 8)):
            data[rng.randrange(len(data))] = rng.randrange(256)
        return "random bytes", bytes(data)
    if op == 2:
        return f"duplicate line {i + 1}", "".join(lines[:i + 1] + lines[i:]).encode()
    if op == 3:
        return f"drop line {i + 1}", "".join(lines[:i] + lines[i + 1:]).encode()
    if op == 4:
        line = lines[i]
        lines[i] = (" " * rng.randint(1, 3) + line) if rng.random() < 0.5 else line.lstrip()
        return f"reindent line {i + 1}", "".join(lines).encode()
    if op == 5:
        j = rng.randrange(len(lines))
        lines[i], lines[j] = lines[j], lines[i]
        return f"swap lines {i + 1},{j + 1}", "".join(lines).encode()
    if op == 6:
        return "random file", bytes(rng.randrange(256) for _ in range(rng.randint(0, 300)))
    g = rng.choice(GARBAGE)
    cut = rng.randrange(len(lines[i]) + 1)
    lines[i] = lines[i][:cut] + g + lines[i][cut:]
    return f"insert {g!r} in line {i + 1}", "".join(lines).encode()


def parsed(path):
    """The data of a YAML file, to edit into a bad one."""
    with open(path) as f:
        return yaml.safe_load(f)


def variants(text, n, seed):
    """n (description, bytes) corruptions of `text`, reproducible from `seed`."""
    rng = random.Random(seed)
    tree = yaml.load(text, Loader=getattr(yaml, "CSafeLoader", yaml.SafeLoader))
    for k in range(n):
        if k % 2:
            yield _text_mutation(rng, text)
        else:
            what, mutated = _tree_mutation(rng, tree)
            text_out = yaml.dump(mutated, Dumper=_DUMPER, allow_unicode=True, sort_keys=False)
            yield what, text_out.encode()


def binary_variants(data, n, seed):
    """n (description, bytes) corruptions of a binary file (a bag): bytes overwritten, a run
    zeroed, a run repeated elsewhere, a truncation; reproducible from `seed`."""
    rng = random.Random(seed)
    for _ in range(n):
        out, op, i = bytearray(data), rng.randrange(4), rng.randrange(len(data))
        if op == 0:
            for _ in range(rng.randint(1, 8)):
                out[rng.randrange(len(out))] = rng.randrange(256)
            yield "random bytes", bytes(out)
        elif op == 1:
            size = rng.randint(1, 200)
            out[i:i + size] = bytes(len(out[i:i + size]))
            yield f"{size} bytes zeroed at {i}", bytes(out)
        elif op == 2:
            j = rng.randrange(len(data))
            yield f"100 bytes from {j} inserted at {i}", bytes(out[:i] + out[j:j + 100] + out[i:])
        else:
            yield f"truncate at {i}", bytes(out[:i])


def check_loader(load, path, text, n, seed, make=variants):
    """Write each variant (make(text, n, seed)) to `path` and load it; returns how many were
    refused.

    Success and a one-line InputError naming the file pass; any other exception (a traceback in
    the CLI) fails with the variant that caused it.
    """
    refused = 0
    for k, (what, data) in enumerate(make(text, n, seed)):
        with open(path, "wb") as f:
            f.write(data)
        try:
            load(path)
        except InputError as e:
            msg = str(e)
            assert "\n" not in msg and str(path) in msg, f"variant {k} ({what}): {msg!r}"
            refused += 1
        except Exception as e:  # noqa: BLE001 - the point: nothing else may escape
            raise AssertionError(f"variant {k} ({what}): {type(e).__name__}: {e}") from e
    return refused

