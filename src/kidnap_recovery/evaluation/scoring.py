"""Scores of one recovery against the truth, and the figures of a set of trials.

Outcomes: "recovered" (the right place and a published pose within 0.5 m and 10° of the truth),
"wrong_place" (the recognizer named a place the camera was not looking at: counted apart and never
scored as a large error, whether or not the scan check then stopped it), "gross_error" (the right
place, but a published pose more than GROSS_ERROR_M or GROSS_ERROR_DEG off), "failure" (no place,
or the right place but no pose / a pose the scan rejected). Wrong places and gross errors are the
*confidently wrong* answers, worse than a failure: amcl would take them. Errors are scored on
recovered trials only.

Recognition is counted over the trials with a place to name (views.answerable): a stray
trigger, or a place whose pictures still showing are all another place's too, has none, and
naming no place is the right answer there, not a miss. `right_answer_rate` counts both over
every trial: the right place, or none where there is none to name.

Covariance coverage: the fraction of published poses at the right place (recovered and gross
errors alike, so that an overconfident covariance cannot hide behind the gross-error count) whose
truth lies inside the published covariance's 95 % ellipse: position (x, y) by the chi-square
with 2 dof, heading alone by 1.96 σ. An honest covariance covers about 95 %.
"""
import math

import numpy as np

from ..pose2d import wrap
from ..recovery import GROSS_ERROR_DEG, GROSS_ERROR_M, RECOVERED
from ..sim.geometry import point_segment_distance
from .views import floor_symmetries

RECOVERED_OUTCOME, WRONG_PLACE, GROSS_ERROR, FAILURE = ("recovered", "wrong_place",
                                                        "gross_error", "failure")
CHI2_2DOF_95, NORMAL_95 = 5.991, 1.960  # the 95 % ellipse (x, y) and interval (yaw)
COVERAGE_GOAL = (0.90, 0.98)  # of the 95 % ellipse: neither overconfident nor needlessly wide
STAGES = ("recognition_trigger", "recognition_describe", "recognition_vote",
          "recognition_confirm", "pose", "scan", "scan_tiebreak")

# issue 8's goals, within the field of view at 1280x720: (summary key, statistic, bound, sense)
GOALS = {
    "recognition": ("recognition_rate", None, 0.98, ">="),
    "wrong place": ("wrong_place_rate", None, 0.005, "<="),
    "confidently wrong": ("confidently_wrong", None, 0, "<="),
    "mean position error (m)": ("position_error_m", "mean", 0.10, "<="),
    "mean heading error (deg)": ("heading_error_deg", "mean", 1.0, "<="),
    "distance error (%)": ("distance_error_pct", "mean", 0.5, "<="),
    "covariance coverage (95 % ellipse)": ("covariance_coverage", "position", COVERAGE_GOAL,
                                           "within"),
    "latency p50 (s)": ("latency_s", "p50", 0.15, "<="),
}


def recognised_place(result):
    rec = result.recognition
    return rec.place.id if rec is not None and rec.place is not None else None


def covariance_3x3(covariance):
    """The (x, y, yaw) block of a row-major 6×6 covariance (36 floats)."""
    return np.asarray(covariance, dtype=float).reshape(6, 6)[np.ix_([0, 1, 5], [0, 1, 5])]


def coverage(pose, covariance, truth):
    """(position Mahalanobis distance², heading error in σ) of the truth under a published pose's
    covariance; inf where the covariance claims certainty the error denies."""
    cov = covariance_3x3(covariance)
    dev = np.array([truth[0] - pose[0], truth[1] - pose[1]])
    dyaw = abs(float(wrap(truth[2] - pose[2])))
    try:
        d2 = float(dev @ np.linalg.solve(cov[:2, :2], dev))
    except np.linalg.LinAlgError:
        d2 = 0.0 if not dev.any() else math.inf
    sd = math.sqrt(max(cov[2, 2], 0.0))
    return d2, (dyaw / sd if sd > 0 else (0.0 if dyaw == 0 else math.inf))


def score(result, truth, true_places, camera_xy, library):
    """The scores of one RecoveryResult: truth is the base's (x, y, yaw), true_places the places
    whose trigger the camera sees, camera_xy the optical centre (the distance's origin)."""
    place = recognised_place(result)
    published = result.status == RECOVERED
    if place is None:
        outcome = FAILURE
    elif place not in true_places:
        outcome = WRONG_PLACE
    else:
        outcome = RECOVERED_OUTCOME if published else FAILURE
    out = {"outcome": outcome, "status": result.status, "place": place or "",
           "published": published, "distance_true_m": None,
           "distance_est_m": None, "distance_error_m": None, "distance_error_pct": None,
           "position_error_m": None, "heading_error_deg": None,
           "marker_position_error_m": None, "marker_heading_error_deg": None,
           "position_d2": None, "heading_z": None, "marker_position_d2": None,
           "scan_beams": result.scan.beams if result.scan is not None else None,
           "scan_alias": result.scan_alias is not None}
    if place in true_places and result.pose is not None:
        p, m = result.pose, library.places[place].marker
        true_d = math.hypot(m.x - camera_xy[0], m.y - camera_xy[1])
        # the marker's own estimate, before the scan refined it (the thesis's published pose)
        mp = p.details.get("marker_pose") or {"x": p.x, "y": p.y, "yaw": p.yaw,
                                              "covariance": p.covariance}
        d2, z = coverage((p.x, p.y, p.yaw), p.covariance, truth)
        out.update(distance_true_m=true_d, distance_est_m=p.distance,
                   distance_error_m=abs(p.distance - true_d),
                   distance_error_pct=100.0 * abs(p.distance - true_d) / true_d,
                   position_error_m=math.hypot(p.x - truth[0], p.y - truth[1]),
                   heading_error_deg=angle_deg(p.yaw - truth[2]),
                   marker_position_error_m=math.hypot(mp["x"] - truth[0], mp["y"] - truth[1]),
                   marker_heading_error_deg=angle_deg(mp["yaw"] - truth[2]),
                   position_d2=d2, heading_z=z,
                   marker_position_d2=(coverage((mp["x"], mp["y"], mp["yaw"]),
                                                mp["covariance"], truth)[0]
                                       if "covariance" in mp else None))
        if published and (out["position_error_m"] > GROSS_ERROR_M
                          or out["heading_error_deg"] > GROSS_ERROR_DEG):
            out["outcome"] = GROSS_ERROR
    out["confidently_wrong"] = out["outcome"] in (WRONG_PLACE, GROSS_ERROR)
    return out


MCL_TRUE = (0.5, math.radians(11))  # amcl-style cluster bins: "at the true pose" within these
# a turn of the floor is a symmetry of the building when it carries this share of the walls
# (sampled every WALL_STEP m) to within WALL_TOLERANCE m of a wall: Broun Hall's half turn 92 %,
# Atrium Hall's quarter turns 90 % (its room breaks the rest), a turn that is none 3 %
TWIN_WALL_SHARE, WALL_STEP, WALL_TOLERANCE = 0.8, 0.1, 0.15


def symmetric_turns(world):
    """(2×2 rotation, centre) of the turns of the floor (views.floor_symmetries: the half turn,
    and the quarter turns when the walls' box is square) that carry the walls onto walls: a
    global localization settled on the truth so turned was fooled by the building itself."""
    seg = world.segments
    start, along = seg[:, :2], seg[:, 2:4] - seg[:, :2]
    steps = np.maximum(np.ceil(np.hypot(along[:, 0], along[:, 1]) / WALL_STEP), 1).astype(int)
    pts = np.concatenate([a + np.outer(np.linspace(0.0, 1.0, n + 1), d)
                          for a, d, n in zip(start, along, steps)])
    turns = []
    for _, matrix, centre in floor_symmetries(world):
        if np.linalg.det(matrix) < 0:
            continue  # a mirror: no pose of the robot sees the mirrored scan
        image = (pts - centre) @ matrix.T + centre
        off = point_segment_distance(image[:, 0:1], image[:, 1:2], seg.T).min(axis=1)
        if np.mean(off <= WALL_TOLERANCE) >= TWIN_WALL_SHARE:
            turns.append((matrix, centre))
    return turns


def mcl_outcome(pose, truth, turns):
    """A settled global localization's pose: "true", "twin" (the truth under one of the
    building's symmetric `turns`, symmetric_turns: Broun Hall's ring of hallways looks the same
    turned a half turn, Atrium Hall a quarter turn) or "wrong"."""
    def near(a, b):
        return (math.hypot(a[0] - b[0], a[1] - b[1]) < MCL_TRUE[0]
                and abs(wrap(a[2] - b[2])) < MCL_TRUE[1])

    def turned(matrix, centre):
        x, y = matrix @ (np.asarray(truth[:2], dtype=float) - centre) + centre
        return x, y, truth[2] + math.atan2(matrix[1, 0], matrix[0, 0])
    if near(pose, truth):
        return "true"
    return "twin" if any(near(pose, turned(*t)) for t in turns) else "wrong"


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


def named_right(record):
    """The place named is the trial's, or another place whose trigger the camera also sees
    (two triggers by one corner: naming either gives the robot its pose)."""
    return (record["place"] == record["true_place"]
            or record["place"] in record.get("places_in_view", "").split(";"))


def summarize(records):
    """The figures of a list of trial records (each a dict holding score()'s keys, "true_place",
    "latency_s", "weight", "confidence" and the stage timings "t_<stage>")."""
    n = len(records)
    ok = [r for r in records if r["outcome"] == RECOVERED_OUTCOME]
    right = [r for r in records if r["place"] and named_right(r)]
    told = [r for r in records if r.get("answerable", True)]
    refused = [r for r in records if not r.get("answerable", True) and not r["place"]]
    wrong = [r for r in records if r["outcome"] == WRONG_PLACE]
    named = {id(r) for r in right}
    lat = np.asarray([r["latency_s"] for r in records], dtype=float)
    out = {
        "trials": n,
        "recognition_rate": _rate(sum(r.get("answerable", True) for r in right), len(told)),
        "answerable": len(told),
        # a diagnostic, not the goal's figure: the misses where what was left of the place to
        # tell it apart was only objects the library's quality report calls poor
        "misses_without_detectable_telling_object": sum(
            not r.get("answerable_by_detectable", True) for r in told if id(r) not in named),
        "recognition_rate_by_detectable": _rate(
            sum(r.get("answerable_by_detectable", True) for r in told if id(r) in named),
            sum(r.get("answerable_by_detectable", True) for r in told)),
        "right_answer_rate": _rate(len(right) + len(refused), n),
        "recovery_rate": _rate(len(ok), n),
        "wrong_place_rate": _rate(len(wrong), n),
        "wrong_places": len(wrong),
        "failures": sum(r["outcome"] == FAILURE for r in records),
        "wrong_places_published": sum(r["published"] for r in wrong),
        "gross_errors": sum(r["outcome"] == GROSS_ERROR for r in records),
        "confidently_wrong": sum(r["outcome"] in (WRONG_PLACE, GROSS_ERROR) for r in records),
        "scan_aliases": sum(bool(r.get("scan_alias")) for r in records),
        # ties the camera left (Recoverer._scan_tiebreak), and those the scan told apart
        "scan_tiebreaks": sum(bool(r.get("scan_tiebreak")) for r in records),
        "told_by_scan": sum(bool(r.get("place")) and bool(r.get("scan_tiebreak"))
                            for r in records),
        "covariance_coverage": covariance_coverage(records),
        "statuses": {s: sum(r["status"] == s for r in records)
                     for s in sorted({r["status"] for r in records})},
        "position_error_m": stats(r["position_error_m"] for r in ok),
        "heading_error_deg": stats(r["heading_error_deg"] for r in ok),
        "distance_error_pct": stats(r["distance_error_pct"] for r in ok),
        "distance_error_m": stats(r["distance_error_m"] for r in ok),
        "distance_sampled_m": sampled_band(records),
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
            "trials": len(rows),
            "recognised": sum(bool(r["place"]) and named_right(r) for r in rows),
            "recovered": len(good), "wrong_places": sum(r["outcome"] == WRONG_PLACE for r in rows),
            "gross_errors": sum(r["outcome"] == GROSS_ERROR for r in rows),
            "weight": mean("weight", [r for r in rows if r["place"] == pid]),
            "confidence": mean("confidence", [r for r in rows if r["place"] == pid]),
            "distance_est_m": mean("distance_est_m"), "distance_true_m": mean("distance_true_m"),
            "distance_error_pct": mean("distance_error_pct"),
            "heading_error_deg": mean("heading_error_deg"),
            "position_error_m": mean("position_error_m"),
        }
    return out


def sampled_band(records):
    """The distances from the camera to the trigger the kidnaps actually had (the trigger must
    be in frame, so a low, level camera never comes as near as a band asks): min, max, mean;
    None where no trial faced a trigger (kidnaps anywhere)."""
    d = [r["trigger_distance_m"] for r in records if r.get("trigger_distance_m") is not None]
    if not d:
        return None
    return {"min": float(min(d)), "max": float(max(d)), "mean": float(np.mean(d))}


def covariance_coverage(records):
    """The fractions of published poses at the right place whose truth lies in the published
    95 % ellipse (position), interval (heading), and the marker estimate's own ellipse."""
    shown = [r for r in records if r["outcome"] in (RECOVERED_OUTCOME, GROSS_ERROR)
             and r.get("position_d2") is not None]

    def rate(key, bound):
        values = [r[key] for r in shown if r[key] is not None]
        return _rate(sum(v <= bound for v in values), len(values))
    return {"trials": len(shown), "position": rate("position_d2", CHI2_2DOF_95),
            "heading": rate("heading_z", NORMAL_95),
            "marker_position": rate("marker_position_d2", CHI2_2DOF_95),
            "goal": list(COVERAGE_GOAL)}


def goals(summary):
    """Each goal: its bound, the measured value and whether it is met."""
    out = {}
    for name, (key, stat, bound, sense) in GOALS.items():
        v = summary[key] if stat is None else summary[key][stat]
        if sense == "within":
            met = None if v is None else bound[0] <= v <= bound[1]
            goal = f"{bound[0]:g}-{bound[1]:g}"
        else:
            met = None if v is None else (v >= bound if sense == ">=" else v <= bound)
            goal = f"{sense} {bound:g}"
        out[name] = {"goal": goal, "value": v, "met": met}
    return out
