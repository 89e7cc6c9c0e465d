"""`kidnap_recovery mark`: plan where the trigger and fiducial markers go (thesis §3.1)."""
import argparse
import json
import math
import os
import sys

import numpy as np

from ..camera import CameraModel
from ..detectability import trigger_reach
from ..errors import InputError
from ..gridmap import GridMap
from ..matching import TRIGGER_MAX_OFF_AXIS_DEG
from ..marking import (ALL_FAILED, NO_CANDIDATE, NOT_FLOOR, REASONS, UNFIT, Candidates,
                       FieldOfView, plan)


def add_parser(subparsers):
    p = subparsers.add_parser(
        "mark", help="plan the markers: map + candidates -> library (flood coverage, §3.1)",
        description="Flood the map's free cells from a start point and choose trigger places "
                    "(and fiducial markers) so every cell sees a place and every two places of "
                    "a trigger are at least the threshold apart. See docs/marking.md.")
    p.add_argument("--map", required=True, help="map_server YAML")
    p.add_argument("--candidates", required=True, help="candidates YAML (docs/marking.md)")
    p.add_argument("--fov", required=True, type=pair_arg, metavar="MIN,MAX",
                   help="distances (m) at which the camera recognises a marked place")
    p.add_argument("--angle", type=float, default=TRIGGER_MAX_OFF_AXIS_DEG, metavar="DEG",
                   help="largest angle between a marker's facing direction and the view "
                        f"(default {TRIGGER_MAX_OFF_AXIS_DEG:g}: how obliquely the trigger "
                        "detector still finds a trigger)")
    p.add_argument("--threshold", type=float, default=0.6, metavar="T",
                   help="smallest set distance between two places of a trigger (default 0.6)")
    p.add_argument("--start", required=True, type=pair_arg, metavar="X,Y",
                   help="flood start point in the map frame (a corner is best, §3.1.2)")
    p.add_argument("--max-fiducials", type=int, default=3, metavar="N",
                   help="most fiducial markers added to one place (default 3)")
    p.add_argument("-o", "--output", required=True, help="library YAML to write")
    p.add_argument("--plot", metavar="PNG", help="picture of the flood and what each place covers")
    p.add_argument("--json", action="store_true", help="print the report as JSON")
    p.add_argument("--prefer-detectable", action="store_true",
                   help="judge the objects with pictures as `library show` does, warn about "
                        "poor ones and, where candidates offer a choice, prefer those without")
    p.add_argument("--reach", action="store_true",
                   help="limit each object's range to the distance at which it is still matched "
                        "head-on, and each trigger's to where the trigger detector still finds "
                        "it (the detectability model's, as `library show` reports them; those "
                        "with a picture): a place covers only the cells that see its trigger "
                        "and every object within their reach")
    p.add_argument("--camera", metavar="YAML",
                   help="camera_info YAML for --prefer-detectable's and --reach's figures "
                        "(default: a C920)")
    p.set_defaults(func=run)


def pair_arg(text):
    try:
        a, b = (float(v) for v in text.split(","))
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected two numbers A,B, got {text!r}") from None
    if not (math.isfinite(a) and math.isfinite(b)):
        raise argparse.ArgumentTypeError(f"expected finite numbers, got {text!r}")
    return a, b


def run(args):
    grid = GridMap.load(args.map)
    cands = Candidates.load(args.candidates)
    fov = FieldOfView(args.fov[0], args.fov[1], math.radians(args.angle))
    camera = (CameraModel.load_yaml(args.camera) if args.camera
              else CameraModel.from_sensor_geometry())
    figures = (object_figures(cands, camera) if args.prefer_detectable or args.reach else {})
    # the triggers' own reach, where their places' bands end as the objects' do (those with a
    # picture: `world` draws the others)
    trigger_reaches = {t: trigger_reach(p, camera) for t, p in cands.triggers.items()
                       if args.reach and p.image is not None}
    poor = ({o: f["warning"] for o, f in figures.items() if f["warning"]}
            if args.prefer_detectable else {})
    reach = {o: f["reach_m"] for o, f in figures.items()} if args.reach else None
    m = plan(grid, cands, fov, args.threshold, args.start, args.max_fiducials, avoid=poor,
             reach=reach, trigger_reach=trigger_reaches)
    try:
        m.library.save(args.output)
    except OSError as e:
        raise InputError(f"-o {args.output}: cannot write: {e.strerror}") from None
    if args.plot:
        import cv2

        if not cv2.imwrite(args.plot, render(grid, cands, m)):
            raise InputError(f"--plot {args.plot}: cannot write (a .png path in a directory "
                             "that exists?)")
    if args.angle > TRIGGER_MAX_OFF_AXIS_DEG:
        print(f"warning: --angle {args.angle:g} is beyond the trigger detector's "
              f"{TRIGGER_MAX_OFF_AXIS_DEG:g} deg: cells seeing a marker only that obliquely count "
              "as covered, but the robot rarely finds the trigger from them", file=sys.stderr)
    r = m.report
    if args.json:
        print(json.dumps(r.to_dict(), indent=1))
        return 0
    names = ", ".join(_label(p) for p in r.places)
    print(f"{args.output}: {len(r.places)} places ({names}); fiducials "
          f"{', '.join(r.fiducials_used) or 'none'}")
    dist = ("n/a" if r.min_distance is None
            else f"min {r.min_distance:.3f}, mean {r.mean_distance:.3f}")
    print(f"coverage {100 * r.coverage:.1f}% of {r.free_cells} floor cells; "
          f"pairwise distance {dist}")
    for why, n in r.not_floor.items():
        print(f"not floor to cover: {n} free cells, {why}")
    for why, n in r.uncovered.items():
        x, y = r.uncovered_examples[why][0]
        print(f"uncovered: {n} cells, {why} (first at {x:.2f}, {y:.2f})")
    for what, ids in (("failed the distance test", r.failed_candidates),
                      ("seen from no reachable cell", r.unseen_candidates)):
        if ids:
            print(f"candidates {what}: {', '.join(ids)}")
    for cid, why in r.unfit_candidates.items():
        print(f"candidate {cid} cannot hold its objects: {why}")
    for room, ids in r.rooms.items():
        if not ids:
            print(f"room {room}: no place chosen")
    for warning in poor.values():
        print(f"warning: {warning}")
    for tid, far in trigger_reaches.items():
        if far <= args.fov[0]:
            print(f"warning: the trigger '{tid}' is not found head-on beyond {args.fov[0]:g} m "
                  f"(fx {camera.fx:.0f} px; found to {far:g} m): its candidates cover nothing "
                  "but within a nearer `fov` of their own; a larger print, or a camera mode "
                  "with more pixels")
        elif far < args.fov[1]:
            print(f"the trigger '{tid}' is found head-on up to {far:g} m (fx {camera.fx:.0f} "
                  f"px), nearer than --fov's far end {args.fov[1]:g} m: its places cover, and "
                  "promise, that far")
    from ..quality import one_picture_places, one_picture_warning
    for p in m.library.places.values():
        held = [o for o in p.objects if o in poor]
        if held:
            print(f"warning: place {p.id} holds {', '.join(held)}: no candidate without "
                  "passed there")
    for pid in one_picture_places(m.library):
        print(f"warning: {one_picture_warning(pid)}")
    return 0


def object_figures(cands, camera):
    """object id -> the quality report's figures (keypoints, reach_m, max_angle_deg, warning)
    for the candidates' objects and fiducials with a picture (their detectability cached beside
    the candidates file), seen by `camera` (a CameraModel)."""
    from types import SimpleNamespace

    from .. import quality
    from ..detectability import Detectability
    from ..matching import ObjectMatcher

    pictured = SimpleNamespace(
        objects={o: p for o, p in {**cands.objects, **cands.fiducials}.items()
                 if p.image is not None},
        source=cands.source, base_dir=os.path.dirname(os.path.abspath(cands.source)))
    matcher = ObjectMatcher(pictured)
    return quality.object_figures(pictured, Detectability.for_library(pictured, matcher),
                                  matcher, camera.fx)


def _label(place):
    """A place and the fiducials the planner added to it: `C+fiducial_1`."""
    return "+".join((place.id,) + tuple(place.fiducials_added))


# -- the plot ------------------------------------------------------------------------------------
# Saturated, darker than any place colour: the eye should land on what is not covered.
_UNCOVERED_BGR = {NO_CANDIDATE: (30, 30, 200), ALL_FAILED: (200, 0, 200), UNFIT: (0, 140, 255)}
_NOT_FLOOR_BGR = (80, 80, 80)


def render(grid, cands, m, panel_px=900):
    """Two panels, north up: the flood order (colour ramp, early dark) and the coverage (one
    colour per place, its marker an arrow along its facing; uncovered cells by reason)."""
    import cv2

    h, w = grid.data.shape
    base = np.full((h, w, 3), 160, np.uint8)
    base[grid.free] = 255
    base[grid.occupied] = 0

    flood = base.copy()
    ramp = np.zeros(h * w, np.uint8)
    ramp[m.order] = np.linspace(0, 255, len(m.order)).astype(np.uint8)
    colours = cv2.applyColorMap(ramp.reshape(h, w), cv2.COLORMAP_VIRIDIS)
    reached = np.zeros(h * w, bool)
    reached[m.order] = True
    reached = reached.reshape(h, w)
    flood[reached] = colours[reached]

    cover = base.copy()
    palette = _palette(len(m.report.places))
    owned = m.owner >= 0
    cover[owned] = palette[m.owner[owned]]
    for code, why in enumerate(REASONS):
        cover[m.status == code] = _UNCOVERED_BGR[why]
    cover[m.status == NOT_FLOOR] = _NOT_FLOOR_BGR

    scale = panel_px / max(h, w)
    size = (max(1, round(w * scale)), max(1, round(h * scale)))
    interp = cv2.INTER_NEAREST if scale >= 1 else cv2.INTER_AREA
    panels = [cv2.resize(np.flipud(p), size, interpolation=interp) for p in (flood, cover)]

    def px(x, y):
        c = (x - grid.origin[0]) / grid.resolution * scale
        r = (y - grid.origin[1]) / grid.resolution * scale
        return int(round(c)), int(round(size[1] - r))

    font, arrow = cv2.FONT_HERSHEY_SIMPLEX, max(12, panel_px // 40)
    chosen = {p.id: i for i, p in enumerate(m.report.places)}
    # chosen places first: they are always labelled; an unchosen candidate only where room is
    order = sorted(cands.candidates.values(), key=lambda c: c.id not in chosen)
    for panel in panels:
        start = m.library.extra["marking"]["start"]
        cv2.drawMarker(panel, px(*start), (0, 0, 255), cv2.MARKER_STAR, 18, 2)
        tips = {c.id: (int(px(c.marker.x, c.marker.y)[0] + arrow * math.cos(c.marker.yaw)),
                       int(px(c.marker.x, c.marker.y)[1] - arrow * math.sin(c.marker.yaw)))
                for c in order if c.id in chosen}
        labels = _Labels(panel, [px(c.marker.x, c.marker.y) for c in order],
                         [(px(c.marker.x, c.marker.y), tips[c.id]) for c in order
                          if c.id in chosen])
        for c in order:
            p0 = px(c.marker.x, c.marker.y)
            if c.id not in chosen:
                cv2.circle(panel, p0, 4, (120, 120, 120), 1, cv2.LINE_AA)
                labels.put(c.id, p0, 0.35, (120, 120, 120), required=False)
                continue
            col = tuple(int(v) for v in palette[chosen[c.id]] // 2)
            cv2.arrowedLine(panel, p0, tips[c.id], col, 2, cv2.LINE_AA, tipLength=0.35)
            cv2.circle(panel, p0, 5, col, -1, cv2.LINE_AA)
            if c.second_marker is not None:
                q = px(c.second_marker.x, c.second_marker.y)
                cv2.rectangle(panel, (q[0] - 4, q[1] - 4), (q[0] + 4, q[1] + 4), col, -1)
            labels.put(_label(m.report.places[chosen[c.id]]), p0, 0.45, (0, 0, 0))
    r = m.report
    dist = "" if r.min_distance is None else f"{r.min_distance:.2f}"
    captions = [["flood order (dark = early), start *"],
                [f"coverage {100 * r.coverage:.1f}%  places {len(r.places)}  fiducials "
                 f"{len(r.fiducials_used)}  min dist {dist}",
                 "red: sees no candidate  magenta: all failed  orange: objects do not fit  "
                 "grey: not floor"]]
    out = []
    for panel, lines in zip(panels, captions):
        bar = np.full((8 + 20 * len(captions[-1]), panel.shape[1], 3), 255, np.uint8)
        for k, text in enumerate(lines):
            cv2.putText(bar, text, (6, 19 + 20 * k), font, 0.45, (0, 0, 0), 1, cv2.LINE_AA)
        out.append(np.vstack([panel, bar]))
    gap = np.full((out[0].shape[0], 8, 3), 255, np.uint8)
    return np.hstack([out[0], gap, out[1]])


class _Labels:
    """Labels that do not overlap: each goes to the first spot around its point (right, left,
    above, below, the diagonals; then farther out, up to ten times as far) that is inside the
    panel and clear of the labels, points and arrows (from, to) placed before; a required
    label with no clear spot takes the least crowded one, joined to its point by a line, and
    an optional one is left out."""

    DIRECTIONS = ((1, 0), (-1, 0), (0, -1), (0, 1), (1, -1), (-1, -1), (1, 1), (-1, 1))

    def __init__(self, panel, points, arrows=()):
        self.panel = panel
        self.boxes = [(x - 5, y - 5, x + 5, y + 5) for x, y in points] + [
            (min(a[0], b[0]) - 3, min(a[1], b[1]) - 3, max(a[0], b[0]) + 3, max(a[1], b[1]) + 3)
            for a, b in arrows]

    def put(self, text, point, scale, colour, required=True):
        """Draw `text` near `point`; returns its box (x0, y0, x1, y1), None if left out."""
        import cv2

        font = cv2.FONT_HERSHEY_SIMPLEX
        (tw, th), base = cv2.getTextSize(text, font, scale, 1)
        h, w = self.panel.shape[:2]
        best = None
        for gap in (6, 18, 30, 45, 60):
            for dx, dy in self.DIRECTIONS:
                x = point[0] + (gap if dx > 0 else -gap - tw if dx < 0 else -tw // 2)
                y = point[1] + (gap + th if dy > 0 else -gap if dy < 0 else th // 2)  # baseline
                box = (x - 1, y - th - 1, x + tw + 1, y + base + 1)
                if box[0] < 0 or box[1] < 0 or box[2] >= w or box[3] >= h:
                    continue
                crowd = sum(_overlap(box, other) for other in self.boxes)
                if best is None or crowd < best[0]:
                    best = (crowd, x, y, box, gap)
                if crowd == 0:
                    break
            if best is not None and best[0] == 0:
                break
        if best is None or (best[0] > 0 and not required):
            return None
        crowd, x, y, box, gap = best
        if crowd > 0 or gap > 6:
            cv2.line(self.panel, point, (min(max(point[0], box[0]), box[2]),
                                         min(max(point[1], box[1]), box[3])), colour, 1,
                     cv2.LINE_AA)
        cv2.putText(self.panel, text, (x, y), font, scale, colour, 1, cv2.LINE_AA)
        self.boxes.append(box)
        return box


def _overlap(a, b):
    return max(0, min(a[2], b[2]) - max(a[0], b[0])) * max(0, min(a[3], b[3]) - max(a[1], b[1]))


def _palette(n):
    """n light, well-separated colours (BGR), hues clear of the uncovered reds and magenta."""
    import cv2

    hsv = np.zeros((1, max(n, 1), 3), np.uint8)
    hsv[0, :, 0] = 15 + (np.arange(max(n, 1)) * 120 * 0.618034) % 120  # golden-ratio steps
    hsv[0, :, 1], hsv[0, :, 2] = 110, 250
    return cv2.cvtColor(hsv, cv2.COLOR_HSV2BGR)[0]
