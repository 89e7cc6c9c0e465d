"""`kidnap_recovery map`: the occupancy grid map (map_server's PGM + YAML) of a world file."""
from ..errors import InputError


def add_parser(subparsers):
    p = subparsers.add_parser("map", help="generate the occupancy grid map of a world file",
                              description=__doc__)
    p.add_argument("--world", required=True, help="world file (config/<building>/world.yaml)")
    p.add_argument("-o", "--output", required=True,
                   help="map YAML to write; the PGM goes next to it with the same base name")
    p.add_argument("--resolution", type=float, default=0.05, help="metres per cell (default 0.05)")
    p.add_argument("--wall-thickness", type=float, default=0.10,
                   help="how thick walls are drawn, metres (default 0.10)")
    p.set_defaults(func=run)


def run(args):
    from ..sim.world import World, WorldError

    world = World.load(args.world)
    if not args.resolution > 0 or not args.wall_thickness > 0:
        raise WorldError(args.world, "", "--resolution and --wall-thickness must be positive")
    grid = world.to_gridmap(args.resolution, args.wall_thickness)
    try:
        grid.save(args.output)
    except OSError as e:
        raise InputError(f"-o {args.output}: cannot write: {e.strerror}") from None
    print(f"{args.output}: {grid.width}x{grid.height} cells at {grid.resolution} m, "
          f"origin {grid.origin[0]:.2f},{grid.origin[1]:.2f}")
    return 0
