"""Scores of one recovery against the truth, and the figures of a set of trials.

Outcomes: "recovered" (the right place and a published pose), "wrong_place" (the recognizer named
a place the camera was not looking at: worse than a failure, counted apart and never scored as a
large error, whether or not the scan check then stopped it), "failure" (no place, or the right
place but no pose / a pose the scan rejected). Errors are scored on recovered trials only.
"""
import math

import numpy as np

from ..pose2d import wrap
from ..recovery import RECOVERED

RECOVERED_OUTCOME, WRONG_PLACE, FAILURE = "recovered", "wrong_place", "failure"
GROSS_ERROR_M = 1.0  # a recovered pose this far off is "confidently wrong" even at the right place
STAGES = ("recognition_trigger", "recognition_describe", "recognition_vote",
          "recognition_confirm", "pose", "scan")

# issue 8's goals, within the field of view at 1280x720: (summary key, statistic, bound, sense)
GOALS = {
    "recognition": ("recognition_rate", None, 0.98, ">="),
    "wrong place": ("wrong_place_rate", None, 0.005, "<="),
    "mean position error (m)": ("position_error_m", "mean", 0.10, "<="),
    "mean heading error (deg)": ("heading_error_deg", "mean", 1.0, "<="),
    "distance error (%)": ("distance_error_pct", "mean", 0.5, "<="),
    "latency p50 (s)": ("latency_s", "p50", 0.15, "<="),
}


def recognised_place(result):
    rec = result.recognition
    return rec.place.id if rec is not None and rec.place is not None else None


def score(result, truth, true_places, camera_xy, library):
    """The scores of one RecoveryResult: truth is the base's (x, y, yaw), true_places the places
    whose trigger the camera sees, camera_xy the optical centre (the distance's origin)."""
    place = recognised_place(result)
    if place is None:
        outcome = FAILURE
    elif place not in true_places:
        outcome = WRONG_PLACE
    else:
        outcome = RECOVERED_OUTCOME if result.status == RECOVERED else FAILURE
    out = {"outcome": outcome, "status": result.status, "place": place or "",
           "published": result.status == RECOVERED, "distance_true_m": None,
           "distance_est_m": None, "distance_error_m": None, "distance_error_pct": None,
           "position_error_m": None, "heading_error_deg": None,
           "marker_position_error_m": None, "marker_heading_error_deg": None}
    if place in true_places and result.pose is not None:
        p, m = result.pose, library.places[place].marker
        true_d = math.hypot(m.x - camera_xy[0], m.y - camera_xy[1])
        # the marker's own estimate, before the scan refined it (the thesis's published pose)
        mp = p.details.get("marker_pose") or {"x": p.x, "y": p.y, "yaw": p.yaw}
        out.update(distance_true_m=true_d, distance_est_m=p.distance,
                   distance_error_m=abs(p.distance - true_d),
                   distance_error_pct=100.0 * abs(p.distance - true_d) / true_d,
                   position_error_m=math.hypot(p.x - truth[0], p.y - truth[1]),
                   heading_error_deg=angle_deg(p.yaw - truth[2]),
                   marker_position_error_m=math.hypot(mp["x"] - truth[0], mp["y"] - truth[1]),
                   marker_heading_error_deg=angle_deg(mp["yaw"] - truth[2]))
    return out


MCL_TRUE = (0.5, math.radians(11))  # amcl-style cluster bins: "at the true pose" within these


def mcl_outcome(pose, truth, bounds):
    """A settled global localization's pose: "true", "twin" (the truth turned by a half turn
    about the building's centre, which the ring of hallways looks the same as: world.yaml) or
    "wrong"."""
    def near(a, b):
        return (math.hypot(a[0] - b[0], a[1] - b[1]) < MCL_TRUE[0]
                and abs(wrap(a[2] - b[2])) < MCL_TRUE[1])
    xmin, ymin, xmax, ymax = bounds
    twin = (xmin + xmax - truth[0], ymin + ymax - truth[1], truth[2] + math.pi)
    return "true" if near(pose, truth) else "twin" if near(pose, twin) else "wrong"


def angle_deg(a):
    """|a| in degrees, wrapped."""
    return math.degrees(abs(float(wrap(a))))


def stats(values):
    """mean, median, p95, max (None for no values)."""
    a = np.asarray([v for v in values if v is not None], dtype=float)
    if a.size == 0:
        return {"mean": None, "median": None, "p95": None, "max": None, "n": 0}
    return {"mean": float(a.mean()), "median": float(np.median(a)),
            "p95": float(np.percentile(a, 95)), "max": float(a.max()), "n": int(a.size)}


def _rate(n, total):
    return n / total if total else None


def summarize(records):
    """The figures of a list of trial records (each a dict holding score()'s keys, "true_place",
    "latency_s", "weight", "confidence" and the stage timings "t_<stage>")."""
    n = len(records)
    ok = [r for r in records if r["outcome"] == RECOVERED_OUTCOME]
    right = [r for r in records if r["place"] and r["place"] == r["true_place"]]
    wrong = [r for r in records if r["outcome"] == WRONG_PLACE]
    lat = np.asarray([r["latency_s"] for r in records], dtype=float)
    out = {
        "trials": n,
        "recognition_rate": _rate(len(right), n),
        "recovery_rate": _rate(len(ok), n),
        "wrong_place_rate": _rate(len(wrong), n),
        "wrong_places": len(wrong),
        "failures": sum(r["outcome"] == FAILURE for r in records),
        "wrong_places_published": sum(r["published"] for r in wrong),
        "gross_errors": sum((r["position_error_m"] or 0) > GROSS_ERROR_M for r in ok),
        "statuses": {s: sum(r["status"] == s for r in records)
                     for s in sorted({r["status"] for r in records})},
        "position_error_m": stats(r["position_error_m"] for r in ok),
        "heading_error_deg": stats(r["heading_error_deg"] for r in ok),
        "distance_error_pct": stats(r["distance_error_pct"] for r in ok),
        "distance_error_m": stats(r["distance_error_m"] for r in ok),
        "marker_position_error_m": stats(r["marker_position_error_m"] for r in ok),
        "marker_heading_error_deg": stats(r["marker_heading_error_deg"] for r in ok),
        "latency_s": ({"p50": float(np.median(lat)), "p95": float(np.percentile(lat, 95)),
                       "mean": float(lat.mean()), "max": float(lat.max())} if n else
                      {"p50": None, "p95": None, "mean": None, "max": None}),
        "per_stage_s": {s: float(np.mean(v)) for s in STAGES
                        if (v := [r[f"t_{s}"] for r in records if r.get(f"t_{s}") is not None])},
        "per_place": {},
    }
    for pid in sorted({r["true_place"] for r in records if r["true_place"]}):
        rows = [r for r in records if r["true_place"] == pid]
        good = [r for r in rows if r["outcome"] == RECOVERED_OUTCOME]

        def mean(key, rs=good):
            v = [r[key] for r in rs if r[key] is not None]
            return float(np.mean(v)) if v else None
        out["per_place"][pid] = {
            "trials": len(rows), "recognised": sum(r["place"] == pid for r in rows),
            "recovered": len(good), "wrong_places": sum(r["outcome"] == WRONG_PLACE for r in rows),
            "weight": mean("weight", [r for r in rows if r["place"] == pid]),
            "confidence": mean("confidence", [r for r in rows if r["place"] == pid]),
            "distance_est_m": mean("distance_est_m"), "distance_true_m": mean("distance_true_m"),
            "distance_error_pct": mean("distance_error_pct"),
            "heading_error_deg": mean("heading_error_deg"),
            "position_error_m": mean("position_error_m"),
        }
    return out


def goals(summary):
    """Each goal: its bound, the measured value and whether it is met."""
    out = {}
    for name, (key, stat, bound, sense) in GOALS.items():
        v = summary[key] if stat is None else summary[key][stat]
        met = None if v is None else (v >= bound if sense == ">=" else v <= bound)
        out[name] = {"goal": f"{sense} {bound:g}", "value": v, "met": met}
    return out
