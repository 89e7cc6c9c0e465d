"""SearchPlan on recorded sequences: what the robot does, frame after frame."""
import math

import pytest

from kidnap_recovery.policy.params import SearchParams
from kidnap_recovery.policy.search import Finish, Look, SearchPlan, Turn
from kidnap_recovery.recovery import (NEEDS_SECOND, NO_TRIGGER, NOT_RECOGNISED, RECOVERED,
                                      SCAN_REJECTED)

from policy_helpers import result

P = SearchParams()  # 40° steps, 2 attempts per view


def play(plan, looks, turn_error=0.0):
    """Runs the plan, answering its Looks with `looks` in order and each Turn with the angle
    asked plus turn_error (odometry); returns the actions it took and the last one."""
    actions, looks = [], iter(looks)
    action = plan.start()
    while not isinstance(action, Finish):
        actions.append(action)
        action = plan.send(next(looks) if isinstance(action, Look) else
                           action.angle + turn_error)
    return actions, action


def kinds(actions):
    return "".join("L" if isinstance(a, Look) else "T" for a in actions)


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
    three = SearchParams(attempts_per_view=3)
    actions, _ = play(SearchPlan(three), [result(NOT_RECOGNISED)] * 3 + [result(RECOVERED)])
    assert kinds(actions) == "LLLTL"


def test_without_turns_it_gives_up_at_this_view():
    actions, done = play(SearchPlan(P, turns=False), [result(NOT_RECOGNISED)] * 2)
    assert kinds(actions) == "LL" and done.reason == "not_recognised B"
    actions, done = play(SearchPlan(P, turns=False), [result(NO_TRIGGER, place=None)])
    assert kinds(actions) == "L" and not done.result.ok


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
