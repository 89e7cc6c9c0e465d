#!/usr/bin/env python3
"""Random and adversarial campaigns in a shipped building over several seeds: mean and min-max.

    python3 bench/buildings.py [--building atrium_hall] [--seeds 1 2 3] [--trials 60]
        [--out /tmp/kidnap_buildings] [--jobs 1]

Each seed's run is one `kidnap_recovery evaluate` command (printed), into --out/<building>/s<seed>;
a building `kidnap_recovery world` made from its map (config/broun_hall_marked) runs with the
library it wrote (world_library.yaml) against that map, as bench/campaign.py does;
--jobs runs that many seeds at once (each in its own process).
"""
import argparse
import os
import sys
from concurrent.futures import ProcessPoolExecutor
from functools import partial

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "src"))

sys.path.insert(0, HERE)  # campaign.py's building files
from campaign import building_files  # noqa: E402
from kidnap_recovery.evaluation import command_line, evaluate  # noqa: E402

CAMPAIGNS = ("random", "adversarial")
ROWS = (  # label, figure of a campaign's summary, format
    ("recognition (trials with a place to name)", lambda s: s["recognition_rate"], "{:.1%}"),
    ("trials with a place to name", lambda s: s["answerable"], "{:.0f}"),
    ("right answers (the place, or none where none is to name)",
     lambda s: s["right_answer_rate"], "{:.1%}"),
    ("misses with only poor objects left to tell the place",
     lambda s: s.get("misses_without_detectable_telling_object"), "{:.0f}"),
    ("ties the camera left (Recoverer._scan_tiebreak)",
     lambda s: s.get("scan_tiebreaks"), "{:.1f}"),
    ("told apart by the scan", lambda s: s.get("told_by_scan"), "{:.1f}"),
    ("wrong places", lambda s: s["wrong_places"], "{:.0f}"),
    ("wrong places published", lambda s: s["wrong_places_published"], "{:.0f}"),
    ("gross errors (> 0.5 m or 10°)", lambda s: s["gross_errors"], "{:.0f}"),
    ("confidently wrong", lambda s: s["confidently_wrong"], "{:.0f}"),
    ("truth in the published 95 % ellipse", lambda s: s["covariance_coverage"]["position"],
     "{:.1%}"),
    ("position error mean (m)", lambda s: s["position_error_m"]["mean"], "{:.3f}"),
    ("heading error mean (°)", lambda s: s["heading_error_deg"]["mean"], "{:.2f}"),
    ("latency p50 (s)", lambda s: s["latency_s"]["p50"], "{:.3f}"),
    ("latency p95 (s)", lambda s: s["latency_s"]["p95"], "{:.3f}"),
)


def spread(values, fmt):
    v = [x for x in values if x is not None]
    if not v:
        return "–"
    return f"{fmt.format(sum(v) / len(v))} ({fmt.format(min(v))}–{fmt.format(max(v))})"


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--building", default="atrium_hall", help="a folder of config/")
    ap.add_argument("--seeds", type=int, nargs="+", default=[1, 2, 3])
    ap.add_argument("--trials", type=int, default=60, help="kidnaps per campaign and seed")
    ap.add_argument("--out", default="/tmp/kidnap_buildings")
    ap.add_argument("--jobs", type=int, default=1, help="seeds run at once")
    args = ap.parse_args()
    world, lib, map_path = building_files(args.building)
    outs = [os.path.join(args.out, args.building, f"s{seed}") for seed in args.seeds]
    print("Commands:")
    for seed, out in zip(args.seeds, outs):
        print("  " + command_line(world, lib, args.trials, seed, out, campaigns=CAMPAIGNS,
                                  map_path=map_path), flush=True)
    with ProcessPoolExecutor(max_workers=args.jobs) as pool:
        runs = list(pool.map(partial(evaluate, world, lib, args.trials, campaigns=CAMPAIGNS,
                                     map_path=map_path), args.seeds, outs))
    seeds = ", ".join(map(str, args.seeds))
    print(f"\n### {args.building}, 1280x720: {args.trials} trials per campaign, seeds {seeds}; "
          "mean (min–max over seeds)\n")
    print("| measure | " + " | ".join(CAMPAIGNS) + " |")
    print("|---|" + "---:|" * len(CAMPAIGNS))
    for label, get, fmt in ROWS:
        cells = [spread([get(r["campaigns"][c]) for r in runs], fmt) for c in CAMPAIGNS]
        print(f"| {label} | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()
