#!/usr/bin/env python3
"""Our recovery against the fiducial peer (an AprilTag per place, aruco_detect / apriltag_ros)
on the same frames, under both profiles, per building, over seeds (issue 17).

    nice -n 10 python3 bench/fiducial.py [--seeds 1,2,3,4,5] [--trials 200] [--out DIR]
                                         [--building NAME ...]

Prints, per building and profile, both methods' figures by distance band (summed over the
seeds; the time ratio's mean and min-max over them) and writes OUT/summary.json, OUT/report.md.
"""
import argparse
import os
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)

from realistic import run_all, spread, table, write_outputs  # noqa: E402


def merged(blocks):
    """Band figures over seeds: trials and counts summed, means weighted by their counts."""
    def one(bs):
        out = {"trials": sum(b["trials"] for b in bs)}
        for who in ("ours", "peer"):
            rate = "recovered_rate" if who == "ours" else "detection_rate"
            n = [b["trials"] * (b[who][rate] or 0) for b in bs]
            out[who] = {rate: sum(n) / out["trials"] if out["trials"] else None,
                        "confidently_wrong": sum(b[who]["confidently_wrong"] for b in bs)}
            if who == "peer":
                out[who]["wrong_ids"] = sum(b[who]["wrong_ids"] for b in bs)
            for key in ("position_error_m", "heading_error_deg"):
                pairs = [(b[who][key]["mean"], b[who][key]["n"]) for b in bs
                         if b[who][key]["n"]]
                w = sum(k for _, k in pairs)
                out[who][key] = sum(m * k for m, k in pairs) / w if w else None
        return out
    bands = sorted({k for b in blocks for k in b["bands"]}, key=lambda k: float(k.split("-")[0]))
    return {"all": one(blocks),
            **{k: one([b["bands"][k] for b in blocks if k in b["bands"]]) for k in bands}}


def f(v, fmt="{:.3f}"):
    return "–" if v is None else fmt.format(v)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--seeds", default="1,2,3,4,5", type=lambda t: [int(s) for s in t.split(",")])
    ap.add_argument("--trials", type=int, default=200)
    ap.add_argument("--out", default="/tmp/kidnap_fiducial")
    ap.add_argument("--building", action="append", metavar="NAME",
                    help="config/NAME only (repeatable; default: every shipped building)")
    args = ap.parse_args()
    print("Commands:")
    runs = run_all(args, campaign="fiducial", run_parts=False)
    summary = {"seeds": args.seeds, "trials": args.trials, "buildings": {}}
    report = ["# Our recovery against an AprilTag per place, on the same frames\n",
              f"`python3 bench/fiducial.py --seeds {','.join(map(str, args.seeds))} --trials "
              f"{args.trials}`: counts summed over the seeds, errors their means (each "
              "method's own recovered trials); confidently wrong: a wrong place or id "
              "published, or a pose more than 0.5 m or 10° off.\n"]
    for building, by_profile in runs.items():
        summary["buildings"][building] = {}
        for label, seeds in by_profile.items():
            blocks = list(seeds.values())
            ratio = spread(b["time_per_frame_s"]["ratio"] for b in blocks)
            bands = merged(blocks)
            times = {k: float(np.mean([b["time_per_frame_s"][k] for b in blocks]))
                     for k in ("ours_p50", "peer_p50")}
            summary["buildings"][building][label] = {"bands": bands, "time_ratio": ratio,
                                                     "time_per_frame_s": times}
            report.append(f"## {building}, {label} profile\n")
            report.append(f"Time per frame (p50, mean over seeds): ours {times['ours_p50']:.3f} "
                          f"s, the peer's {times['peer_p50']:.4f} s; ratio "
                          f"{f(ratio['mean'], '{:.1f}')} ({f(ratio['min'], '{:.1f}')}–"
                          f"{f(ratio['max'], '{:.1f}')}).\n")
            rows = []
            for name, b in bands.items():
                o, p = b["ours"], b["peer"]
                rows.append([name, str(b["trials"]), f(o["recovered_rate"], "{:.1%}"),
                             str(o["confidently_wrong"]), f(o["position_error_m"]),
                             f(o["heading_error_deg"], "{:.2f}"),
                             f(p["detection_rate"], "{:.1%}"), str(p["wrong_ids"]),
                             str(p["confidently_wrong"]), f(p["position_error_m"]),
                             f(p["heading_error_deg"], "{:.2f}")])
            report += table(rows, ["distance (m)", "trials", "ours: recovered",
                                   "ours: confidently wrong", "ours: position (m)",
                                   "ours: heading (°)", "peer: detected", "peer: wrong ids",
                                   "peer: confidently wrong", "peer: position (m)",
                                   "peer: heading (°)"])
            report.append("")
    write_outputs(args.out, summary, report)


if __name__ == "__main__":
    main()
