"""The thesis's worked example (Table 1 library, every report at 0.9: Tables 2-6) and the
V_binary / place-confidence figures of §3.4.1 and Table 11."""
import os

import pytest

from kidnap_recovery.library import Library
from kidnap_recovery.voting import Report, match_then_vote, v_binary

from conftest import REPO

# Table 1: rows objects, columns places A C B F G I.
TABLE1 = {
    "A": ["o1", "o2"], "C": ["o1", "o3"], "B": ["o2", "o3", "o4"],
    "F": ["o2", "o5"], "G": ["o3", "o4"], "I": ["o1", "o2", "o4", "o5"],
}
# Robot at position c facing A: objects 1 and 2 match, 3, 4 and 5 fail; all at 0.9.
OUTCOME = {"o1": True, "o2": True, "o3": False, "o4": False, "o5": False}


def table1_library():
    return Library.from_dict({
        "triggers": {"t": {"width": 0.3, "height": 0.6}},
        "objects": {o: {"width": 0.2, "height": 0.2} for o in ["o1", "o2", "o3", "o4", "o5"]},
        "places": {p: {"trigger": "t", "kind": "hallway", "marker": {"x": 0, "y": 0, "yaw": 0},
                       "objects": objs} for p, objs in TABLE1.items()},
    }, source="table1")


def run(threshold=None, outcome=OUTCOME, r=0.9):
    lib = table1_library()
    places = lib.branch("t")
    return match_then_vote(places, lib.voting_order(places),
                           lambda o: Report(o, outcome[o], r), threshold)


def approx(d):
    return pytest.approx(d, abs=5e-5)


def test_tables_2_to_5_step_by_step():
    res = run()
    s = res.steps
    assert [st.object for st in s] == ["o1", "o2", "o3", "o4"]
    assert s[0].votes == approx({"A": 0.8, "C": 0.8, "B": 0, "F": 0, "G": 0, "I": 0.8})
    assert s[0].weights == approx({"A": 1 / 3, "C": 1 / 3, "B": 0, "F": 0, "G": 0, "I": 1 / 3})
    assert s[1].votes == approx({"A": 1.6, "C": 0, "B": 0.8, "F": 0.8, "G": 0, "I": 1.6})
    assert s[1].weights == approx({"A": 0.3333, "C": 0, "B": 0.1667, "F": 0.1667, "G": 0,
                                   "I": 0.3333})
    assert s[2].votes == approx({"A": 1.5, "C": 0, "B": 0, "F": 0.7, "G": 0, "I": 1.5})
    assert s[2].weights == approx({"A": 0.4054, "C": 0, "B": 0, "F": 0.1892, "G": 0,
                                   "I": 0.4054})
    assert s[3].votes == approx({"A": 1.4, "C": 0, "B": 0, "F": 0.6, "G": 0, "I": 0.7})
    # Table 5 prints 0.02593 for I: a typo for 0.2593 (0.7 / 2.7).
    assert s[3].weights == approx({"A": 0.5185, "C": 0, "B": 0, "F": 0.2222, "G": 0,
                                   "I": 0.2593})
    assert res.winner == "A" and res.weight == approx(0.5185)
    assert res.stopped_early and res.tested == 4


def test_table_6_threshold_forces_object_5():
    res = run(threshold=0.6)
    assert res.tested == 5 and not res.stopped_early
    assert res.steps[4].votes == approx({"A": 1.3, "C": 0, "B": 0, "F": 0, "G": 0, "I": 0})
    assert res.winner == "A" and res.weight == approx(1.0)


def test_threshold_never_reached_is_no_winner():
    # With every report a failure no place ever leads: no recognition, not a guess.
    res = run(outcome={o: False for o in OUTCOME})
    assert res.winner is None and res.confidence == 0 and res.tested == 5


def test_tie_after_all_objects_is_no_winner():
    lib = Library.from_dict({
        "triggers": {"t": {"width": 0.3, "height": 0.6}},
        "objects": {"o": {"width": 0.2, "height": 0.2}},
        "places": {p: {"trigger": "t", "kind": "hallway", "marker": {"x": 0, "y": 0, "yaw": 0},
                       "objects": ["o"]} for p in "XY"},
    }, source="twins")
    places = lib.branch("t")
    res = match_then_vote(places, ["o"], lambda o: Report(o, True, 1.0))
    assert res.winner is None
    assert v_binary(places, ["o"], "X") == 0


def test_table10_v_binary_and_table11_confidence():
    lib = Library.load(os.path.join(REPO, "config/broun_hall/library.yaml"), check_images=False)
    places = lib.branch("trigger")
    order = lib.voting_order(places)
    assert v_binary(places, order, "A") == pytest.approx(0.5)
    assert v_binary(places, order, "B") == pytest.approx(1.0)
    assert v_binary(places, order, "C") == pytest.approx(1.0)
    # Table 11, place A: weight 0.4926 is a confidence of 98.52 %.
    truth = lib.places["A"]
    res = match_then_vote(places, order, lambda o: Report(o, o in truth.objects, 0.99))
    assert res.winner == "A"
    assert res.confidence == pytest.approx(min(1.0, res.weight / 0.5))
    assert 0.4926 / 0.5 == pytest.approx(0.9852)


@pytest.mark.parametrize("place", list("ABCDEF"))
def test_every_broun_hall_place_wins_with_true_reports(place):
    lib = Library.load(os.path.join(REPO, "config/broun_hall/library.yaml"), check_images=False)
    places = lib.branch("trigger")
    truth = lib.places[place]
    res = match_then_vote(places, lib.voting_order(places),
                          lambda o: Report(o, o in truth.objects, 0.95))
    assert res.winner == place and res.confidence > 0.9


def test_confidence_out_of_range_is_refused():
    with pytest.raises(ValueError):
        Report("o", True, 1.5)


def test_layout_reports_count_only_where_they_apply():
    """A match counts for the holders where it landed (counts_for), a miss only for those where
    it was tested, weighed by how findable it was there; without them, the thesis's update."""
    from kidnap_recovery.voting import update
    votes = {"A": 1.0, "C": 1.0, "B": 1.0}
    update(votes, {"A", "C"}, Report("o", True, 0.9))
    assert votes == approx({"A": 1.8, "C": 1.8, "B": 0.1})
    votes = {"A": 1.0, "C": 1.0, "B": 1.0}
    update(votes, {"A", "C"}, Report("o", True, 0.9, counts_for=frozenset({"A"})))
    assert votes == approx({"A": 1.8, "C": 0.1, "B": 0.1})  # C's would be elsewhere
    votes = {"A": 1.0, "C": 1.0, "B": 1.0}
    update(votes, {"A", "C"}, Report("o", False, 0.9, counts_for=frozenset({"C"}),
                                     weights={"C": 1.0}))
    assert votes == approx({"A": 1.0, "C": 0.2, "B": 0.9})  # A could not have shown it
    votes = {"A": 1.0, "C": 1.0, "B": 1.0}
    update(votes, {"A", "C"}, Report("o", False, 0.9, counts_for=frozenset({"A", "C"}),
                                     weights={"A": 0.05, "C": 0.05}))
    assert votes == approx({"A": 0.96, "C": 0.96, "B": 0.995})  # rarely found: barely moves
    votes = {"A": 1.0, "C": 1.0, "B": 1.0}
    update(votes, {"A", "C"}, Report("o", False, 0.5, counts_for=frozenset(), weights={}))
    assert votes == {"A": 1.0, "C": 1.0, "B": 1.0}  # tested nowhere: nobody moves


def test_unfloored_votes_keep_every_failure():
    """The confirmation sums the evidence (recognition.py): without the floor a place keeps the
    failure of its own object; floored, it forgets it and ties."""
    from kidnap_recovery.voting import sole_leader, update

    floored, summed = {"P": 0.0, "Q": 0.0}, {"P": 0.0, "Q": 0.0}
    for votes, floor in ((floored, 0.0), (summed, None)):
        update(votes, {"Q"}, Report("q", False, 1.0), floor=floor)  # Q's own object fails
        update(votes, {"P", "Q"}, Report("s", True, 0.85), floor=floor)  # a shared one found
    assert floored == {"P": pytest.approx(0.7), "Q": pytest.approx(0.7)}
    assert summed == {"P": pytest.approx(0.7), "Q": pytest.approx(-0.3)}
    assert sole_leader(floored) is None and sole_leader(summed) == "P"
