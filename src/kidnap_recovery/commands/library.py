"""`kidnap_recovery library show LIB`: the place x object matrix (the thesis's Table 10) and the
pairwise set distances with the library quality figure (§3.1.2); with a layout, where each
object hangs and how far from its marker."""
import json
import math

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
    show.add_argument("--json", action="store_true", help="machine-readable output")
    show.set_defaults(func=show_library)


def show_library(args):
    lib = Library.load(args.library, check_images=not args.no_images)
    if args.map:
        lib.check_against(GridMap.load(args.map))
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
            "quality": quality, "layout": layout_distances(lib),
        }, indent=2))
        return 0
    print(f"library {lib.name}: {len(places)} places, {len(lib.objects)} objects, "
          f"{len(lib.triggers)} trigger(s)")
    w = max([len(o) for o in lib.objects] + [len("trigger")]) + 2
    print("".ljust(w) + "".join(p.rjust(8) for p in places))
    print("trigger".ljust(w) + "".join(lib.places[p].trigger[:7].rjust(8) for p in places))
    for o, row in zip(lib.objects, matrix):
        print(o.ljust(w) + "".join(str(v).rjust(8) for v in row))
    print("\nset distances D = 1 - NS/(NA + NB - NS):")
    print("".ljust(4) + "".join(p.rjust(8) for p in places))
    for a in places:
        cells = []
        for b in places:
            d = 0.0 if a == b else dist.get((a, b), dist.get((b, a)))
            cells.append(f"{d:8.4f}")
        print(a.ljust(4) + "".join(cells))
    if quality["mean"] is not None:
        print(f"\nquality: mean pairwise distance {quality['mean']:.4f}, "
              f"smallest {quality['min']:.4f}")
    layout = layout_distances(lib)
    if layout:
        print("\nlayout: each object's distance to its place's marker (m)")
        for pid, objs in layout.items():
            print(f"  {pid}: " + ", ".join(f"{o} {d:.2f}" for o, d in objs.items()))
    return 0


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
