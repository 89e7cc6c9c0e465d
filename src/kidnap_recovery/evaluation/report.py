"""The outputs of an evaluation: summary.json, trials.csv, report.md and the PNG plots (cv2).

report.md lays its tables out as the thesis's (Table 11 per place, Table 13 off the centre line,
§4.3.2 covered objects) and, in the thesis's building (settings["thesis_building"]), quotes the
thesis's own figures with their source beside them.
"""
import csv
import json
import math
import os

import cv2
import numpy as np

from ..gridmap import FREE, OCCUPIED
from ..recovery import GROSS_ERROR_DEG, GROSS_ERROR_M
from . import fiducial
from .scoring import (FAILURE, GOALS, GROSS_ERROR, RECOVERED_OUTCOME, WRONG_PLACE, goals,
                      named_right, stats, summarize)

# Thesis Table 11 (§4.3.1): place, vote weighting, confidence, distance, measured (mm), angle
# error (deg), coordinate error (mm); D's fourth trial (15 m) failed.
THESIS_TABLE_11 = [
    ("A", 0.5053, 1.0, 5773.88, 5760.0, 1.52, 176.78), ("A", 0.4926, 0.9852, 7420.58, 7442.0,
                                                         2.51, 490.43),
    ("A", 0.4938, 0.9876, 8988.92, 9000.0, 1.22, 176.14), ("B", 1.0, 1.0, 3429.02, 3467.0, 1.67,
                                                         11.18),
    ("B", 1.0, 1.0, 6820.32, 6806.0, 1.75, 359.34), ("B", 1.0, 1.0, 8046.75, 8110.5, 3.00, 518.52),
    ("C", 0.9077, 0.9077, 5401.23, 5422.0, 1.07, 130.00), ("C", 0.9062, 0.9062, 6650.39, 6671.0,
                                                           1.66, 225.85),
    ("D", 1.0, 1.0, 5672.96, 5702.0, 0.89, 340.66), ("D", 1.0, 1.0, 10099.56, 10005.0, 3.12,
                                                     1380.71),
    ("D", 1.0, 1.0, 6740.22, 6812.0, 1.50, 180.35), ("E", 1.0, 1.0, 4229.89, 4242.0, 0.65, 109.97),
    ("E", 1.0, 1.0, 6082.34, 6100.0, 1.27, 150.47), ("E", 1.0, 1.0, 7829.85, 7888.0, 2.7, 404.52),
    ("F", 1.0, 1.0, 3758.74, 3757.0, 1.5, 132.68), ("F", 1.0, 1.0, 5055.97, 5032.0, 2.3, 161.47),
]
THESIS_TRIALS_11 = {"A": 3, "B": 3, "C": 2, "D": 4, "E": 3, "F": 2}  # D: one failure at 15 m
# Thesis Table 13 (§4.3.2), place B: offset (mm), rotation (deg), distance, measured (mm), angle
# error (deg), coordinate error (m, from the table's 0.05 m map pixels)
THESIS_TABLE_13 = [
    (0, 0.0, 8097.85, 8083.0, 1.80, 0.046), (0, 8.2, 8152.87, 8083.0, 2.8, 0.071),
    (212, 0.0, 8060.87, 8086.0, 1.2, 0.250), (212, 5.8, 8082.5, 8086.0, 2.1, 0.249),
    (543, 0.0, 8063.02, 8099.0, 1.94, 0.532), (543, -7.0, 8072.0, 8099.0, 2.2, 0.531),
    (1035, 0.0, 8032.0, 8110.0, 2.6, 0.511), (1035, 5.7, 8046.75, 8110.0, 3.00, 0.519),
]
THESIS = {  # the thesis's headline figures and where they are
    "recognition": "16 of 17 (94 %), the failure at 15 m (Table 11, §4.3.1)",
    "wrong place": "none reported (Table 11)",
    "confidently wrong": "none reported; D at 10 m was 1.38 m off (Table 11)",
    "mean position error (m)": "0.309 mean, 1.38 max (§4.3.1 item 3; 0.31, §5.1)",
    "mean heading error (deg)": "< 3.5 (§5.1); all < 5 (§4.3.1 item 5)",
    "distance error (%)": "< 1 %, max 98.56 mm at 10 m (§4.3.1 item 2)",
    "covariance coverage (95 % ellipse)": "not measured (§3.4.2: a shared σ)",
    "latency p50 (s)": "1.199-1.332 per recovery (§4.3.3, Figure 22)",
}
CSV_FIELDS = (
    "campaign", "trial", "case", "true_place", "places_in_view", "place", "outcome", "status",
    "published", "in_view", "answerable", "answerable_by_detectable", "trigger_hidden",
    "trigger_distance_m", "views", "drive_legs", "driven_m", "approaches", "approached_m",
    "weight",
    "confidence", "objects_tested", "true_x", "true_y", "true_yaw",
    "est_x", "est_y", "est_yaw", "distance_true_m", "distance_est_m", "distance_error_m",
    "distance_error_pct", "position_error_m", "heading_error_deg", "marker_position_error_m",
    "marker_heading_error_deg", "position_d2", "heading_z", "marker_position_d2",
    "confidently_wrong", "scan_agreement", "scan_beams", "scan_alias", "scan_tiebreak",
    "offset_m", "rotation_deg", "latency_s", "t_recognition_trigger", "t_recognition_describe",
    "t_recognition_vote", "t_recognition_confirm", "t_pose", "t_scan", "t_scan_tiebreak",
    "mcl_outcome", "mcl_time_s", "mcl_updates", "mcl_compute_s", "mcl_position_error_m",
    "mcl_heading_error_deg", "peer_id", "peer_outcome", "peer_position_error_m",
    "peer_heading_error_deg", "peer_time_s", "reason")
PLACE_BGR = [(200, 80, 0), (0, 140, 255), (40, 170, 40), (40, 40, 220), (180, 60, 180),
             (120, 120, 0), (0, 180, 180)]


def mcl_summary(records):
    n = len(records)
    done = [r for r in records if r["mcl_outcome"] != "none"]
    count = {k: sum(r["mcl_outcome"] == k for r in records) for k in ("true", "twin", "wrong",
                                                                    "none")}
    return {"trials": n, **{f"{k}_rate": (v / n if n else None) for k, v in count.items()},
            "counts": count, "time_to_settle_s": stats(r["mcl_time_s"] for r in done),
            "updates_to_settle": stats(r["mcl_updates"] for r in done),
            "compute_s": stats(r["mcl_compute_s"] for r in records),
            "position_error_m": stats(r["mcl_position_error_m"] for r in records
                                      if r["mcl_outcome"] == "true")}


def approach_summary(records):
    """The trials whose robot drove to a trigger's head-on view (a view that saw the trigger
    published no pose), how many of them recovered, and the distance driven there."""
    went = [r for r in records if r.get("approaches")]
    return {"trials": len(went),
            "recovered": sum(r["outcome"] == RECOVERED_OUTCOME for r in went),
            "distance_m": stats(r["approached_m"] for r in went)}


def drive_summary(records):
    """How far the anywhere search drove: the trials that needed a leg (a full turn showed no
    usable view), how many of them recovered, the legs and the distance driven per trial."""
    driven = [r for r in records if r.get("drive_legs")]
    return {"trials_driven": len(driven),
            "recovered_after_driving": sum(r["outcome"] == RECOVERED_OUTCOME for r in driven),
            "legs": sum(r["drive_legs"] for r in driven),
            "distance_m": stats(r["driven_m"] for r in driven)}


def build_summary(by_campaign, settings):
    """summary.json: the first campaign's figures at the top level, every campaign's under
    "campaigns" (mcl's under "mcl")."""
    campaigns = {c: (mcl_summary(r) if c == "mcl" else summarize(r))
                 for c, r in by_campaign.items()}
    for c, recs in by_campaign.items():
        seen = [r for r in recs if r.get("in_view")]
        if c != "mcl" and len(seen) < len(recs):
            # the goal population: trials that had a trigger and its objects in view
            campaigns[c]["in_view"] = summarize(seen)
        if c == "fiducial":
            campaigns[c]["side_by_side"] = fiducial.side_by_side(recs)
        if c != "mcl" and settings.get("anywhere"):
            campaigns[c]["drives"] = drive_summary(recs)
        if c != "mcl":
            campaigns[c]["approaches"] = approach_summary(recs)
    main = next((c for c in by_campaign if c != "mcl"), None)
    top = dict(campaigns[main]) if main else {
        "trials": campaigns["mcl"]["trials"], "recognition_rate": None, "wrong_place_rate": None,
        **{k: stats([]) for k in ("position_error_m", "heading_error_deg", "distance_error_pct")},
        "latency_s": {"p50": None, "p95": None}, "per_place": {}, "per_stage_s": {}}
    top["campaign"] = main or "mcl"
    if main:
        top["goals"] = goals(top)
    if "mcl" in campaigns:
        top["mcl"] = campaigns["mcl"]
    top["campaigns"] = campaigns
    top["settings"] = settings
    return top


def write_all(out_dir, by_campaign, settings, gridmap):
    os.makedirs(out_dir, exist_ok=True)
    summary = build_summary(by_campaign, settings)
    with open(os.path.join(out_dir, "summary.json"), "w") as f:
        json.dump(summary, f, indent=2, sort_keys=False)
    rows = [r for recs in by_campaign.values() for r in recs]
    with open(os.path.join(out_dir, "trials.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=CSV_FIELDS, extrasaction="ignore")
        w.writeheader()
        for r in rows:
            w.writerow({k: _csv(r.get(k)) for k in CSV_FIELDS})
    scored = [r for c, recs in by_campaign.items() if c != "mcl" for r in recs]
    plots = {}
    if scored:
        plots["error_vs_distance"] = "error_vs_distance.png"
        cv2.imwrite(os.path.join(out_dir, plots["error_vs_distance"]), plot_errors(scored))
        plots["map"] = "map.png"
        cv2.imwrite(os.path.join(out_dir, plots["map"]), plot_map(gridmap, scored))
    with open(os.path.join(out_dir, "report.md"), "w") as f:
        f.write(report_md(summary, by_campaign, settings, plots))
    return summary


def _csv(v):
    if isinstance(v, float):
        return "" if math.isnan(v) else f"{v:.6g}"
    return "" if v is None else v


# -- report.md -----------------------------------------------------------------------------------
def _f(v, fmt="{:.3f}", none="–"):
    return none if v is None else fmt.format(v)


def _pct(v):
    return _f(v, "{:.1%}")


def report_md(summary, by_campaign, settings, plots):
    out = [f"# Evaluation: {settings['world_name']}\n",
           f"`{settings['command']}`\n",
           f"Library `{settings['library']}`, world `{settings['world']}`, camera "
           f"{settings['resolution']}, pose model `{settings['pose_model']}`, seed "
           f"{settings['seed']}. Latency is the recovery's own compute time per trial (all "
           "views), on this machine.\n"]
    camps = summary["campaigns"]
    thesis = settings.get("thesis_building", False)
    if summary.get("goals"):
        out.append(f"## Goals ({summary['campaign']} campaign, {summary['trials']} trials)\n")
        out.append("| measure | this run | goal | met |" + (" thesis (source) |" if thesis else "")
                   + "\n|---|---:|---:|---|" + ("---|" if thesis else ""))
        for name, g in summary["goals"].items():
            v, key = g["value"], GOALS[name][0]
            shown = (_pct(v) if key.endswith(("_rate", "_coverage")) else
                     _f(v, "{:d}") if isinstance(v, int) else _f(v))
            out.append(f"| {name} | {shown} | {g['goal']} | "
                       f"{'–' if g['met'] is None else ('yes' if g['met'] else '**no**')} |"
                       + (f" {THESIS[name]} |" if thesis else ""))
        s = summary
        out.append(f"\nPosition error (m): mean {_f(s['position_error_m']['mean'])}, median "
                   f"{_f(s['position_error_m']['median'])}, p95 {_f(s['position_error_m']['p95'])}"
                   f", max {_f(s['position_error_m']['max'])}. Heading error (°): mean "
                   f"{_f(s['heading_error_deg']['mean'], '{:.2f}')}, p95 "
                   f"{_f(s['heading_error_deg']['p95'], '{:.2f}')}, max "
                   f"{_f(s['heading_error_deg']['max'], '{:.2f}')}. Distance error (%): mean "
                   f"{_f(s['distance_error_pct']['mean'], '{:.2f}')}, max "
                   f"{_f(s['distance_error_pct']['max'], '{:.2f}')}. The marker's own estimate, "
                   f"before the scan refined it: position error mean "
                   f"{_f(s['marker_position_error_m']['mean'])} m, heading error mean "
                   f"{_f(s['marker_heading_error_deg']['mean'], '{:.2f}')}°. Latency (s): p50 "
                   f"{_f(s['latency_s']['p50'])}, p95 {_f(s['latency_s']['p95'])}. Recovered "
                   f"{_pct(s['recovery_rate'])}. Statuses: "
                   + ", ".join(f"{k} {v}" for k, v in s["statuses"].items()) + "."
                   + (f" Recognition is over the {s['answerable']} trials with a place to name "
                      "(in the others a stray trigger, or the trigger or a deciding object "
                      "covered or hidden by a person, or a place with a twin wall showing no "
                      "more of its pictures than are gone); the right answer, a place or none "
                      "where "
                      f"there is none, in {_pct(s['right_answer_rate'])} of all."
                      if s.get("answerable", s["trials"]) < s["trials"] else "")
                   + (f" Of the misses, {s['misses_without_detectable_telling_object']} had "
                      "nothing left to tell the place apart but objects the library's quality "
                      "report calls poor (recognition where a detectable one was left: "
                      f"{_pct(s['recognition_rate_by_detectable'])})."
                      if s.get("misses_without_detectable_telling_object") else "")
                   + (f" {s['told_by_scan']} of {s['scan_tiebreaks']} ties the camera left "
                      "were told apart by the scan." if s.get("scan_tiebreaks") else "") + "\n")
        out += _never_wrong(s)
    for c, recs in by_campaign.items():
        if c in ("random",):
            out += _random_section(camps[c], recs, settings)
        elif c == "offcentre":
            out += _offcentre_section(recs, thesis)
        elif c in ("covered", "adversarial"):
            out += _cases_section(c, camps[c], recs, thesis)
        elif c == "mcl":
            out += _mcl_section(camps[c], by_campaign.get("random"), settings)
        elif c == "fiducial":
            out += fiducial.report_section(camps[c]["side_by_side"])
    if plots:
        out.append("## Plots\n")
        out += [f"![{k}]({v})\n" for k, v in plots.items()]
    return "\n".join(out) + "\n"


def _never_wrong(s):
    """The confidently wrong answers and how honest the published covariance is."""
    c = s["covariance_coverage"]
    return [f"**Confidently wrong: {s['confidently_wrong']}** = wrong places "
            f"{s['wrong_places']} (published {s['wrong_places_published']}) + gross errors "
            f"{s['gross_errors']} (the right place, a published pose more than "
            f"{GROSS_ERROR_M:g} m or {GROSS_ERROR_DEG:g}° off; not in the errors above). The scan "
            f"fitted a pose outside the marker's uncertainty better, or another inside it as well "
            f"(an alias, not taken) in {s['scan_aliases']} trials.\n",
            f"Covariance coverage over the {c['trials']} published poses at the right place: the "
            f"truth inside the published 95 % ellipse (x, y) in {_pct(c['position'])}, inside "
            f"its 95 % heading interval in {_pct(c['heading'])} (goal "
            f"{c['goal'][0]:.0%}-{c['goal'][1]:.0%}); inside the marker estimate's own ellipse, "
            f"before the scan: {_pct(c['marker_position'])}.\n"]


def _asked(settings):
    """The distance band(s) the kidnaps were asked for: the plan's per place, or the default."""
    d = settings["distances"]
    default = f"{d['default'][0]:g}-{d['default'][1]:g} m"
    if not d["planned"]:
        return f"{default} away"
    lo = min(b[0] for b in d["planned"].values())
    hi = max(b[1] for b in d["planned"].values())
    rest = (f"; {len(d['places_by_default'])} places without one {default}"
            if d["places_by_default"] else "")
    return (f"within each place's planned distances ({len(d['planned'])} places, "
            f"{lo:g}-{hi:g} m; the library's marking.places[].distance_m){rest}")


def _random_section(s, recs, settings):
    how = ("any free pose, turning by 40° steps until recovered or a full turn, then driving a "
           "leg toward open space and turning again, a few legs at most"
           if settings.get("anywhere") else
           f"facing a trigger within the field of view, {_asked(settings)}, places in turn")
    sampled = s.get("distance_sampled_m")
    if sampled:
        how += (f"; sampled {sampled['min']:.2f}-{sampled['max']:.2f} m from the camera "
                f"(mean {sampled['mean']:.2f})")
    in_thesis = settings.get("thesis_building", False)
    out = [f"## Random recovery test (as Table 11): {s['trials']} kidnaps, {how}\n",
           "| Place | Trials | Recognised | Wrong place | Vote weighting | Confidence | "
           "Distance/mm | Distance measured/mm | Distance error % | Angle error/degree | "
           "Coordinate error/mm |" + (" Thesis: recognised, distance error %, angle error, "
                                       "coordinate error/mm |" if in_thesis else ""),
           "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|" + ("---|" if in_thesis
                                                                        else "")]
    for pid, p in s["per_place"].items():
        th = [r for r in THESIS_TABLE_11 if r[0] == pid]
        thesis = ("" if not in_thesis else
                  f" {len(th)}/{THESIS_TRIALS_11[pid]}, "
                  f"{np.mean([abs(r[3] - r[4]) / r[4] * 100 for r in th]):.2f}, "
                  f"{np.mean([r[5] for r in th]):.2f}, {np.mean([r[6] for r in th]):.0f} |"
                  if th else " – |")
        out.append(f"| {pid} | {p['trials']} | {p['recognised']} | {p['wrong_places']} | "
                   f"{_f(p['weight'], '{:.4f}')} | {_pct(p['confidence'])} | "
                   f"{_f(_mm(p['distance_est_m']), '{:.0f}')} | "
                   f"{_f(_mm(p['distance_true_m']), '{:.0f}')} | "
                   f"{_f(p['distance_error_pct'], '{:.2f}')} | "
                   f"{_f(p['heading_error_deg'], '{:.2f}')} | "
                   f"{_f(_mm(p['position_error_m']), '{:.0f}')} |{thesis}")
    out.append("\nThe first trials of each place, row by row as in Table 11 (coordinates in "
               "metres, not the thesis's 0.05 m map pixels):\n")
    out.append("| Place | Vote weighting | Confidence | Distance/mm | Distance measured/mm | "
               "Angle Error/degree | Coordinate | Coordinate Measured | Coordinate Error/mm |")
    out.append("|---|---:|---:|---:|---:|---:|---|---|---:|")
    for pid in s["per_place"]:
        for r in [r for r in recs if r["true_place"] == pid][:3]:
            if r["outcome"] != RECOVERED_OUTCOME:
                if r["outcome"] == WRONG_PLACE:
                    what = "Wrong place " + r["place"]
                elif r["outcome"] == GROSS_ERROR:
                    what = f"Gross error {r['position_error_m']:.2f} m"
                else:
                    what = "Failure"
                out.append(f"| {pid} | {what} | {r['status']} | N/A | "
                           f"{_f(_mm(r['distance_true_m']), '{:.0f}', 'N/A')} | N/A | N/A | "
                           f"({r['true_x']:.3f}, {r['true_y']:.3f}) | N/A |")
                continue
            out.append(f"| {pid} | {r['weight']:.4f} | {r['confidence']:.2%} | "
                       f"{_mm(r['distance_est_m']):.2f} | {_mm(r['distance_true_m']):.2f} | "
                       f"{r['heading_error_deg']:.2f} | ({r['est_x']:.3f}, {r['est_y']:.3f}) | "
                       f"({r['true_x']:.3f}, {r['true_y']:.3f}) | "
                       f"{_mm(r['position_error_m']):.1f} |")
    if "in_view" in s:
        v = s["in_view"]
        out.append(f"\nWithin the field of view at some view of the search (a trigger fully in "
                   f"view, its objects at least half, past the walls and any person or box "
                   f"in front): {v['trials']} of {s['trials']} trials; "
                   f"among them "
                   f"recognised {_pct(v['recognition_rate'])}, wrong place "
                   f"{_pct(v['wrong_place_rate'])}, position error mean "
                   f"{_f(v['position_error_m']['mean'])} m. The others saw no usable trigger in "
                   "the search: where the building has no marker in sight, the camera cannot "
                   "help.\n")
    if "drives" in s:
        d = s["drives"]
        out.append(f"\nDriving on: {d['trials_driven']} of {s['trials']} trials saw no usable "
                   f"view after a full turn and drove toward open space ({d['legs']} legs, "
                   f"{_f(d['distance_m']['mean'], '{:.2f}')} m per trial mean, "
                   f"{_f(d['distance_m']['max'], '{:.2f}')} m max); "
                   f"{d['recovered_after_driving']} of them recovered.\n")
    if s.get("approaches", {}).get("trials"):
        a = s["approaches"]
        out.append(f"\nApproaching: {a['trials']} of {s['trials']} trials saw a trigger but "
                   f"published no pose there and drove to its head-on view "
                   f"({_f(a['distance_m']['mean'], '{:.2f}')} m mean, "
                   f"{_f(a['distance_m']['max'], '{:.2f}')} m max); {a['recovered']} of them "
                   "recovered.\n")
    bands = _by_distance(recs)
    if bands:
        out.append("\nBy distance from the camera to the trigger:\n")
        out.append("| distance (m) | trials | recognised | wrong place | position error mean (m) | "
                   "heading error mean (°) | distance error mean (%) |")
        out.append("|---|---:|---:|---:|---:|---:|---:|")
        for (lo, hi), rows in bands:
            b = summarize(rows)
            out.append(f"| {lo:g}-{hi:g} | {b['trials']} | {_pct(b['recognition_rate'])} | "
                       f"{b['wrong_places']} | {_f(b['position_error_m']['mean'])} | "
                       f"{_f(b['heading_error_deg']['mean'], '{:.2f}')} | "
                       f"{_f(b['distance_error_pct']['mean'], '{:.2f}')} |")
    stage = s["per_stage_s"]
    if stage:
        out.append("\nMean time per stage (ms): " + ", ".join(
            f"{k.replace('recognition_', '')} {1000 * v:.1f}" for k, v in stage.items()) + ".\n")
    return out


def _by_distance(recs, step=2.0):
    """Trials in 2 m bands of the distance to their trigger (in-view campaigns)."""
    d = [r["trigger_distance_m"] for r in recs if r.get("trigger_distance_m") is not None]
    if not d:
        return []
    out = []
    for k in range(int(min(d) // step), int(max(d) // step) + 1):
        lo, hi = k * step, (k + 1) * step
        rows = [r for r in recs if r.get("trigger_distance_m") is not None
                and lo <= r["trigger_distance_m"] < hi]
        if rows:
            out.append(((lo, hi), rows))
    return out


def _mm(v):
    return None if v is None else 1000 * v


def _offcentre_section(recs, in_thesis):
    places = ", ".join(dict.fromkeys(r["true_place"] for r in recs))
    out = ["## Off the hallway's centre line (as Table 13)\n",
           f"Place {places}: 8 m from the wall, off the centre line by the offset, heading "
           "rotated from the hallway's axis by the rotation (0, or 5.7-8.2° either way). Means "
           "per cell" + ("; the thesis's row for the same cell beside it.\n" if in_thesis
                         else ".\n"),
           "| Place | Distance to the arc center/mm | Rotation | Trials | Recovered | "
           "Distance/mm | Distance measured/mm | Angle Error/degree | Coordinate error/mm |"
           + (" Thesis: distance error/mm, angle error, coordinate error/mm |" if in_thesis
              else ""),
           "|---|---:|---|---:|---:|---:|---:|---:|---:|" + ("---|" if in_thesis else "")]
    cells = {}
    for r in recs:
        cells.setdefault((r["true_place"], r["offset_m"], r["rotation_deg"] != 0.0),
                         []).append(r)
    for (pid, off, rotated), rows in sorted(cells.items()):
        ok = [r for r in rows if r["outcome"] == RECOVERED_OUTCOME]
        th = [t for t in THESIS_TABLE_13 if abs(t[0] - 1000 * off) < 150
              and (t[1] != 0.0) == rotated]
        thesis = ("" if not in_thesis else
                  f" {abs(th[0][2] - th[0][3]):.0f}, {th[0][4]:.2f}, {1000 * th[0][5]:.0f} |"
                  if th else " – |")
        rot = (f"{np.mean([abs(r['rotation_deg']) for r in rows]):.1f}° (±)" if rotated
               else "0 degree")
        out.append(f"| {pid} | {1000 * off:.0f} | {rot} | {len(rows)} | {len(ok)} | "
                   f"{_f(_mean(ok, 'distance_est_m', 1000), '{:.1f}')} | "
                   f"{_f(_mean(ok, 'distance_true_m', 1000), '{:.1f}')} | "
                   f"{_f(_mean(ok, 'heading_error_deg'), '{:.2f}')} | "
                   f"{_f(_mean(ok, 'position_error_m', 1000), '{:.0f}')} |{thesis}")
    if in_thesis:
        out.append("\nThesis (§4.3.2): the further off the centre line, the larger the error, "
                   "because its arc model puts the robot on the centre line; PnP measures the "
                   "offset.")
    out.append("")
    return out


def _mean(rows, key, scale=1.0):
    v = [r[key] for r in rows if r[key] is not None]
    return scale * float(np.mean(v)) if v else None


def _cases_section(campaign, s, recs, in_thesis):
    title = ("One object covered (as §4.3.2)" if campaign == "covered" else
             "Adversarial: covered objects, stray triggers, look-alike pictures (issue 10)")
    out = [f"## {title}\n",
           f"{s['trials']} trials; confidently wrong: **{s['confidently_wrong']}** (wrong places "
           f"{s['wrong_places']}, published {s['wrong_places_published']}; gross errors "
           f"{s['gross_errors']}); the goal is none.\n",
           f"Right answers {_pct(s['right_answer_rate'])}: the right place, or none where the "
           "pictures showing single out no place (a stray trigger; a covered object whose place's "
           f"other objects another place holds too); recognition {_pct(s['recognition_rate'])} "
           f"of the {s['answerable']} trials with a place to name.\n",
           "| Case | True place | A place to name | Trials | Recognised (right place) | Failures "
           "| Wrong place (named) |", "|---|---|---|---:|---:|---:|---:|"]
    cases = {}
    for r in recs:
        cases.setdefault(r["case"], []).append(r)
    for name, rows in cases.items():
        told = sum(r.get("answerable", True) for r in rows)  # a person may hide the trigger
        to_name = "yes" if told == len(rows) else "no" if not told else f"{told} of {len(rows)}"
        out.append(f"| {name} | {rows[0]['true_place'] or 'none'} | {to_name} | {len(rows)} | "
                   f"{sum(bool(r['place']) and named_right(r) for r in rows)} | "
                   f"{sum(r['outcome'] == FAILURE for r in rows)} | "
                   f"{_wrong(rows)} |")
    if campaign == "covered" and in_thesis:
        out.append("\nThesis (§4.3.2): with one object covered by white paper, among A-E only B "
                   "(the one place with a redundant object) was still recognised; a place "
                   "without a redundant object fails for sure. Here F (four objects) and the "
                   "confirmation vote (docs/thesis_deviations.md) are the difference.\n")
    out.append("")
    return out


def _wrong(rows):
    named = sorted({r["place"] for r in rows if r["outcome"] == WRONG_PLACE})
    n = sum(r["outcome"] == WRONG_PLACE for r in rows)
    return f"{n} ({', '.join(named)})" if n else "0"


def _mcl_section(s, random_recs, settings):
    out = ["## Side by side: MCL global localization alone\n",
           f"The same {s['trials']} kidnap poses and first scans as the random campaign. The "
           f"built-in localizer (amcl's parameters from {settings['mcl_params']}) starts "
           "uniform over the free space, as amcl's global_localization; the robot then wanders "
           "(forward, turning away from what is close) for up to "
           f"{settings['mcl_time']:g} simulated seconds, "
           "since a single scan cannot tell the hallways apart. Settled: the heaviest cluster "
           "holds > 90 % of the weight, sd(x, y) < 0.22 m, sd(yaw) < 13°, three updates running. "
           "True: within 0.5 m and 11° of the truth; twin: of its image under a turn about the "
           "building's centre that carries its walls onto its walls.\n",
           "| method | right pose | wrong pose | no answer | time to the answer (median) | "
           "motion needed |", "|---|---:|---:|---:|---:|---|"]
    c = s["counts"]
    out.append(f"| MCL global localization | {c['true']} | {c['twin'] + c['wrong']} "
               f"({c['twin']} the twin) | {c['none']} | "
               f"{_f(s['time_to_settle_s']['median'], '{:.1f} s driving')} "
               f"({_f(s['compute_s']['median'], '{:.2f} s')} compute) | yes |")
    if random_recs:
        rr = random_recs[:s["trials"]]
        wrong = sum((r["outcome"] == WRONG_PLACE and r["published"])
                    or r["outcome"] == GROSS_ERROR for r in rr)
        right = sum(r["outcome"] == RECOVERED_OUTCOME for r in rr)
        out.append(f"| kidnap_recovery | {right} | "
                   f"{wrong} | {sum(not r['published'] for r in rr)} | "
                   f"{np.median([r['latency_s'] for r in rr]):.2f} s compute, one frame | no |")
    out.append("")
    return out


# -- plots ---------------------------------------------------------------------------------------
def _nice_limit(vmax, ticks=5):
    """An axis end above vmax and its tick step, the step 1, 2 or 5 times a power of ten."""
    raw = max(vmax, 1e-9) / ticks
    mag = 10 ** math.floor(math.log10(raw))
    step = next(m * mag for m in (1, 2, 5, 10) if m * mag >= raw)
    return step * math.ceil(vmax / step - 1e-9), step


def _panel(img, rect, xmax, ymax, xlabel, ylabel):
    """Axes from 0 in rect (x0, y0, x1, y1); returns data -> pixel."""
    x0, y0, x1, y1 = rect
    font = cv2.FONT_HERSHEY_SIMPLEX
    (xmax, xstep), (ymax, ystep) = _nice_limit(xmax), _nice_limit(ymax)

    def to_px(x, y):
        return (int(round(x0 + x / xmax * (x1 - x0))), int(round(y1 - y / ymax * (y1 - y0))))
    for k in range(int(round(ymax / ystep)) + 1):
        _, py = to_px(0, k * ystep)
        cv2.line(img, (x0, py), (x1, py), (225, 225, 225), 1)
        cv2.putText(img, f"{k * ystep:g}", (x0 - 60, py + 5), font, 0.45, (0, 0, 0), 1,
                    cv2.LINE_AA)
    for k in range(int(round(xmax / xstep)) + 1):
        px, _ = to_px(k * xstep, 0)
        cv2.line(img, (px, y1), (px, y1 + 5), (0, 0, 0), 1)
        cv2.putText(img, f"{k * xstep:g}", (px - 8, y1 + 22), font, 0.45, (0, 0, 0), 1,
                    cv2.LINE_AA)
    cv2.rectangle(img, (x0, y0), (x1, y1), (0, 0, 0), 1)
    cv2.putText(img, xlabel, ((x0 + x1) // 2 - 100, y1 + 45), font, 0.55, (0, 0, 0), 1,
                cv2.LINE_AA)
    cv2.putText(img, ylabel, (x0, y0 - 10), font, 0.55, (0, 0, 0), 1, cv2.LINE_AA)
    return to_px


def plot_errors(records):
    """Position and heading error against the true distance to the marker, one colour a place."""
    ok = [r for r in records if r["outcome"] == RECOVERED_OUTCOME and r["distance_true_m"]]
    img = np.full((740, 900, 3), 255, np.uint8)
    # a stray trigger's trial has no true place, but may recover from a real one also in view
    places = sorted({r["true_place"] or r["place"] for r in ok} | {r["true_place"] for r in records
                                                                  if r["true_place"]})
    colors = place_colors(len(places))
    dmax = max([r["distance_true_m"] for r in ok] + [1.0])
    for i, (key, label) in enumerate((("position_error_m", "position error (m)"),
                                      ("heading_error_deg", "heading error (deg)"))):
        top = 50 + i * 360
        ymax = max([r[key] for r in ok] + [1e-3])
        to_px = _panel(img, (90, top, 860, top + 270), dmax, ymax,
                       "distance to the trigger (m)", label)
        for r in ok:
            color = colors[places.index(r["true_place"] or r["place"])]
            cv2.circle(img, to_px(r["distance_true_m"], r[key]), 3, color, -1, cv2.LINE_AA)
    return np.vstack([img, legend(img.shape[1], places, colors)])


def place_colors(n):
    """n BGR colours, one a place: the fixed palette, then evenly spaced hues."""
    if n <= len(PLACE_BGR):
        return PLACE_BGR[:n]
    hsv = np.uint8([[[int(180 * k / n), 220, 190] for k in range(n)]])
    return [tuple(int(c) for c in bgr) for bgr in cv2.cvtColor(hsv, cv2.COLOR_HSV2BGR)[0]]


def legend(width, labels, colors, font_scale=0.45, margin=12):
    """A strip `width` px wide: a dot and its label per entry, wrapped into as many rows as the
    labels need (any number of places, ids of any length)."""
    font = cv2.FONT_HERSHEY_SIMPLEX
    rows, x, row_h = [[]], margin, 22
    for label, color in zip(labels, colors):
        w = 14 + cv2.getTextSize(label, font, font_scale, 1)[0][0] + 18
        if x + w > width - margin and rows[-1]:
            rows.append([])
            x = margin
        rows[-1].append((x, label, color))
        x += w
    strip = np.full((row_h * len(rows) + 8, width, 3), 255, np.uint8)
    for k, row in enumerate(rows):
        y = 4 + row_h * k + row_h // 2
        for x, label, color in row:
            cv2.circle(strip, (x + 5, y), 5, color, -1, cv2.LINE_AA)
            cv2.putText(strip, label, (x + 14, y + 5), font, font_scale, (0, 0, 0), 1,
                        cv2.LINE_AA)
    return strip


def map_canvas(gridmap, scale=2):
    """(BGR image of the map, `scale` px a cell; px(x, y) -> its pixel; arrow(x, y, yaw,
    colour) drawing a 0.6 m arrow on it)."""
    base = np.full(gridmap.data.shape, 200, np.uint8)
    base[gridmap.data == FREE] = 255
    base[gridmap.data == OCCUPIED] = 0
    img = cv2.cvtColor(np.flipud(base), cv2.COLOR_GRAY2BGR)
    img = cv2.resize(img, None, fx=scale, fy=scale, interpolation=cv2.INTER_NEAREST)
    h = img.shape[0]
    ppm = scale / gridmap.resolution

    def px(x, y):
        return (int(round((x - gridmap.origin[0]) * ppm)),
                int(round(h - (y - gridmap.origin[1]) * ppm)))

    def arrow(x, y, yaw, color):
        a = px(x, y)
        b = px(x + 0.6 * math.cos(yaw), y + 0.6 * math.sin(yaw))
        cv2.arrowedLine(img, a, b, color, 1, cv2.LINE_AA, tipLength=0.35)
    return img, px, arrow


def plot_map(gridmap, records, scale=2, reference="true pose", wrong="confidently wrong"):
    """The map with each trial's true pose (green) and recovered pose (blue; magenta: a
    confidently wrong one; grey circle: a failure), joined by a line; the estimate is drawn over the truth.
    reference, wrong: the legend's names of the first and of the wrong poses (a replay compares
    with the localizer's pose, not the truth)."""
    img, px, arrow = map_canvas(gridmap, scale)

    for r in records:
        arrow(r["true_x"], r["true_y"], r["true_yaw"], (0, 160, 0))
        if r["est_x"] is not None and r["outcome"] != FAILURE:
            color = (255, 0, 255) if r["confidently_wrong"] else (200, 60, 0)
            cv2.line(img, px(r["true_x"], r["true_y"]), px(r["est_x"], r["est_y"]), color, 1)
            arrow(r["est_x"], r["est_y"], r["est_yaw"], color)
        elif r["outcome"] == FAILURE:
            cv2.circle(img, px(r["true_x"], r["true_y"]), 4, (130, 130, 130), 1, cv2.LINE_AA)
    img = cv2.copyMakeBorder(img, 30, 0, 0, 0, cv2.BORDER_CONSTANT, value=(255, 255, 255))
    x = 10
    for text, color in ((reference, (0, 160, 0)), ("recovered", (200, 60, 0)),
                        (wrong, (255, 0, 255)),
                        (f"failure (at the {reference})", (130, 130, 130))):
        cv2.putText(img, text, (x, 20), cv2.FONT_HERSHEY_SIMPLEX, 0.5, color, 1, cv2.LINE_AA)
        x += cv2.getTextSize(text, cv2.FONT_HERSHEY_SIMPLEX, 0.5, 1)[0][0] + 25
    return img
