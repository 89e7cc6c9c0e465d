"""Planar poses (x, y, yaw) and angles, REP 103: shared by the core and the nodes."""
import math

import numpy as np


def wrap(a):
    """Angles in [-pi, pi): a Python float for a scalar, the same float dtype for an array."""
    if np.isscalar(a):
        return (a + math.pi) % (2 * math.pi) - math.pi
    a = np.asarray(a)
    pi = np.asarray(np.pi, dtype=a.dtype if a.dtype.kind == "f" else np.float64)
    return (a + pi) % (2 * pi) - pi


def compose(a, b):
    """Planar pose a (+) b: b given in a's frame, expressed in a's parent frame."""
    c, s = math.cos(a[2]), math.sin(a[2])
    return (a[0] + c * b[0] - s * b[1], a[1] + s * b[0] + c * b[1], float(wrap(a[2] + b[2])))


def inverse(a):
    """The planar pose that composes with a to the identity."""
    c, s = math.cos(a[2]), math.sin(a[2])
    return (-c * a[0] - s * a[1], s * a[0] - c * a[1], -a[2])
