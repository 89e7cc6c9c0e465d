#!/usr/bin/env python3
"""The goal campaign (issue 8) in any building at 1280x720 (Broun Hall by default); prints the
README's table.

Runs, each into its own directory under --out:
  pnp/       random (in view), offcentre, covered, adversarial and mcl with the default PnP model
  thesis/    random and offcentre with the thesis's distance/arc model, for comparison
  anywhere/  random free poses, the robot turning to search

    python3 bench/campaign.py [--building broun_hall] [--random 200] [--seed 1]
        [--out /tmp/kidnap_campaign]
    python3 bench/campaign.py --world W.yaml --library L.yaml [--map M.yaml] ...

--building is a folder of config/: its world.yaml and library.yaml, or, for a building `world`
made from its map (config/broun_hall_marked), its world_library.yaml (with the drawn pictures'
photos) and map.yaml, the map the robot localizes against. The thesis's column is printed only
for the thesis's own library.

Each part is also one `kidnap_recovery evaluate` command (printed), since every campaign's trials
depend only on the seed, the campaign and the trial number.
"""
import argparse
import os
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "src"))

from kidnap_recovery.evaluation import command_line, evaluate  # noqa: E402
from kidnap_recovery.evaluation.report import THESIS  # noqa: E402
from kidnap_recovery.evaluation.views import is_thesis_library  # noqa: E402
from kidnap_recovery.library import Library  # noqa: E402

ROOT = os.path.join(HERE, "..")


def building_files(name):
    """(world, library, map or None) of config/<name>/."""
    base = os.path.relpath(os.path.join(ROOT, "config", name))
    world = os.path.join(base, "world.yaml")
    made = os.path.join(base, "world_library.yaml")  # `world` made it from the map
    if os.path.isfile(made):
        return world, made, os.path.join(base, "map.yaml")
    return world, os.path.join(base, "library.yaml"), None


def run(files, out, seed, counts, **kw):
    world, lib, map_path = files
    t0 = time.perf_counter()
    s = evaluate(world, lib, max(counts.values()), seed, out, campaigns=list(counts),
                 trials_per_campaign=counts, map_path=map_path, **kw)
    for c, n in counts.items():
        print("  " + command_line(world, lib, n, seed, out, campaigns=[c],
                                  pose_model=kw.get("pose_model", "pnp"),
                                  anywhere=kw.get("anywhere", False), map_path=map_path))
    print(f"  ({time.perf_counter() - t0:.0f} s)", flush=True)
    return s


def fmt(v, f="{:.3f}"):
    return "–" if v is None else f.format(v)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--random", type=int, default=200, help="random in-view kidnaps")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--out", default="/tmp/kidnap_campaign")
    ap.add_argument("--building", default="broun_hall", help="a folder of config/")
    ap.add_argument("--world", help="a world file instead of --building's (with --library)")
    ap.add_argument("--library", help="the library for --world")
    ap.add_argument("--map", help="map_server YAML the robot localizes against (with --world)")
    args = ap.parse_args()
    if (args.world is None) != (args.library is None):
        ap.error("--world and --library go together")
    files = ((args.world, args.library, args.map) if args.world else
             building_files(args.building))
    name = (os.path.splitext(os.path.basename(args.world))[0] if args.world else
            args.building)
    thesis_column = is_thesis_library(Library.load(files[1]))
    n = args.random
    print("Commands:")
    pnp = run(files, os.path.join(args.out, "pnp"), args.seed,
              {"random": n, "offcentre": max(8, n // 5), "covered": max(15, 3 * 15 * n // 200),
               "adversarial": max(21, 3 * 21 * n // 200), "mcl": n})
    thesis = run(files, os.path.join(args.out, "thesis"), args.seed,
                 {"random": max(6, 3 * n // 10), "offcentre": max(8, n // 5)},
                 pose_model="thesis")
    anywhere = run(files, os.path.join(args.out, "anywhere"), args.seed,
                   {"random": max(6, n // 5)},
                   anywhere=True)

    c = pnp["campaigns"]
    print(f"\n### Within the field of view, {name}, 1280x720 ({pnp['trials']} random "
          f"kidnaps, seed {args.seed})\n")
    real = " thesis (real robot) |" if thesis_column else ""
    print(f"| measure | PnP (default) | thesis model | goal |{real}")
    print("|---|---:|---:|---:|" + ("---|" if thesis_column else ""))

    def row(label, *cells, thesis_figure=""):
        print(f"| {label} | " + " | ".join(cells) + " |"
              + (f" {thesis_figure} |" if thesis_column else ""))

    for goal, g in pnp["goals"].items():
        tg = thesis["goals"][goal]
        f = "{:.1%}" if goal in ("recognition", "wrong place") else "{:.3f}"
        row(goal, f"{fmt(g['value'], f)}{'' if g['met'] else ' (missed)'}", fmt(tg['value'], f),
            str(g["goal"]), thesis_figure=THESIS[goal])
    row("recovered (published)", f"{pnp['recovery_rate']:.1%}", f"{thesis['recovery_rate']:.1%}",
        "")
    row("position error p95 / max (m)", f"{fmt(pnp['position_error_m']['p95'])} / "
        f"{fmt(pnp['position_error_m']['max'])}", f"{fmt(thesis['position_error_m']['p95'])} / "
        f"{fmt(thesis['position_error_m']['max'])}", "", thesis_figure="1.38 max (§4.3.1)")
    row("latency p95 (s)", fmt(pnp['latency_s']['p95']), fmt(thesis['latency_s']['p95']), "")
    print("\n| other campaign | trials | right place | failures | wrong places (published) |")
    print("|---|---:|---:|---:|---:|")
    for campaign in ("offcentre", "covered", "adversarial"):
        s = c[campaign]
        print(f"| {campaign} | {s['trials']} | {s['recognition_rate']:.1%} | {s['failures']} | "
              f"{s['wrong_places']} ({s['wrong_places_published']}) |")
    a = anywhere["campaigns"]["random"]
    v = a.get("in_view", a)
    print(f"| anywhere (search by turning) | {a['trials']} | {a['recognition_rate']:.1%} "
          f"(in view: {v['trials']}, {fmt(v['recognition_rate'], '{:.1%}')}) | "
          f"{a['statuses'].get('no_trigger', 0)} saw no trigger | {a['wrong_places']} "
          f"({a['wrong_places_published']}) |")
    m = pnp["mcl"]
    print(f"\nMCL global localization on the same {m['trials']} kidnaps and scans: true pose "
          f"{m['counts']['true']}, wrong pose {m['counts']['twin'] + m['counts']['wrong']} "
          f"({m['counts']['twin']} the half-turn twin), none {m['counts']['none']}; median "
          f"{fmt(m['time_to_settle_s']['median'], '{:.1f}')} s of driving to settle. Recovery: "
          f"one frame, {pnp['latency_s']['p50']:.2f} s.")
    print(f"\nReports: {args.out}/{{pnp,thesis,anywhere}}/report.md")


if __name__ == "__main__":
    main()
