#!/usr/bin/env python3
"""The goal campaign (issue 8) in Broun Hall at 1280x720; prints the README's table.

Runs, each into its own directory under --out:
  pnp/       random (in view), offcentre, covered, adversarial and mcl with the default PnP model
  thesis/    random and offcentre with the thesis's distance/arc model, for comparison
  anywhere/  random free poses, the robot turning to search

    python3 bench/campaign.py [--random 200] [--seed 1] [--out /tmp/kidnap_campaign]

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

ROOT = os.path.join(HERE, "..")
WORLD = os.path.relpath(os.path.join(ROOT, "config", "broun_hall", "world.yaml"))
LIB = os.path.relpath(os.path.join(ROOT, "config", "broun_hall", "library.yaml"))


def run(out, seed, counts, **kw):
    t0 = time.perf_counter()
    s = evaluate(WORLD, LIB, max(counts.values()), seed, out, campaigns=list(counts),
                 trials_per_campaign=counts, **kw)
    for c, n in counts.items():
        print("  " + command_line(WORLD, LIB, n, seed, out, campaigns=[c],
                                  pose_model=kw.get("pose_model", "pnp"),
                                  anywhere=kw.get("anywhere", False)))
    print(f"  ({time.perf_counter() - t0:.0f} s)", flush=True)
    return s


def fmt(v, f="{:.3f}"):
    return "–" if v is None else f.format(v)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--random", type=int, default=200, help="random in-view kidnaps")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--out", default="/tmp/kidnap_campaign")
    args = ap.parse_args()
    n = args.random
    print("Commands:")
    pnp = run(os.path.join(args.out, "pnp"), args.seed,
              {"random": n, "offcentre": max(8, n // 5), "covered": max(15, 3 * 15 * n // 200),
               "adversarial": max(21, 3 * 21 * n // 200), "mcl": n})
    thesis = run(os.path.join(args.out, "thesis"), args.seed,
                 {"random": max(6, 3 * n // 10), "offcentre": max(8, n // 5)},
                 pose_model="thesis")
    anywhere = run(os.path.join(args.out, "anywhere"), args.seed, {"random": max(6, n // 5)},
                   anywhere=True)

    c = pnp["campaigns"]
    print(f"\n### Within the field of view, Broun Hall, 1280x720 ({pnp['trials']} random "
          f"kidnaps, seed {args.seed})\n")
    print("| measure | PnP (default) | thesis model | goal | thesis (real robot) |")
    print("|---|---:|---:|---:|---|")
    for name, g in pnp["goals"].items():
        tg = thesis["goals"][name]
        rate = name in ("recognition", "wrong place")
        f = "{:.1%}" if rate else "{:.3f}"
        print(f"| {name} | {fmt(g['value'], f)}{'' if g['met'] else ' (missed)'} | "
              f"{fmt(tg['value'], f)} | {g['goal']} | {THESIS[name]} |")
    print(f"| recovered (published) | {pnp['recovery_rate']:.1%} | "
          f"{thesis['recovery_rate']:.1%} | | |")
    print(f"| position error p95 / max (m) | {fmt(pnp['position_error_m']['p95'])} / "
          f"{fmt(pnp['position_error_m']['max'])} | {fmt(thesis['position_error_m']['p95'])} / "
          f"{fmt(thesis['position_error_m']['max'])} | | 1.38 max (§4.3.1) |")
    print(f"| latency p95 (s) | {fmt(pnp['latency_s']['p95'])} | "
          f"{fmt(thesis['latency_s']['p95'])} | | |")
    print("\n| other campaign | trials | right place | failures | wrong places (published) |")
    print("|---|---:|---:|---:|---:|")
    for name in ("offcentre", "covered", "adversarial"):
        s = c[name]
        print(f"| {name} | {s['trials']} | {s['recognition_rate']:.1%} | {s['failures']} | "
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
