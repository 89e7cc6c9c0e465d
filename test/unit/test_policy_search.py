"""SearchPlan on recorded sequences: what the robot does, frame after frame."""
import math

import numpy as np
import pytest

from kidnap_recovery.policy.leg import BAND, Surroundings, clear_ahead
from kidnap_recovery.policy.params import SearchParams
from kidnap_recovery.policy.search import Drive, Finish, Look, SearchPlan, Survey, Turn
from kidnap_recovery.recovery import (NEEDS_SECOND, NO_TRIGGER, NOT_RECOGNISED, RECOVERED,
                                      SCAN_REJECTED, Scan)
from kidnap_recovery.pose2d import wrap
from kidnap_recovery.prediction import Standoff
from kidnap_recovery.sim.laser import Laser

from policy_helpers import result

P = SearchParams(attempts_per_view=2, drive_legs=0)  # 40° steps, turning only (the thesis)


def play(plan, looks, turn_error=0.0, scans=lambda yaw: None):
    """Runs the plan, answering its Looks with `looks` in order, each Turn with the angle asked
    plus turn_error (odometry), each Survey with scans(the robot's heading) and each Drive with
    the distance asked; returns the actions it took and the last one."""
    actions, looks, yaw = [], iter(looks), 0.0
    action = plan.start()
    while not isinstance(action, Finish):
        actions.append(action)
        if isinstance(action, Look):
            answer = next(looks)
        elif isinstance(action, Turn):
            answer = action.angle + turn_error
            yaw += answer
        elif isinstance(action, Survey):
            answer = scans(yaw)
        else:
            answer = action.distance
        action = plan.send(answer)
    return actions, action


def kinds(actions):
    return "".join({Look: "L", Turn: "T", Survey: "S", Drive: "D"}[type(a)] for a in actions)


def test_recognised_at_once():
    actions, done = play(SearchPlan(P), [result(RECOVERED)])
    assert kinds(actions) == "L" and done.result.ok and done.reason is None


def test_search_that_finds_nothing_after_a_full_turn():
    actions, done = play(SearchPlan(P), [result(NO_TRIGGER, place=None)] * 20)
    turns = [a.angle for a in actions if isinstance(a, Turn)]
    # no trigger: one frame per view, 40° steps, the last one what remains of the full turn
    assert kinds(actions) == "LT" * 9 + "L"
    assert turns == pytest.approx([P.search_step] * 9)
    assert sum(turns) == pytest.approx(2 * math.pi)
    assert done.reason.startswith("no usable view after a full turn")
    assert actions[1].status == "searching: no_trigger None; turning (0° of 360° so far)"


def test_odometry_that_under_reports_adds_no_sliver_of_a_turn():
    # 9 steps of 40° read as 39.6° each: 356.4° by odometry, 3.6° left is no new view
    actions, done = play(SearchPlan(P), [result(NO_TRIGGER, place=None)] * 20,
                         turn_error=math.radians(-0.4))
    assert [a.angle for a in actions if isinstance(a, Turn)] == pytest.approx([P.search_step] * 9)
    assert done.reason.startswith("no usable view after a full turn")


def test_odometry_decides_when_the_turn_is_full():
    # the robot turns 45° each time it is asked 40°: eight steps make the full turn
    actions, done = play(SearchPlan(P), [result(NO_TRIGGER, place=None)] * 20,
                         turn_error=math.radians(5))
    turns = [a.angle for a in actions if isinstance(a, Turn)]
    assert len(turns) == 8 and not done.result.ok


def test_trigger_seen_but_not_recognised_is_tried_attempts_per_view_times():
    seq = [result(NOT_RECOGNISED), result(NOT_RECOGNISED),  # this view: two frames
           result(NO_TRIGGER, place=None),  # the next view: nothing, one frame
           result(NOT_RECOGNISED), result(RECOVERED)]
    actions, done = play(SearchPlan(P), seq)
    assert kinds(actions) == "LLTLTLL"
    assert done.result.ok
    three = SearchParams(attempts_per_view=3, drive_legs=0)
    actions, _ = play(SearchPlan(three), [result(NOT_RECOGNISED)] * 3 + [result(RECOVERED)])
    assert kinds(actions) == "LLLTL"


def test_a_retry_waits_for_whoever_stands_in_the_way_to_walk_on():
    wait = SearchParams(attempts_per_view=3, retry_wait=1.5, drive_legs=0)
    actions, _ = play(SearchPlan(wait), [result(NOT_RECOGNISED)] * 3 + [result(RECOVERED)])
    looks = [a.wait for a in actions if isinstance(a, Look)]
    assert looks == [0.0, 1.5, 1.5, 0.0]  # the first frame of each view at once
    # a room's second sighting retries its stop after the wait too
    first = result(NEEDS_SECOND, place="F", turn=math.radians(-70))
    actions, _ = play(SearchPlan(wait), [first, result(NEEDS_SECOND, place="F"),
                                         result(RECOVERED, place="F")])
    assert [a.wait for a in actions if isinstance(a, Look)] == [0.0, 0.0, 1.5]


def test_a_trigger_lost_on_a_retry_does_not_end_the_view():
    # someone steps in front of the trigger seen a moment ago: the view keeps its attempts
    three = SearchParams(attempts_per_view=3, drive_legs=0)
    seq = [result(NOT_RECOGNISED), result(NO_TRIGGER, place=None), result(RECOVERED)]
    actions, done = play(SearchPlan(three), seq)
    assert kinds(actions) == "LLL" and done.result.ok
    # nor does it stand for the view: the frame that saw the trigger does
    seq = [result(SCAN_REJECTED), result(NO_TRIGGER, place=None), result(NOT_RECOGNISED)]
    _, done = play(SearchPlan(three, turns=False), seq)
    assert done.result.status == SCAN_REJECTED and done.reason == "scan_rejected B"
    # a later frame that gets as far does
    seq = [result(NOT_RECOGNISED, place="B"), result(NOT_RECOGNISED, place="C"),
           result(NO_TRIGGER, place=None)]
    _, done = play(SearchPlan(three, turns=False), seq)
    assert done.reason == "not_recognised C"
    # no trigger at the view's first frame: nothing to wait for, the robot turns
    actions, _ = play(SearchPlan(three), [result(NO_TRIGGER, place=None), result(RECOVERED)])
    assert kinds(actions) == "LTL"


def a_scan(yaw):
    return Scan(np.full(5, 2.0), np.linspace(-0.5, 0.5, 5), 0.1, 5.0)


def test_a_place_a_frame_could_not_tell_from_a_stray_is_not_named_from_that_spot():
    three = SearchParams(attempts_per_view=3, drive_legs=0)
    # a bare wall fits the scan as well, the frame having found one of B's pictures
    doubt = result(NOT_RECOGNISED, stray_alike={"place": "B", "pictures_found": 1})
    # the next frames' fresh noise passes the test: B is still not named from here (without a
    # laser there is no turn of scans to look again with)
    actions, done = play(SearchPlan(three, turns=False),
                         [doubt, result(RECOVERED), result(RECOVERED)])
    assert kinds(actions) == "LLL" + "ST" * 9 and not done.result.ok
    assert done.result is doubt
    # nor at the spot's next view, after a turn; another place is
    seq = [doubt, result(RECOVERED), result(RECOVERED), result(RECOVERED),
           result(RECOVERED, place="C")]
    actions, done = play(SearchPlan(three), seq)
    assert kinds(actions) == "LLLSTLL" and done.result.ok and done.result.place == "C"
    # the doubt is the scene's at that spot: driven elsewhere (an approach), B may be named (the
    # turn before it, with no laser, brings no scans to look again with)
    standoff = Standoff(marker=(5.0, 2.0), position=(3.0, -3.0), distance=4.0, camera_yaw=0.0)
    seq = [result(NOT_RECOGNISED, stray_alike={"place": "B", "pictures_found": 1},
                  standoff=standoff)] * 3 + [result(RECOVERED)]
    actions, done = play(SearchPlan(three), seq)
    assert kinds(actions) == "LLL" + "ST" * 9 + "TDTL" and done.result.ok
    assert done.result.place == "B"
    # a frame that finds another of B's pictures shows what a stray beside one copy would not
    _, done = play(SearchPlan(three, turns=False), [doubt, result(RECOVERED, pictures=2)])
    assert done.result.ok and done.result.place == "B"
    # a frame that names B without any doubt before it publishes at once, as ever
    _, done = play(SearchPlan(three), [result(RECOVERED)])
    assert done.result.ok


def test_a_place_the_scan_could_not_tell_from_a_bare_wall_is_looked_at_again_with_a_turn():
    three = SearchParams(attempts_per_view=3, drive_legs=0)
    doubt = result(NOT_RECOGNISED, stray_alike={"place": "B", "pictures_found": 1})
    # without search turns: a turn with the laser alone, then a frame with its scans
    error = math.radians(0.5)
    actions, done = play(SearchPlan(three, turns=False), [doubt] * 3 + [result(RECOVERED)],
                         turn_error=error, scans=a_scan)
    assert kinds(actions) == "LLL" + "ST" * 9 + "L" and done.result.ok
    assert actions[4].status.startswith("telling a place from a bare wall: turning with the laser")
    around = actions[-1].around
    assert len(around) == 9 and all(isinstance(scan, Scan) for _, scan in around)
    # each stop's rotation from the heading now, by odometry: the turn's last step is what was
    # left of 360°, so the whole turn odometry measured is 360° and one step's error
    assert [r for r, _ in around] == pytest.approx(
        [wrap(k * (P.search_step + error) - 2 * math.pi - error) for k in range(9)])
    # it does not publish: the search's farthest frame is the last
    again = result(NOT_RECOGNISED, stray_alike={"place": "B", "pictures_found": 1})
    _, done = play(SearchPlan(three, turns=False), [doubt] * 3 + [again], scans=a_scan)
    assert not done.result.ok and done.result is again
    # searching: the search's own full turn gathers the scans; back at the heading of the doubt
    nothing = result(NO_TRIGGER, place=None)
    seq = [nothing, doubt, doubt, doubt] + [nothing] * 8 + [result(RECOVERED)]
    actions, done = play(SearchPlan(three), seq, scans=a_scan)
    # (the laser read from the doubt on only: with no legs to drive the search needs no scans)
    assert kinds(actions) == "LT" + "LLLST" + "LST" * 7 + "LS" + "TL" and done.result.ok
    assert actions[-2].angle == pytest.approx(P.search_step)  # 40° on from where it began
    assert len(actions[-1].around) == 9
    # a view it would drive to the head-on view of: the turn first, before driving off
    standoff = Standoff(marker=(5.0, 2.0), position=(3.0, -3.0), distance=4.0, camera_yaw=0.0)
    far = result(NOT_RECOGNISED, stray_alike={"place": "B", "pictures_found": 1},
                 standoff=standoff)
    for turns in (False, True):
        actions, done = play(SearchPlan(three, turns=turns), [far] * 4 + [result(RECOVERED)],
                             scans=a_scan)
        assert kinds(actions) == "LLL" + "ST" * 9 + "L" + "TDT" + "L" and done.result.ok
    # the approach goes by the frame taken after the turn, its standoff seen from the heading
    # the turn ended at (odometry's error over it would turn the earlier one's)
    ahead = Standoff(marker=(5.0, 0.0), position=(3.0, 0.0), distance=2.0, camera_yaw=0.0)
    again = result(NOT_RECOGNISED, stray_alike={"place": "B", "pictures_found": 1},
                   standoff=ahead)
    actions, done = play(SearchPlan(three, turns=False), [far] * 3 + [again, result(RECOVERED)],
                         scans=a_scan)
    assert kinds(actions) == "LLL" + "ST" * 9 + "L" + "D" + "L" and done.result.ok
    assert actions[-2].distance == pytest.approx(3.0)
    # ... not by one that saw less (no place led its vote; its head-on view another trigger's)
    lost = result(NOT_RECOGNISED, place=None, standoff=ahead)
    actions, done = play(SearchPlan(three, turns=False), [far] * 3 + [lost, result(RECOVERED)],
                         scans=a_scan)
    assert kinds(actions) == "LLL" + "ST" * 9 + "L" + "TDT" + "L" and done.result.ok


def test_without_turns_it_gives_up_at_this_view():
    actions, done = play(SearchPlan(P, turns=False), [result(NOT_RECOGNISED)] * 2)
    assert kinds(actions) == "LL" and done.reason == "not_recognised B"
    actions, done = play(SearchPlan(P, turns=False), [result(NO_TRIGGER, place=None)])
    assert kinds(actions) == "L" and not done.result.ok


def test_a_trigger_seen_without_a_pose_is_approached_head_on_once():
    # the marker 5 m ahead and 2 m to the left, its head-on view 4 m out: 3 m ahead, 3 m right
    standoff = Standoff(marker=(5.0, 2.0), position=(3.0, -3.0), distance=4.0, camera_yaw=0.0)
    far = result(NOT_RECOGNISED, standoff=standoff)
    actions, done = play(SearchPlan(P, turns=False), [far, far, result(RECOVERED)])
    assert kinds(actions) == "LLTDTL" and done.result.ok
    toward, drive, face = actions[2:5]
    assert toward.angle == pytest.approx(math.radians(-45))
    assert drive.distance == pytest.approx(math.hypot(3.0, 3.0))
    # from (3, -3) the marker is at (2, 5): its bearing, less the 45° turned right
    assert face.angle == pytest.approx(math.atan2(5.0, 2.0) + math.radians(45))
    assert drive.status.startswith("approaching the trigger")
    # once a recovery: the head-on view that fails too ends it as any other view
    actions, done = play(SearchPlan(P, turns=False), [far] * 4)
    assert kinds(actions) == "LLTDTLL" and done.reason == "not_recognised B"


def test_a_search_without_a_pose_reports_its_farthest_frame_not_its_last():
    standoff = Standoff(marker=(5.0, 2.0), position=(3.0, -3.0), distance=4.0, camera_yaw=0.0)
    refused = result(SCAN_REJECTED, place="C", standoff=standoff)
    lost = result(NO_TRIGGER, place=None)
    # the pose refused far off, the trigger lost from its head-on view
    actions, done = play(SearchPlan(P, turns=False), [refused, refused, lost])
    assert kinds(actions) == "LLTDTL"
    assert done.result is refused and done.reason == "scan_rejected C"
    # turning on: each later view finds less, the refusal stands for the search
    actions, done = play(SearchPlan(P), [refused, refused] + [lost] * 20)
    assert done.result is refused
    assert done.reason == "no usable view after a full turn: scan_rejected C"
    # of frames that get as far, the latest stands
    later = result(NOT_RECOGNISED, place="D")
    _, done = play(SearchPlan(P), [result(NOT_RECOGNISED)] * 2 + [lost, later, later] + [lost] * 20)
    assert done.result is later


def test_the_camera_faces_the_marker_from_where_the_drive_stopped():
    standoff = Standoff(marker=(4.0, 0.0), position=(0.0, -2.0), distance=4.0,
                        camera_yaw=math.radians(10))
    plan = SearchPlan(P, turns=False)
    action = plan.start()
    for _ in range(2):
        action = plan.send(result(NOT_RECOGNISED, standoff=standoff))
    assert isinstance(action, Turn) and action.angle == pytest.approx(-math.pi / 2)
    assert isinstance(plan.send(-math.pi / 2), Drive)
    face = plan.send(0.5)  # stopped short: at (0, -0.5), the marker ahead-left of it
    bearing = math.atan2(0.5, 4.0)
    assert face.angle == pytest.approx(bearing - math.radians(10) + math.pi / 2)


def test_no_approach_near_the_head_on_view_without_one_or_when_asked_for_none():
    near = Standoff(marker=(4.0, 0.0), position=(0.5, 0.5), distance=4.0, camera_yaw=0.0)
    actions, _ = play(SearchPlan(P, turns=False), [result(NOT_RECOGNISED, standoff=near)] * 2)
    assert kinds(actions) == "LL"
    far = Standoff(marker=(8.0, 0.0), position=(4.0, 0.0), distance=4.0, camera_yaw=0.0)
    never = SearchParams(attempts_per_view=2, drive_legs=0, approach_legs=0)  # the thesis
    actions, _ = play(SearchPlan(never, turns=False), [result(NOT_RECOGNISED, standoff=far)] * 2)
    assert kinds(actions) == "LL"
    # straight ahead: no turn toward it, none to face it
    actions, done = play(SearchPlan(P, turns=False),
                         [result(NOT_RECOGNISED, standoff=far)] * 2 + [result(RECOVERED)])
    assert kinds(actions) == "LLDL" and done.result.ok
    # a view without a trigger is not approached: there is no marker to go by
    actions, _ = play(SearchPlan(P, turns=False), [result(NO_TRIGGER, standoff=far)])
    assert kinds(actions) == "L"


def test_room_second_sighting():
    first = result(NEEDS_SECOND, place="F", turn=math.radians(-70))
    missing = result(NEEDS_SECOND, place="F")
    seq = [first, missing, missing, result(RECOVERED, place="F")]
    actions, done = play(SearchPlan(P), seq, turn_error=math.radians(1))
    assert kinds(actions) == "LTLLTL"
    t1, t2 = actions[1], actions[4]
    # toward the second marker by the first result's turn, then on by search steps that way
    assert t1.angle == pytest.approx(math.radians(-70))
    assert t2.angle == pytest.approx(-P.search_step)
    assert t1.status == "place F is a room: turning -70° to its second marker"
    # the rotation handed to recover_second is what odometry measured
    assert actions[2].first is first
    assert actions[2].rotation == pytest.approx(math.radians(-69))
    assert actions[5].rotation == pytest.approx(math.radians(-69) - P.search_step
                                                + math.radians(1))
    assert done.result.ok


def test_room_whose_second_marker_never_shows():
    first = result(NEEDS_SECOND, place="F", turn=math.radians(100))
    actions, done = play(SearchPlan(P), [first] + [result(NEEDS_SECOND, place="F")] * 40)
    turns = [a.angle for a in actions if isinstance(a, Turn)]
    # a full turn, less what is left under half a step (no new view)
    assert 2 * math.pi - sum(turns) <= P.search_step / 2 + 1e-9
    assert 2 * math.pi - sum(turns[:-1]) > P.search_step / 2
    assert done.reason.endswith("(the thesis's room model needs it)")


def test_room_second_sighting_rejected_by_the_scan_is_final():
    first = result(NEEDS_SECOND, place="F", turn=0.5)
    actions, done = play(SearchPlan(P), [first, result(SCAN_REJECTED, place="F")])
    assert kinds(actions) == "LTL"
    assert done.reason == "scan_rejected F (the thesis's room model needs it)"


# -- driving on when a full turn shows nothing (policy/leg.py) --------------------------------
DRIVING = SearchParams()  # config/recovery.yaml's defaults: 3 legs of 2 m at most
NOTHING = [result(NO_TRIGGER, place=None)] * 200


def laser_in(segments, at=(0.0, 0.0)):
    """scans(yaw): the simulator's URG-04LX (front 180°) at `at` among wall segments."""
    laser = Laser(noise_sigma=0.0)

    def scans(yaw):
        return Scan(laser.true_ranges(np.array(segments, float), (at[0], at[1], yaw)),
                    laser.angles, laser.range_min, laser.range_max)
    return scans


CORRIDOR = [(-50, 1.0, 50, 1.0), (-50, -1.0, 50, -1.0)]  # 2 m wide along x
DEAD_END = [(-50, 0.8, 0.8, 0.8), (-50, -0.8, 0.8, -0.8), (0.8, -0.8, 0.8, 0.8)]
CUPBOARD = [(-0.5, -0.5, 0.5, -0.5), (0.5, -0.5, 0.5, 0.5), (0.5, 0.5, -0.5, 0.5),
            (-0.5, 0.5, -0.5, -0.5)]


def legs_of(actions):
    """(heading, distance) of each Drive: the heading summed from the Turns before it."""
    yaw, legs = 0.0, []
    for a in actions:
        if isinstance(a, Turn):
            yaw += a.angle
        elif isinstance(a, Drive):
            legs.append((wrap(yaw), a.distance))
    return legs


def test_a_corridor_scan_drives_along_it():
    # the robot faces the corridor's wall: after a full turn it turns 90° and drives along it,
    # the full leg (the laser sees 5.6 m of floor)
    facing_wall = math.pi / 2
    actions, done = play(SearchPlan(DRIVING), NOTHING,
                         scans=lambda yaw: laser_in(CORRIDOR)(yaw + facing_wall))
    (h, d), *_ = legs_of(actions)
    assert abs(math.sin(h + facing_wall)) < 1e-6  # along the corridor, one way or the other
    assert d == pytest.approx(DRIVING.drive_leg_length)
    # each leg is followed by a full turn; after drive_legs legs it gives up, saying so
    assert kinds(actions).count("D") == DRIVING.drive_legs
    assert kinds(actions).startswith("LS" + "TLS" * 9)
    assert done.reason.startswith("no usable view after a full turn at each of 4 spots")


def test_the_next_leg_does_not_drive_back_where_it_came_from():
    # the scans are the same at every spot (an endless corridor): the second leg carries on
    actions, _ = play(SearchPlan(DRIVING), NOTHING, scans=laser_in(CORRIDOR))
    headings = [h for h, _ in legs_of(actions)]
    assert len(headings) == 3
    assert all(abs(wrap(h - headings[0])) < 1e-6 for h in headings)


def surroundings(scans):
    """Surroundings of a full turn in 40° steps, as the plan gathers them."""
    around = Surroundings()
    for k in range(10):
        around.add(scans(k * DRIVING.search_step), k * DRIVING.search_step)
    return around


def test_a_dead_end_turns_back():
    # driven along +x into the end of a 1.6 m wide corridor, its end wall 0.8 m ahead: the way
    # back is the only one open, though the last leg came from there
    leg = surroundings(laser_in(DEAD_END)).leg(0.0, 2.0, 0.5, came_from=math.pi)
    assert abs(wrap(leg.heading - math.pi)) < 1e-6 and leg.distance == 2.0
    # in an open corridor it carries on
    leg = surroundings(laser_in(CORRIDOR)).leg(0.0, 2.0, 0.5, came_from=math.pi)
    assert abs(wrap(leg.heading)) < 1e-6


def test_the_leg_keeps_the_robots_clearance():
    # a wall 1.2 m ahead across the corridor: the leg stops BAND short of it
    wall = CORRIDOR + [(1.2, -1.0, 1.2, 1.0)]
    leg = surroundings(laser_in(wall)).leg(0.0, 2.0, 0.5)
    assert abs(wrap(leg.heading - math.pi)) < 1e-6  # the other way is the open one
    # a leg never goes farther than the heading is clear
    assert leg.distance <= leg.clear
    ahead = laser_in(wall)(0.0)
    assert clear_ahead(ahead) == pytest.approx(1.2 - BAND, abs=0.01)
    # along the corridor's axis the walls 1 m to each side do not block: 1 m > BAND
    assert clear_ahead(laser_in(CORRIDOR)(0.0)) == pytest.approx(5.6 - BAND)
    # a narrower passage than the robot's band is blocked at once
    narrow = [(-50, 0.2, 50, 0.2), (-50, -0.2, 50, -0.2)]
    assert clear_ahead(laser_in(narrow)(0.0)) < 0.05


def test_boxed_in_it_does_not_drive_and_says_why():
    actions, done = play(SearchPlan(DRIVING), NOTHING, scans=laser_in(CUPBOARD))
    assert "D" not in kinds(actions)
    assert kinds(actions) == "LS" + "TLS" * 9
    assert done.reason == ("no usable view after a full turn, and no heading the laser shows "
                           "open for 0.5 m to drive on: no_trigger None")


def test_without_a_scan_it_does_not_drive():
    actions, done = play(SearchPlan(DRIVING), NOTHING)
    assert "D" not in kinds(actions) and "no heading the laser shows open" in done.reason


def test_a_view_found_after_a_leg_ends_the_search():
    looks = [result(NO_TRIGGER, place=None)] * 10 + [result(RECOVERED)]
    actions, done = play(SearchPlan(DRIVING), looks, scans=laser_in(CORRIDOR))
    assert done.result.ok and kinds(actions).endswith("DL")
