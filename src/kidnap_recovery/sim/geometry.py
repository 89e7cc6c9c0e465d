"""Ray casting against wall segments: shared by the laser and the camera renderer."""
import numpy as np


def cast_rays(origin, directions, segments):
    """Nearest hit of rays from `origin` (x, y) along `directions` (M, 2) with `segments` (N, 4).

    Returns (t, index, s): the ray parameter of the hit (in units of each direction's length, so
    unit directions give distances and directions with a unit forward component give depths),
    the segment hit and the position along it (0 at x1,y1, 1 at x2,y2). Rays that hit nothing
    have t = inf and index = -1.
    """
    d = np.asarray(directions, dtype=float).reshape(-1, 2)
    seg = np.asarray(segments, dtype=float).reshape(-1, 4)
    m = len(d)
    if len(seg) == 0:
        return np.full(m, np.inf), np.full(m, -1), np.zeros(m)
    p = seg[:, :2] - np.asarray(origin, dtype=float)[:2]  # segment starts relative to the origin
    e = seg[:, 2:] - seg[:, :2]
    # o + t d = p + s e  ->  t = (p x e) / (d x e),  s = (p x d) / (d x e)
    denom = d[:, 0:1] * e[None, :, 1] - d[:, 1:2] * e[None, :, 0]
    pxe = p[:, 0] * e[:, 1] - p[:, 1] * e[:, 0]
    pxd = p[None, :, 0] * d[:, 1:2] - p[None, :, 1] * d[:, 0:1]
    with np.errstate(divide="ignore", invalid="ignore"):
        t = pxe[None, :] / denom
        s = pxd / denom
    ok = (np.abs(denom) > 1e-12) & (t > 0) & (s >= 0) & (s <= 1)
    t = np.where(ok, t, np.inf)
    idx = np.argmin(t, axis=1)
    rows = np.arange(m)
    best = t[rows, idx]
    hit = np.isfinite(best)
    return best, np.where(hit, idx, -1), np.where(hit, s[rows, idx], 0.0)


def point_segment_distance(px, py, segment):
    """Distance from points px, py to a segment (x1, y1, x2, y2); numpy broadcasting applies,
    so `segment` may also be four arrays (e.g. segments.T) to measure against many at once."""
    x1, y1, x2, y2 = segment
    ex, ey = np.subtract(x2, x1), np.subtract(y2, y1)
    length2 = ex * ex + ey * ey
    with np.errstate(divide="ignore", invalid="ignore"):
        u = np.where(length2 > 0, ((px - x1) * ex + (py - y1) * ey) / length2, 0.0)
    u = np.clip(u, 0.0, 1.0)
    return np.hypot(px - (x1 + u * ex), py - (y1 + u * ey))
