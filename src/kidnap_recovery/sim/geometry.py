"""Ray casting against wall segments: shared by the laser, the camera renderer and the views.

Cost follows what the rays can reach, not the size of the building: each segment is paired only
with the rays whose direction falls in the angle it subtends from the origin (rays sorted by
angle, one binary search per segment end), and segments beyond `reach` are dropped by their
bounding boxes first. Segments outside a camera's field of view thus cost a few comparisons, and
a wall costs as many ray tests as the rays that can hit it. Every pair is then tested with the
same arithmetic as the brute-force every-ray-against-every-segment test, so the hits are
bit-identical to it (test_sim_geometry checks it).
"""
import math

import numpy as np

ANGLE_MARGIN = 1e-9  # rad: rays this close to a segment's angular interval are tested too
ORIGIN_ON_SEGMENT = 1e-12  # m: a segment this close to the origin is tested against every ray


def _intersect(origin, d, seg):
    """Ray parameter t and segment position s of rays d (M, 2) against segments seg (M, 4),
    row by row; inf where the ray misses."""
    p = seg[:, :2] - origin  # segment starts relative to the origin
    e = seg[:, 2:] - seg[:, :2]
    # o + t d = p + s e  ->  t = (p x e) / (d x e),  s = (p x d) / (d x e)
    denom = d[:, 0] * e[:, 1] - d[:, 1] * e[:, 0]
    pxe = p[:, 0] * e[:, 1] - p[:, 1] * e[:, 0]
    pxd = p[:, 0] * d[:, 1] - p[:, 1] * d[:, 0]
    with np.errstate(divide="ignore", invalid="ignore"):
        t = pxe / denom
        s = pxd / denom
    ok = (np.abs(denom) > 1e-12) & (t > 0) & (s >= 0) & (s <= 1)
    return np.where(ok, t, np.inf), s


def _candidates(origin, angles, seg):
    """(ray, segment) pairs, as two index arrays, of every ray whose angle (sorted, in [-pi, pi])
    lies in the angular interval a segment subtends from the origin (with ANGLE_MARGIN)."""
    p0, p1 = seg[:, :2] - origin, seg[:, 2:] - origin
    a0, a1 = np.arctan2(p0[:, 1], p0[:, 0]), np.arctan2(p1[:, 1], p1[:, 0])
    sweep = np.mod(a1 - a0 + math.pi, 2 * math.pi) - math.pi  # signed, in [-pi, pi)
    lo = np.where(sweep >= 0, a0, a1) - ANGLE_MARGIN
    hi = lo + np.abs(sweep) + 2 * ANGLE_MARGIN
    # a segment through (or on) the origin subtends an ill-defined angle: test every ray
    through = point_segment_distance(origin[0], origin[1], seg.T) <= ORIGIN_ON_SEGMENT
    lo, hi = np.where(through, -4.0, lo), np.where(through, 4.0, hi)
    starts, stops, owners = [], [], []
    for shift in (-2 * math.pi, 0.0, 2 * math.pi):  # intervals that cross +-pi
        starts.append(np.searchsorted(angles, lo + shift, side="left"))
        stops.append(np.searchsorted(angles, hi + shift, side="right"))
        owners.append(np.arange(len(seg)))
    if np.any(through):  # only the unshifted interval, or its rays would be paired thrice
        for k in (0, 2):
            stops[k] = np.where(through, starts[k], stops[k])
    start, stop, owner = (np.concatenate(v) for v in (starts, stops, owners))
    count = np.maximum(stop - start, 0)
    keep = count > 0
    start, count, owner = start[keep], count[keep], owner[keep]
    total = int(count.sum())
    first = np.repeat(np.cumsum(count) - count, count)
    rays = np.repeat(start, count) + (np.arange(total) - first)
    return rays, np.repeat(owner, count)


def cast_rays(origin, directions, segments, reach=math.inf):
    """Nearest hit of rays from `origin` (x, y) along `directions` (M, 2) with `segments` (N, 4).

    Returns (t, index, s): the ray parameter of the hit (in units of each direction's length, so
    unit directions give distances and directions with a unit forward component give depths),
    the segment hit and the position along it (0 at x1,y1, 1 at x2,y2). Rays that hit nothing
    have t = inf and index = -1; ties go to the lower index. `reach` (metres from the origin):
    segments wholly beyond it are not tested, so hits farther than it may be missed (a laser
    with a range limit passes its limit plus a noise margin).
    """
    d = np.asarray(directions, dtype=float).reshape(-1, 2)
    seg = np.asarray(segments, dtype=float).reshape(-1, 4)
    o = np.asarray(origin, dtype=float)[:2]
    m = len(d)
    best = np.full(m, np.inf)
    index = np.full(m, -1)
    along = np.zeros(m)
    ids = np.arange(len(seg))
    if math.isfinite(reach) and len(seg):
        lo, hi = np.minimum(seg[:, :2], seg[:, 2:]), np.maximum(seg[:, :2], seg[:, 2:])
        ids = np.flatnonzero(np.all((lo <= o + reach) & (hi >= o - reach), axis=1))
    if m == 0 or len(ids) == 0:
        return best, index, along
    angles = np.arctan2(d[:, 1], d[:, 0])
    order = np.argsort(angles, kind="stable")
    ray, local = _candidates(o, angles[order], seg[ids])
    ray, which = order[ray], ids[local]
    t, s = _intersect(o, d[ray], seg[which])
    np.minimum.at(best, ray, t)
    won = np.isfinite(t) & (t == best[ray])
    first = np.full(m, len(seg))
    np.minimum.at(first, ray[won], which[won])  # ties: the lower index, as argmin gives
    hit = first < len(seg)
    index[hit] = first[hit]
    pick = won & (which == first[ray])
    along[ray[pick]] = s[pick]
    return best, index, along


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
