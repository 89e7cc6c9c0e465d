"""Evaluation campaigns: a small campaign's outputs are complete and deterministic, and the
scores are right on cases whose answer is known."""
import csv
import dataclasses
import json
import math
import os
from types import SimpleNamespace

import numpy as np
import pytest
import yaml

from kidnap_recovery.cli import main
from kidnap_recovery.commands.evaluate import passed_over
from kidnap_recovery.errors import InputError
from kidnap_recovery.evaluation import Evaluation, score, summarize
from kidnap_recovery.evaluation.campaigns import CAMPAIGNS
from kidnap_recovery.evaluation.realistic import Profile
from kidnap_recovery.evaluation.report import build_summary
from kidnap_recovery.evaluation.scoring import (FAILURE, GROSS_ERROR, RECOVERED_OUTCOME,
                                                WRONG_PLACE, goals, mcl_outcome,
                                                symmetric_turns)
from kidnap_recovery.evaluation.views import COVER_BGR, adversarial_cases, in_view, sees_case
from kidnap_recovery.geometry import PoseEstimate
from kidnap_recovery.policy.leg import BAND
from kidnap_recovery.pose2d import wrap
from kidnap_recovery.recovery import (NO_TRIGGER, NOT_RECOGNISED, RECOVERED, SCAN_REJECTED,
                                      RecoveryResult)
from kidnap_recovery.sim.world import World

from conftest import REPO

WORLD = os.path.join(REPO, "config/broun_hall/world.yaml")
LIB = os.path.join(REPO, "config/broun_hall/library.yaml")
SUMMARY_KEYS = {"trials", "recognition_rate", "wrong_place_rate", "position_error_m",
                "heading_error_deg", "distance_error_pct", "latency_s", "per_place",
                "per_stage_s", "goals", "campaigns"}


def result(library, place, status=RECOVERED, pose=None):
    rec = SimpleNamespace(place=library.places[place] if place else None)
    return RecoveryResult(status, "test", rec, pose)


def estimate(x, y, yaw, distance):
    return PoseEstimate(x, y, yaw, [0.0] * 36, distance, 0.0, "pnp")


def record(sc, true_place, latency=0.1, **kw):
    return {**sc, "true_place": true_place, "latency_s": latency, "weight": 1.0,
            "confidence": 1.0, **kw}


# -- scoring ------------------------------------------------------------------------------------
def test_a_perfect_estimate_scores_zero_error(library):
    m = library.places["B"].marker  # (30, 1.5) facing -x
    truth = (24.0, 1.5, math.pi)
    camera = (23.9, 1.5)  # 0.1 m ahead of the base
    d = math.hypot(m.x - camera[0], m.y - camera[1])
    sc = score(result(library, "B", pose=estimate(*truth, d)), truth, {"B"}, camera, library)
    assert sc["outcome"] == RECOVERED_OUTCOME and sc["published"]
    assert sc["position_error_m"] == 0 and sc["heading_error_deg"] == 0
    assert sc["distance_error_pct"] == 0 and sc["distance_true_m"] == pytest.approx(6.1)
    assert sc["marker_position_error_m"] == 0 and sc["marker_heading_error_deg"] == 0


def test_errors_are_measured_against_the_truth(library):
    truth = (24.0, 1.5, math.pi)
    est = estimate(24.03, 1.54, math.pi - math.radians(2), 6.1 * 1.01)
    sc = score(result(library, "B", pose=est), truth, {"B"}, (23.9, 1.5), library)
    assert sc["position_error_m"] == pytest.approx(0.05)
    assert sc["heading_error_deg"] == pytest.approx(2.0)
    assert sc["distance_error_pct"] == pytest.approx(1.0)
    # the scan refined a marker estimate 0.3 m off: both are scored
    est.details["marker_pose"] = {"x": 24.3, "y": 1.5, "yaw": math.pi}
    sc = score(result(library, "B", pose=est), truth, {"B"}, (23.9, 1.5), library)
    assert sc["marker_position_error_m"] == pytest.approx(0.3)
    assert sc["position_error_m"] == pytest.approx(0.05)


def test_a_wrong_place_counts_as_wrong_not_as_a_large_error(library):
    truth = (24.0, 1.5, math.pi)
    far_off = estimate(3.0, 1.5, 0.0, 3.0)  # where A's marker would put the robot
    wrong = score(result(library, "A", pose=far_off), truth, {"B"}, (23.9, 1.5), library)
    assert wrong["outcome"] == WRONG_PLACE and wrong["place"] == "A"
    assert wrong["position_error_m"] is None and wrong["distance_error_pct"] is None
    # caught by the scan check: still a wrong place (the recognizer named it), not published
    caught = score(result(library, "A", SCAN_REJECTED, far_off), truth, {"B"}, (23.9, 1.5),
                   library)
    assert caught["outcome"] == WRONG_PLACE and not caught["published"]
    good = score(result(library, "B", pose=estimate(*truth, 6.1)), truth, {"B"}, (23.9, 1.5),
                 library)
    failed = score(result(library, None, NOT_RECOGNISED), truth, {"B"}, (23.9, 1.5), library)
    assert failed["outcome"] == FAILURE
    s = summarize([record(good, "B"), record(wrong, "B"), record(caught, "B"),
                   record(failed, "B")])
    assert s["trials"] == 4 and s["wrong_places"] == 2 and s["wrong_places_published"] == 1
    assert s["wrong_place_rate"] == 0.5 and s["recognition_rate"] == 0.25
    assert s["position_error_m"]["n"] == 1 and s["position_error_m"]["max"] == 0
    assert s["per_place"]["B"]["wrong_places"] == 2


def test_naming_another_place_whose_trigger_is_also_in_view_is_right(library):
    """Two triggers by one corner: the robot named the other, and has its pose from it."""
    truth = (24.0, 1.5, math.pi)
    other = score(result(library, "C", pose=estimate(*truth, 6.1)), truth, {"B", "C"},
                  (23.9, 1.5), library)
    assert other["outcome"] == RECOVERED_OUTCOME
    beside = dict(record(other, "B"), places_in_view="B;C")
    elsewhere = dict(record(other, "B"), places_in_view="B")  # C's trigger is not in view
    assert summarize([beside])["recognition_rate"] == 1.0
    assert summarize([elsewhere])["recognition_rate"] == 0.0


def test_a_gross_error_is_confidently_wrong_and_not_averaged_in(library):
    truth = (24.0, 1.5, math.pi)
    cov = np.diag([0.1, 0.1, 0.0, 0.0, 0.0, math.radians(2)]) ** 2

    def at(x, y, yaw):
        return score(result(library, "B", pose=PoseEstimate(x, y, yaw, list(cov.ravel()), 6.1,
                                                            0.0, "pnp")),
                     truth, {"B"}, (23.9, 1.5), library)
    good = at(24.05, 1.5, math.pi)  # 0.5 σ: inside the 95 % ellipse
    slight = at(24.0, 1.8, math.pi - math.radians(1))  # 3 σ: outside, yet not gross
    far = at(24.6, 1.5, math.pi)  # 0.6 m off
    turned = at(24.0, 1.5, math.pi - math.radians(12))  # 12° off
    assert good["outcome"] == slight["outcome"] == RECOVERED_OUTCOME
    assert far["outcome"] == turned["outcome"] == GROSS_ERROR
    assert far["confidently_wrong"] and turned["confidently_wrong"]
    assert good["position_d2"] == pytest.approx(0.25) and slight["position_d2"] == pytest.approx(9)
    wrong = score(result(library, "A", pose=estimate(3.0, 1.5, 0.0, 3.0)), truth, {"B"},
                  (23.9, 1.5), library)
    s = summarize([record(r, "B") for r in (good, slight, far, turned, wrong)])
    assert s["gross_errors"] == 2 and s["confidently_wrong"] == 3
    assert s["position_error_m"]["n"] == 2 and s["position_error_m"]["max"] == pytest.approx(0.3)
    assert s["recovery_rate"] == pytest.approx(0.4)
    c = s["covariance_coverage"]  # over the four published poses at the right place
    assert c["trials"] == 4 and c["position"] == 0.5 and c["heading"] == 0.75
    assert goals(s)["confidently wrong"]["met"] is False


def test_the_right_place_with_a_rejected_pose_is_a_failure(library):
    truth = (24.0, 1.5, math.pi)
    sc = score(result(library, "B", SCAN_REJECTED, estimate(*truth, 6.1)), truth, {"B"},
               (23.9, 1.5), library)
    assert sc["outcome"] == FAILURE and sc["position_error_m"] == 0  # kept for the log
    s = summarize([record(sc, "B")])
    assert s["recognition_rate"] == 1.0 and s["recovery_rate"] == 0.0
    assert s["position_error_m"]["mean"] is None  # only published poses are scored


# -- campaigns ----------------------------------------------------------------------------------
def test_small_campaign_writes_a_complete_report(tmp_path, capsys):
    out = tmp_path / "eval"
    assert main(["evaluate", "--world", WORLD, "--library", LIB, "--trials", "3", "--seed", "5",
                 "--out", str(out), "--campaign", "random", "offcentre", "--json"]) == 0
    summary = json.loads(capsys.readouterr().out)
    assert set(summary) >= SUMMARY_KEYS
    for key in ("position_error_m", "heading_error_deg", "distance_error_pct"):
        assert set(summary[key]) >= {"mean", "median", "p95", "max"}
    assert set(summary["latency_s"]) >= {"p50", "p95"}
    assert summary["trials"] == 3 and set(summary["campaigns"]) == {"random", "offcentre"}
    assert json.loads((out / "summary.json").read_text()) == summary
    rows = list(csv.DictReader((out / "trials.csv").open()))
    assert len(rows) == 6 and {r["campaign"] for r in rows} == {"random", "offcentre"}
    # the sampler only kidnaps to poses that see a trigger and its objects, 2-10 m away: each
    # of these six (A, B, C at random, B off the centre line) is recognised and posed within
    # 0.1 m (the campaign's mean is 0.03 m); a miss here is a defect, not bad luck
    assert [r["true_place"] for r in rows] == ["A", "B", "C", "B", "B", "B"]
    for r in rows:
        assert r["outcome"] == "recovered" and r["in_view"] == "True", r
        assert float(r["position_error_m"]) < 0.1 and float(r["heading_error_deg"]) < 1.0, r
    assert summary["recognition_rate"] == 1.0 and summary["wrong_place_rate"] == 0
    # no plan in the thesis's library: every place at the default band, and what was sampled
    distances = summary["settings"]["distances"]
    assert distances["source"] == "default" and distances["planned"] == {}
    assert distances["places_by_default"] == list("ABCDEF")
    sampled = summary["campaigns"]["random"]["distance_sampled_m"]
    assert 2.0 <= sampled["min"] <= sampled["mean"] <= sampled["max"] <= 10.5
    report = (out / "report.md").read_text()
    assert (f"2-10 m away, places in turn; sampled {sampled['min']:.2f}-{sampled['max']:.2f} m"
            in report)
    for heading in ("## Goals", "as Table 11", "as Table 13", "## Plots"):
        assert heading in report
    assert "Table 11, §4.3.1" in report and "§4.3.3" in report  # the thesis, quoted
    for png in ("error_vs_distance.png", "map.png"):
        assert (out / png).stat().st_size > 1000


def test_campaigns_are_deterministic_for_a_seed(world, library, tmp_path):
    def run():
        ev = Evaluation(world, library, seed=9, asset_dir=str(tmp_path))
        return [{k: v for k, v in r.items() if not (k.startswith("t_") or k == "latency_s")}
                for r in ev.run("random", 2)]
    assert run() == run()


def test_random_kidnaps_keep_to_each_places_planned_distances(world, library, tmp_path):
    """A place the library's plan promised from 6-7 m is kidnapped to there; the others, which
    it has no record for, at the default 2-10 m; summary.json says which band came from where."""
    planned = dataclasses.replace(library, extra={"marking": {"places": [
        {"id": "B", "distance_m": [6.0, 7.0]}]}})
    ev = Evaluation(world, planned, seed=2, asset_dir=str(tmp_path))
    for i in range(12):
        case, pose, _, _ = ev.kidnap("random", i)
        d = math.hypot(pose[0] - case.target.x, pose[1] - case.target.y)
        lo, hi = (6.0, 7.0) if case.place == "B" else (2.0, 10.0)
        assert lo <= d <= hi, (case.place, d)
    assert ev.distances() == {"source": "plan (library marking.places[].distance_m)",
                              "default": [2.0, 10.0], "planned": {"B": [6.0, 7.0]},
                              "places_by_default": list("ACDEF")}


def test_a_place_no_kidnap_pose_views_is_passed_over_and_said_so(world, library, tmp_path):
    """A place the camera cannot view from its band (here a plan promising B from 40 m, more than
    the hallway holds) has no recognition to measure: the campaign runs over the others, and says
    which it passed over and why, instead of stopping (ipa320's apartment, a trigger hidden in a
    corner)."""
    planned = dataclasses.replace(library, extra={"marking": {"places": [
        {"id": "B", "distance_m": [40.0, 41.0]}]}})
    ev = Evaluation(world, planned, seed=2, asset_dir=str(tmp_path))
    kidnapped = {ev.kidnap("random", i)[0].place for i in range(10)}
    assert kidnapped == set("ACDEF")
    assert list(ev.unviewable) == ["B"] and "no pose 40.0-41.0 m" in ev.unviewable["B"]
    said = passed_over({"settings": {"unviewable_places": ev.unviewable}})
    assert len(said) == 1 and said[0].startswith("passed over place B (case B: no pose 40.0")
    everywhere = dataclasses.replace(library, extra={"marking": {"places": [
        {"id": p, "distance_m": [40.0, 41.0]} for p in library.places]}})
    with pytest.raises(InputError, match="no place is in view of any kidnap pose"):
        Evaluation(world, everywhere, seed=2, asset_dir=str(tmp_path)).kidnap("random", 0)


def test_an_adversarial_case_no_kidnap_pose_views_is_passed_over_too(world, library, tmp_path):
    """The adversarial campaign's kidnaps are sampled within 8 m: a place no pose views from
    there (here the room F, from 7.5-8 m) is passed over with its covered cases instead of the
    whole evaluation stopping (ipa320's apartment: P41 with its object covered)."""
    ev = Evaluation(world, library, seed=2, asset_dir=str(tmp_path), distance=(7.5, 30.0))
    cases = ev.cases("adversarial")
    assert cases and not any(c.place == "F" for c in cases)
    assert any(c.place is None for c in cases)  # the stray triggers are still there
    assert list(ev.unviewable) == ["F"] and "no pose 7.5-8.0 m" in ev.unviewable["F"]


def test_a_wrong_plan_record_stops_the_evaluation_naming_file_and_key(world, library, tmp_path):
    planned = dataclasses.replace(library, extra={"marking": {"places": [
        {"id": "B", "distance_m": [7.0]}]}})
    with pytest.raises(InputError) as e:
        Evaluation(world, planned, seed=2, asset_dir=str(tmp_path))
    assert str(e.value) == (f"{library.source}: marking.places[0].distance_m: expected "
                            "[min, max] in metres with 0 <= min < max, got [7.0]")


def test_mcl_sees_the_random_campaigns_kidnaps(world, library, tmp_path):
    ev = Evaluation(world, library, seed=4, asset_dir=str(tmp_path), mcl_time=1.0)
    _, pose, ranges, _ = ev.kidnap("random", 0)
    _, pose_mcl, ranges_mcl, _ = ev.kidnap("mcl", 0)
    assert pose == pose_mcl and (ranges == ranges_mcl).all()
    rec = ev.mcl_trial(0)
    assert rec["mcl_outcome"] in ("true", "twin", "wrong", "none") and rec["mcl_updates"] >= 1


@pytest.mark.parametrize("building, turns", [("broun_hall", [180]),
                                             ("atrium_hall", [180, 90, -90])])
def test_a_global_localization_fooled_by_the_buildings_own_symmetry_is_a_twin(building, turns):
    world = World.load(os.path.join(REPO, "config", building, "world.yaml"))
    found = symmetric_turns(world)
    assert [round(math.degrees(math.atan2(m[1, 0], m[0, 0]))) for m, _ in found] == turns
    x0, y0, x1, y1 = world.bounds
    cx, cy = (x0 + x1) / 2, (y0 + y1) / 2
    truth = (cx + 4.0, cy + 1.0, 0.3)
    quarter = (cx - 1.0, cy + 4.0, 0.3 + math.pi / 2)  # the truth a quarter turn about the centre
    half = (cx - 4.0, cy - 1.0, 0.3 + math.pi)
    assert mcl_outcome(truth, truth, found) == "true"
    assert mcl_outcome(half, truth, found) == "twin"
    assert mcl_outcome(quarter, truth, found) == ("twin" if 90 in turns else "wrong")
    assert mcl_outcome((truth[0] + 1.0, truth[1], truth[2]), truth, found) == "wrong"


def test_adversarial_cases_cover_strays_lookalikes_and_covered_objects(world, library,
                                                                      tmp_path):
    cases = adversarial_cases(world, library, str(tmp_path))
    names = [c.name for c in cases]
    assert sum(c.place is None for c in cases) >= 4  # stray triggers
    assert any("look-alike" in n for n in names) and "B without door" in names
    covered = next(c for c in cases if c.name == "B without door")
    door = next(o for o in covered.world.objects if o.id == "B_door")
    assert door.texture is None and door.color == COVER_BGR
    assert next(o for o in world.objects if o.id == "B_door").texture is not None  # a copy
    ev = Evaluation(world, library, seed=1, asset_dir=str(tmp_path))
    stray = next(c for c in cases if c.place is None)
    sim = ev.sim(stray.world, "adversarial")
    _, pose, _, _ = ev.kidnap("adversarial", names.index(stray.name))
    assert sees_case(sim.renderer, stray, pose)
    assert in_view(sim.renderer, stray.world.segments, (pose[0], pose[1], pose[2] + math.pi),
                   stray.target) == 0.0  # turned away


def test_evaluate_refuses_bad_input(tmp_path, capsys):
    args = ["evaluate", "--library", LIB, "--trials", "1", "--seed", "0", "--out", str(tmp_path)]
    assert main(args + ["--world", str(tmp_path / "missing.yaml")]) == 2
    assert "missing.yaml" in capsys.readouterr().err
    with pytest.raises(SystemExit) as e:
        main(["evaluate", "--world", WORLD, "--library", LIB, "--trials", "0", "--seed", "0",
              "--out", str(tmp_path)])
    assert e.value.code == 2
    assert set(CAMPAIGNS) == {"random", "offcentre", "covered", "adversarial", "mcl", "fiducial"}


def test_the_thesis_room_model_turns_to_the_second_marker(world, library, tmp_path):
    ev = Evaluation(world, library, seed=1, asset_dir=str(tmp_path), pose_model="thesis")
    rec = ev.recoverer()
    f = list(library.places).index("F")
    records = [ev.trial("random", f + 6 * k, rec) for k in range(3)]
    assert all(r["true_place"] == "F" for r in records)
    recovered = [r for r in records if r["outcome"] == "recovered"]
    assert len(recovered) >= 2, [r["reason"] for r in records]
    for r in recovered:  # scored where the second frame was taken, after the turn
        assert r["position_error_m"] < 0.5 and r["heading_error_deg"] < 3.5  # the thesis: 0.31 m


def test_an_anywhere_search_turns_as_the_node_does(world, library, tmp_path):
    """The campaign's search is the node's SearchPlan with config/recovery.yaml's parameters
    (recovery_checks.py checks the node's cmd_vel turns against the same file): with nothing
    in sight, one frame per view, search_step_deg turns until a full turn is done."""
    with open(os.path.join(REPO, "config", "recovery.yaml")) as f:
        step = math.radians(yaml.safe_load(f)["search_step_deg"])
    ev = Evaluation(world, library, seed=3, asset_dir=str(tmp_path))
    yaws = []

    class NothingInSight:
        scan_matcher = None

        def recover(self, image, scan, around=()):
            yaws.append(ev.sim(world, "random").robot.pose[2])
            return RecoveryResult(NO_TRIGGER, "no trigger marker in sight",
                                  timings={"total": 0.0})

    record = ev.trial("random", 0, NothingInSight(), anywhere=True)
    per_spot = math.ceil(2 * math.pi / step) + 1
    turns = [abs(wrap(b - a)) for a, b in zip(yaws[:per_spot], yaws[1:per_spot])]
    assert turns[:-1] == pytest.approx([step] * (len(turns) - 1), abs=math.radians(2))
    assert sum(turns) == pytest.approx(2 * math.pi, abs=math.radians(3))
    assert record["reason"] == "no trigger marker in sight"
    # without --anywhere a trial stays at its view, never turning or driving
    yaws.clear()
    record = ev.trial("random", 1, NothingInSight())
    assert record["views"] == 1 and len(yaws) == 1 and record["drive_legs"] == 0


def test_an_anywhere_search_drives_on_after_each_full_turn(world, library, tmp_path):
    """With nothing in sight, after each full turn the robot drives a leg (the plan's heading,
    stopping short of the world's walls) and turns again, drive_legs times, then gives up."""
    ev = Evaluation(world, library, seed=3, asset_dir=str(tmp_path))
    sim = ev.sim(world, "random")
    spots = []

    class NothingInSight:
        scan_matcher = None

        def recover(self, image, scan, around=()):
            spots.append(sim.robot.pose[:2])
            return RecoveryResult(NO_TRIGGER, "no trigger marker in sight",
                                  timings={"total": 0.0})

    record = ev.trial("random", 0, NothingInSight(), anywhere=True)
    search = ev.params.search
    per_spot = math.ceil(2 * math.pi / search.search_step) + 1
    assert record["drive_legs"] == search.drive_legs == 3
    assert record["views"] == len(spots) == per_spot * (search.drive_legs + 1)
    starts = spots[::per_spot]
    legs = [math.dist(a, b) for a, b in zip(starts, starts[1:])]
    assert all(0 < d <= search.drive_leg_length + 0.01 for d in legs)
    assert record["driven_m"] == pytest.approx(sum(legs), abs=0.05)  # odometry, a little off
    # every spot keeps the robot's clearance from the world's walls
    assert min(sim.clearance(x, y) for x, y in starts) >= BAND - 1e-6
    # summary.json: how many trials drove, how many of them recovered, how far
    drives = build_summary({"random": [record]}, {"anywhere": True})["drives"]
    assert drives == {"trials_driven": 1, "recovered_after_driving": 0, "legs": 3,
                      "distance_m": drives["distance_m"]}
    assert drives["distance_m"]["mean"] == record["driven_m"]
    assert "drives" not in build_summary({"random": [record]}, {})  # facing a trigger: none


def test_a_trigger_not_recognised_is_retried_as_the_node_does(world, library, tmp_path):
    ev = Evaluation(world, library, seed=3, asset_dir=str(tmp_path))
    frames = []

    class NeverRecognised:
        scan_matcher = None

        def recover(self, image, scan, around=()):
            frames.append(image)
            return RecoveryResult(NOT_RECOGNISED, "place B not confirmed",
                                  timings={"total": 0.0})

    ev.trial("random", 1, NeverRecognised())
    assert len(frames) == ev.params.search.attempts_per_view == 3  # config/recovery.yaml
    assert (frames[0] != frames[1]).any()  # a new frame each time


def test_a_retried_frame_is_taken_after_the_wait_the_people_walking_on(world, library,
                                                                       tmp_path):
    ev = Evaluation(world, library, seed=3, asset_dir=str(tmp_path),
                    profile=Profile.named("ideal", ["clutter"]))
    looks = []

    class NeverRecognised:
        scan_matcher = None

        def recover(self, image, scan, around=()):
            sim = ev.sim(ev.world, "random")
            looks.append((sim.clock, sim.robot.pose, [(f.x, f.y) for f in sim.renderer.crowd]))
            return RecoveryResult(NOT_RECOGNISED, "place B not confirmed",
                                  timings={"total": 0.0})

    ev.trial("random", 0, NeverRecognised())
    (t0, pose0, crowd0), (t1, pose1, crowd1) = looks[:2]
    search = ev.params.search
    assert search.retry_wait > 0
    assert t1 - t0 == pytest.approx(search.retry_wait + 1.0 / world.camera_rate)
    assert pose1 == pose0  # standing still meanwhile
    assert crowd1 != crowd0  # the walkers walked on


def test_a_trials_refinement_does_not_depend_on_the_trials_before_it(world, library, tmp_path):
    """Each trial draws the scan matcher's random stream from its own seed: a trial refines
    its pose the same however many draws the refinements before it took."""
    def third_trial(drawn_before):
        ev = Evaluation(world, library, seed=5, asset_dir=str(tmp_path))
        rec = ev.recoverer()
        for i in range(2):
            ev.trial("random", i, rec)
        rec.scan_matcher.rng.standard_normal(drawn_before)  # earlier refinements drew more
        return ev.trial("random", 2, rec)
    few, many = third_trial(0), third_trial(5000)
    assert few["outcome"] == many["outcome"] == RECOVERED_OUTCOME
    assert (few["est_x"], few["est_y"], few["est_yaw"]) == (
        many["est_x"], many["est_y"], many["est_yaw"])


def test_a_view_without_a_pose_is_approached_to_the_triggers_head_on_view(world, library,
                                                                          tmp_path):
    """A trigger seen in every frame of the kidnap's view without a pose published: the robot
    drives (in the simulator, by its odometry) to the trigger's head-on view, and frames there
    see the marker on their camera's axis from about the standoff's distance."""
    ev = Evaluation(world, library, seed=3, asset_dir=str(tmp_path))
    real, sim = ev.recoverer(), ev.sim(world, "random")
    seen = []

    class NeverTold:
        scan_matcher = None

        def recover(self, image, scan, around=()):
            result = real.recover(image, scan)
            seen.append((sim.robot.pose, result.standoff))
            return dataclasses.replace(result, status=NOT_RECOGNISED, reason="not told")

    record = ev.trial("random", 4, NeverTold())
    attempts = ev.params.search.attempts_per_view
    assert record["approaches"] == 1 and record["drive_legs"] == 0
    assert record["views"] == 2 * attempts and record["reason"] == "not told"
    (x, y, yaw), standoff = seen[attempts]  # the first frame at the head-on view
    m = library.places[record["true_place"]].marker
    along = (x - m.x) * math.cos(m.yaw) + (y - m.y) * math.sin(m.yaw)
    across = -(x - m.x) * math.sin(m.yaw) + (y - m.y) * math.cos(m.yaw)
    assert along == pytest.approx(seen[0][1].distance + 0.1, abs=0.3) and abs(across) < 0.3
    assert abs(wrap(math.atan2(m.y - y, m.x - x) - yaw)) < math.radians(5)
    assert standoff.away < ev.params.search.approach_tolerance  # there: no second approach
    assert record["approached_m"] == pytest.approx(seen[0][1].away, abs=0.1)
    went = build_summary({"random": [record]}, {})["approaches"]
    assert went["trials"] == 1 and went["recovered"] == 0
