"""`kidnap_recovery world`: a simulated building from a map_server map (and a library's markers
and objects hung on its walls), for `render`, `evaluate` and the simulator node. The rules are
in docs/world_format.md ("A world from your map")."""
import os
import time

import yaml

from ..errors import InputError
from .mark import pair_arg


def add_parser(subparsers):
    p = subparsers.add_parser("world", help="make a world file from a map (+ a library)",
                              description=__doc__)
    p.add_argument("--map", required=True, help="map_server YAML (the map SLAM made)")
    p.add_argument("--library", help="library whose places (triggers, second markers, objects) "
                                     "are hung on the walls")
    p.add_argument("--start", type=pair_arg, metavar="X,Y",
                   help="the robot's start in the map frame (default: the largest room's seed)")
    p.add_argument("-o", "--output", required=True, help="world YAML to write")
    p.set_defaults(func=run)


def run(args):
    from ..gridmap import GridMap
    from ..library import Library
    from ..mapworld import build, MapWorldError
    from ..sim.geometry import point_segment_distance
    from ..footprint import ROBOT_RADIUS

    t0 = time.perf_counter()
    grid = GridMap.load(args.map)
    library = Library.load(args.library, check_images=False) if args.library else None
    out_dir = os.path.dirname(os.path.abspath(args.output))
    if not os.path.isdir(out_dir):
        raise InputError(f"-o {args.output}: directory {out_dir} does not exist")
    name = os.path.splitext(os.path.basename(args.output))[0]
    start = None
    if args.start is not None:
        start = (*args.start, 0.0)
    mw = build(grid, library, out_dir, name=name, start=start)
    if start is not None:
        clear = float(point_segment_distance(start[0], start[1], mw.walls.segments.T).min())
        inside = grid.value_at(start[0], start[1]) == 0 and mw.walls.free[
            tuple(int(v) for v in grid.world_to_cell(start[0], start[1]))]
        if not inside or clear < ROBOT_RADIUS:
            raise MapWorldError(args.map, "--start", f"({start[0]:g}, {start[1]:g}) is in or "
                                f"against a wall ({clear:.2f} m from the nearest) or off the floor")
    library_out = None
    if mw.library is not None:
        library_out = os.path.join(out_dir, f"{name}_library.yaml")
        mw.library.save(library_out)
    try:
        with open(args.output, "w") as f:
            f.write(f"# made by `kidnap_recovery world --map {args.map}"
                    + (f" --library {args.library}" if args.library else "") + "`\n")
            yaml.safe_dump(mw.data, f, sort_keys=False, default_flow_style=None)
    except OSError as e:
        raise InputError(f"-o {args.output}: cannot write: {e.strerror}") from None
    segments = len(mw.walls.segments)
    print(f"{args.output}: {len(mw.walls.polylines)} walls, {segments} segments (traced "
          f"{mw.walls.traced_points} boundary points), {len(mw.data['rooms'])} rooms, "
          f"{len(mw.hung)} pictures; {time.perf_counter() - t0:.1f} s")
    generated = sorted({h.label for h in mw.hung if h.generated})
    if generated:
        print(f"generated pictures (the library had none): {', '.join(generated)}")
    if library_out:
        print(f"the library as hung (poses on the traced walls, moved up to {mw.moved_m:.3f} m; "
              f"photos): {library_out}")
    return 0
