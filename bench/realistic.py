#!/usr/bin/env python3
"""The ideal and realistic profiles side by side, per building, over seeds; and what each
realistic part costs alone (issue 17).

For every config/*/world.yaml with a library beside it (world_library.yaml, else
library.yaml), runs the random campaign under `ideal`, `realistic` and (unless --no-parts) each
realistic part alone, for each seed; prints
the tables (mean and min-max over the seeds) and writes OUT/summary.json and OUT/report.md.
"Recognition, clear view" (with clutter): among the trials within the field of view past the
people and boxes too (the evaluation's `in_view`: the trigger wholly seen, each object at least
half, in the trial's own frame, walkers where it shows them).

    nice -n 10 python3 bench/realistic.py [--seeds 1,2,3,4,5] [--trials 200] [--out DIR]
                                          [--building NAME ...] [--no-parts]

Each run is also one `kidnap_recovery evaluate ... --profile/--perturb` command (printed), and
its own summary.json, trials.csv and report.md are under OUT/<building>/<profile>/seed<N>.
"""
import argparse
import csv
import glob
import json
import os
import sys
import time


HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "src"))
import kidnap_recovery  # noqa: E402,F401  before numpy: one BLAS thread (its __init__)
import numpy as np  # noqa: E402

from kidnap_recovery.evaluation import evaluate  # noqa: E402
from kidnap_recovery.evaluation.realistic import PARTS, Profile  # noqa: E402

ROOT = os.path.relpath(os.path.join(HERE, ".."))
WRONG = (0.5, 10.0)  # a published pose this far off (m, degrees) is confidently wrong
# issue 17's goals for the realistic profile: (measure, bound, sense)
REALISTIC_GOALS = [("recognition", 0.95, ">="), ("confidently wrong", 0, "<="),
                   ("position error mean (m)", 0.10, "<="), ("heading error mean (deg)", 1.0, "<="),
                   ("latency p50 (s)", 0.15, "<=")]
MEASURES = ["recognition", "recognition, clear view", "wrong places", "confidently wrong",
            "position error mean (m)",
            "heading error mean (deg)", "latency p50 (s)"]


def buildings(names=None):
    """(name, world, library) of every shipped building with a library (or of those named):
    the library `kidnap_recovery world` wrote beside its world (world_library.yaml: markers
    where they hang, generated photos) where there is one, else library.yaml."""
    out = []
    for world in sorted(glob.glob(os.path.join(ROOT, "config", "*", "world.yaml"))):
        folder = os.path.dirname(world)
        lib = next((p for p in (os.path.join(folder, f) for f in ("world_library.yaml",
                                                                   "library.yaml"))
                    if os.path.isfile(p)), "")
        name = os.path.basename(folder)
        if lib and (not names or name in names):
            out.append((name, world, lib))
    unknown = set(names or ()) - {b[0] for b in out}
    if unknown:
        sys.exit(f"--building: no config/{sorted(unknown)[0]}/ with a world.yaml and a "
                 "library.yaml")
    return out


def _num(v):
    return float(v) if v not in ("", None) else None


def confidently_wrong(rows):
    """Published answers that are wrong: a wrong place, or a pose WRONG off."""
    n = 0
    for r in rows:
        if r["published"] != "True":
            continue
        pos, head = _num(r["position_error_m"]), _num(r["heading_error_deg"])
        n += (r["outcome"] == "wrong_place"
              or (pos is not None and (pos > WRONG[0] or head > WRONG[1])))
    return n


def clear_view_recognition(summary, profile):
    """Recognition among the trials in the field of view past people and boxes too (None
    without clutter; the whole campaign's when every trial was)."""
    if "clutter" not in profile.parts:
        return None
    return summary["campaigns"]["random"].get("in_view", summary)["recognition_rate"]


def measures(summary, out_dir, profile):
    with open(os.path.join(out_dir, "trials.csv")) as f:
        rows = list(csv.DictReader(f))
    return {"recognition": summary["recognition_rate"],
            "recognition, clear view": clear_view_recognition(summary, profile),
            "wrong places": summary["wrong_places"],
            "confidently wrong": confidently_wrong(rows),
            "position error mean (m)": summary["position_error_m"]["mean"],
            "heading error mean (deg)": summary["heading_error_deg"]["mean"],
            "latency p50 (s)": summary["latency_s"]["p50"]}


def spread(values):
    v = [x for x in values if x is not None]
    if not v:
        return {"mean": None, "min": None, "max": None}
    return {"mean": float(np.mean(v)), "min": float(np.min(v)), "max": float(np.max(v))}


def shown(measure, s):
    if s["mean"] is None:
        return "–"
    if measure.startswith("recognition"):
        return f"{s['mean']:.1%} ({s['min']:.1%}–{s['max']:.1%})"
    if measure in ("wrong places", "confidently wrong"):
        return f"{s['mean']:.1f} ({s['min']:.0f}–{s['max']:.0f})"
    fmt = "{:.2f}" if "heading" in measure else "{:.3f}"
    return f"{fmt.format(s['mean'])} ({fmt.format(s['min'])}–{fmt.format(s['max'])})"


def met(value, bound, sense):
    return value is not None and (value >= bound if sense == ">=" else value <= bound)


def table(rows, header):
    out = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    out += ["| " + " | ".join(r) + " |" for r in rows]
    return out


def run_all(args, campaign="random", run_parts=True):
    """{building: {profile: {"seeds": {seed: measures or the summary's block}, ...}}}."""
    profiles = [("ideal", None), ("realistic", None)]
    if run_parts:
        profiles += [(p, [p]) for p in PARTS]
    result = {}
    for name, world, lib in buildings(args.building):
        result[name] = {}
        for label, perturb in profiles:
            profile = Profile.named("ideal" if perturb else label, perturb)
            runs = {}
            for seed in args.seeds:
                out = os.path.join(args.out, name, label, f"seed{seed}")
                t0 = time.perf_counter()
                s = evaluate(world, lib, args.trials, seed, out, campaigns=[campaign],
                             profile=profile)
                print(f"  {s['settings']['command']}  ({time.perf_counter() - t0:.0f} s)",
                      flush=True)
                runs[seed] = (measures(s, out, profile)
                              if campaign == "random"
                              else s["campaigns"][campaign]["side_by_side"])
            result[name][label] = runs
    return result


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--seeds", default="1,2,3,4,5", type=lambda t: [int(s) for s in t.split(",")])
    ap.add_argument("--trials", type=int, default=200)
    ap.add_argument("--out", default="/tmp/kidnap_realistic")
    ap.add_argument("--no-parts", action="store_true", help="only ideal and realistic")
    ap.add_argument("--building", action="append", metavar="NAME",
                    help="config/NAME only (repeatable; default: every shipped building)")
    args = ap.parse_args()
    print("Commands:")
    runs = run_all(args, run_parts=not args.no_parts)
    summary, report = {"seeds": args.seeds, "trials": args.trials, "buildings": {}}, [
        "# The ideal and realistic profiles side by side (random campaign)\n",
        f"`python3 bench/realistic.py --seeds {','.join(map(str, args.seeds))} --trials "
        f"{args.trials}{''.join(f' --building {b}' for b in args.building or ())}"
        f"{' --no-parts' if args.no_parts else ''}`: mean (min–max) over the seeds. Confidently wrong: a wrong place "
        f"published, or a published pose more than {WRONG[0]:g} m or {WRONG[1]:g}° off.\n"]
    for building, by_profile in runs.items():
        spreads = {label: {m: spread(r[m] for r in seeds.values()) for m in MEASURES}
                   for label, seeds in by_profile.items()}
        summary["buildings"][building] = {"profiles": spreads, "runs": by_profile}
        report.append(f"## {building}\n")
        report += table([[m, shown(m, spreads["ideal"][m]), shown(m, spreads["realistic"][m])]
                         for m in MEASURES], ["measure", "ideal", "realistic"])
        goals = {m: {"goal": f"{sense} {bound:g}", "mean": spreads["realistic"][m]["mean"],
                     "met": met(spreads["realistic"][m]["max" if sense == "<=" else "min"],
                                bound, sense)}
                 for m, bound, sense in REALISTIC_GOALS}
        summary["buildings"][building]["realistic_goals"] = goals
        report.append("\nIssue 17's goals with the realistic profile (met at every seed):\n")
        report += table([[m, g["goal"], shown(m, spreads["realistic"][m]),
                          "yes" if g["met"] else "**no**"] for m, g in goals.items()],
                        ["measure", "goal", "realistic", "met"])
        parts = [p for p in PARTS if p in spreads]
        if parts:
            ideal = spreads["ideal"]
            cost = sorted(parts, key=lambda p: -((ideal["recognition"]["mean"] or 0)
                                                 - (spreads[p]["recognition"]["mean"] or 0)
                                                 + (spreads[p]["position error mean (m)"]["mean"]
                                                    or 0)))
            report.append("\nEach part alone (the others off), costliest first (recognition "
                          "lost plus the mean position error):\n")
            report += table([[p] + [shown(m, spreads[p][m]) for m in MEASURES] for p in cost],
                            ["part alone"] + MEASURES)
        report.append("")
    write_outputs(args.out, summary, report)


def write_outputs(out, summary, report):
    """OUT/summary.json and OUT/report.md; the report printed."""
    os.makedirs(out, exist_ok=True)
    with open(os.path.join(out, "summary.json"), "w") as f:
        json.dump(summary, f, indent=2)
    with open(os.path.join(out, "report.md"), "w") as f:
        f.write("\n".join(report) + "\n")
    print("\n".join(report))
    print(f"{out}/summary.json, {out}/report.md")


if __name__ == "__main__":
    main()
