"""`kidnap_recovery library show LIB`: the place x object matrix (the thesis's Table 10) and the
pairwise set distances with the library quality figure (§3.1.2); with a layout, where each
object hangs and how far from its marker; with the images, how findable each object is
(quality.py): poor choices, places lost with their weakest object, look-alikes, a voting
order."""
import json
import math
import textwrap

from ..gridmap import GridMap
from ..library import Library


def add_parser(sub):
    p = sub.add_parser("library", help="inspect a feature library")
    lsub = p.add_subparsers(dest="library_command", metavar="action")
    lsub.required = True
    show = lsub.add_parser("show", help="print the place x object matrix and set distances")
    show.add_argument("library", help="library YAML file")
    show.add_argument("--no-images", action="store_true", help="do not check the image files")
    show.add_argument("--map", help="map_server YAML: check that every marker and laid-out "
                                    "object is on it and faces free space")
    show.add_argument("--camera", help="camera_calibration YAML for the distances an object is "
                                       "found at (default: the C920 at 1280x720)")
    show.add_argument("--json", action="store_true", help="machine-readable output")
    show.set_defaults(func=show_library)


def show_library(args):
    lib = Library.load(args.library, check_images=not args.no_images)
    if args.map:
        lib.check_against(GridMap.load(args.map))
    findable = None if args.no_images else findability(lib, args.camera)
    places = list(lib.places)
    matrix = lib.matrix()
    dist = lib.pairwise_distances()
    quality = lib.quality()
    if args.json:
        print(json.dumps({
            "name": lib.name, "places": places,
            "triggers": {p: lib.places[p].trigger for p in places},
            "matrix": {o: dict(zip(places, row)) for o, row in zip(lib.objects, matrix)},
            "distances": {f"{a}-{b}": d for (a, b), d in dist.items()},
            "quality": quality, "layout": layout_distances(lib), "findability": findable,
        }, indent=2))
        return 0
    print(f"library {lib.name}: {len(places)} places, {len(lib.objects)} objects, "
          f"{len(lib.triggers)} trigger(s)")
    if quality["mean"] is not None:
        closest = [f"{a}-{b}" for (a, b), d in dist.items() if d <= quality["min"] + 1e-9]
        print(textwrap.fill(f"quality: mean pairwise distance {quality['mean']:.4f}, smallest "
                            f"{quality['min']:.4f} ({_listed(closest, 3)})", WIDTH,
                            subsequent_indent="  "))
    print_tables(lib, places, matrix, dist)
    if findable is not None:
        print_findability(findable)
    layout = layout_distances(lib)
    if layout:
        print("\nlayout: each object's distance to its place's marker (m)")
        for pid, objs in layout.items():
            print(f"  {pid}: " + ", ".join(f"{o} {d:.2f}" for o, d in objs.items()))
    return 0


WIDTH = 100  # characters: tables wider than this are printed one place a line instead
NEAREST = 3  # places listed as a place's nearest when the distance matrix is too wide


def print_tables(lib, places, matrix, dist):
    """The place x object matrix and the set distances; when they would be wider than WIDTH
    (many places, long ids), one place a line: its trigger and objects, its nearest places."""
    label = max([len(o) for o in lib.objects] + [len("trigger")]) + 2
    col = max([len(p) for p in places] + [7]) + 1

    def distance(a, b):
        return 0.0 if a == b else dist.get((a, b), dist.get((b, a)))

    if label + col * len(places) <= WIDTH:
        print("".ljust(label) + "".join(p.rjust(col) for p in places))
        print("trigger".ljust(label) + "".join(lib.places[p].trigger[:col - 1].rjust(col)
                                               for p in places))
        for o, row in zip(lib.objects, matrix):
            print(o.ljust(label) + "".join(str(v).rjust(col) for v in row))
        print("\nset distances D = 1 - NS/(NA + NB - NS):")
        row_label = max(len(p) for p in places) + 2
        print("".ljust(row_label) + "".join(p.rjust(col) for p in places))
        for a in places:
            print(a.ljust(row_label) + "".join(f"{distance(a, b):{col}.4f}" for b in places))
        return
    print(textwrap.fill(f"places ({len(places)}, too many for a matrix {WIDTH} characters "
                        f"wide), one a line: trigger: objects; then the {NEAREST} nearest "
                        "places that share an object with it, by set distance "
                        "D = 1 - NS/(NA + NB - NS)", WIDTH, initial_indent="\n"))
    indent = " " * (max(len(p) for p in places) + 4)
    for p in places:
        place = lib.places[p]
        print(textwrap.fill(f"{place.trigger}: {', '.join(place.objects) or '(none)'}",
                            WIDTH, initial_indent=f"  {p}".ljust(len(indent)),
                            subsequent_indent=indent, break_on_hyphens=False))
        near = sorted((distance(p, q), q) for q in places if q != p and distance(p, q) < 1)
        text = ("nearest: " + ", ".join(f"{q} {d:.4f}" for d, q in near[:NEAREST]) if near
                else "shares no object with another place")
        print(textwrap.fill(text, WIDTH, initial_indent=indent, subsequent_indent=indent))


def _listed(items, most):
    return ", ".join(items[:most]) + (f" and {len(items) - most} more pairs" if len(items) > most
                                      else "")


def layout_distances(lib):
    """place -> object -> metres from the object's centre to the marker's, for laid-out places."""
    out = {}
    for p in lib.places.values():
        if p.layout:
            m = p.marker
            out[p.id] = {o: round(math.dist((a.x, a.y, a.z if a.z is not None else 0.0),
                                            (m.x, m.y, m.z if m.z is not None else 0.0)), 3)
                         for o, a in p.layout.items()}
    return out


def findability(lib, camera_file):
    """The quality report's figures (quality.py) as plain data."""
    from .. import quality
    from ..camera import CameraModel
    from ..detectability import Detectability, trigger_reach
    from ..matching import ObjectMatcher

    camera = CameraModel.load_yaml(camera_file) if camera_file else \
        CameraModel.from_sensor_geometry()
    matcher = ObjectMatcher(lib)
    figures = quality.object_figures(lib, Detectability.for_library(lib, matcher), matcher,
                                     camera.fx)
    apart = quality.told_apart_without_weakest(lib, figures)
    reach = {t: trigger_reach(p, camera) for t, p in lib.triggers.items()}
    return {"objects": figures,
            "triggers": reach,
            "beyond_reach": beyond_reach(lib, reach),
            "without_weakest": {p: {"weakest": w, "told_apart": ok} for p, (w, ok) in
                                apart.items()},
            "lookalikes": [list(pair) for pair in quality.lookalikes(lib, matcher)],
            "one_picture": quality.one_picture_places(lib),
            "proposed_order": quality.proposed_order(lib, figures)}


def beyond_reach(lib, reach):
    """place -> its planned band's far end, its trigger and that trigger's reach, for the places
    whose band (`marking.places[].distance_m`) ends farther than their trigger is found: a plan
    made without the trigger's reach (before `mark --reach` held it to it), or for another
    camera mode."""
    from ..marking import planned_distances
    out = {}
    for pid, (_, far) in planned_distances(lib).items():
        trigger = lib.places[pid].trigger
        if far > reach[trigger]:
            out[pid] = {"band_m": far, "trigger": trigger, "reach_m": reach[trigger]}
    return out


def print_findability(f):
    print("\nobjects: keypoints, found head-on up to (m), up to an angle of (deg, at 128 px)")
    w = max(len(o) for o in f["objects"]) + 2
    for oid, o in f["objects"].items():
        print(f"  {oid.ljust(w)}{o['keypoints']:6d}{o['reach_m']:8.1f}"
              f"{'' if o['max_angle_deg'] is None else o['max_angle_deg']:>8}")
    for o in f["objects"].values():
        if o["warning"]:
            print(f"warning: {o['warning']}")
    for p, r in f["without_weakest"].items():
        if not r["told_apart"]:
            print(f"warning: place {p} is not told apart when its weakest object "
                  f"({r['weakest']}) is missed")
    for a, b in f["lookalikes"]:
        print(f"warning: look-alike objects: {a}'s photo is found in {b}'s")
    from ..quality import one_picture_warning
    for p in f["one_picture"]:
        print(f"warning: {one_picture_warning(p)}")
    print(f"proposed voting order (most telling first): {', '.join(f['proposed_order'])}")
    print("triggers: found head-on up to (m; detectability.trigger_reach): " + ", ".join(
        f"{t} {r:g}" for t, r in f["triggers"].items()))
    for trigger, reach in f["triggers"].items():  # one line a trigger: a plan has many places
        late = {p: b["band_m"] for p, b in f["beyond_reach"].items() if b["trigger"] == trigger}
        if late:
            places = f"{len(late)} place{'s' if len(late) > 1 else ''}"
            print(f"warning: the planned bands of {places} end beyond the {reach:g} m "
                  f"at which their trigger '{trigger}' is found head-on ("
                  + ", ".join(f"{p} {far:g} m" for p, far in late.items())
                  + "): `evaluate` kidnaps them farther than it is found; plan again with "
                  "`mark --reach`")