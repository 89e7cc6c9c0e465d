"""With a layout, a winner must be told from every other place by an object found, not only by
another place's objects missed (recognition.Recognizer._told_apart)."""
from kidnap_recovery.library import Library
from kidnap_recovery.recognition import Recognizer
from kidnap_recovery.voting import Report, match_then_vote


def twins():
    """Atrium Hall's south_wall_west and its half-turn twin north_wall_east, laid out alike."""
    lib = Library.from_dict({
        "triggers": {"t": {"width": 0.3, "height": 0.6}},
        "objects": {o: {"width": 0.5, "height": 0.5} for o in ("astronaut", "coins", "moon")},
        "places": {p: {"trigger": "t", "kind": "hallway", "marker": {"x": 0, "y": 0, "yaw": 0},
                       "objects": objs} for p, objs in
                   {"SW": ["astronaut", "coins"], "NE": ["astronaut", "moon"]}.items()}},
        check_images=False)
    return lib.branch("t")


def vote_of(places, reports):
    by = {r.object: r for r in reports}
    return match_then_vote(places, [r.object for r in reports], lambda o: by[o])


def test_a_winner_told_apart_only_by_the_other_places_miss_is_refused():
    """SW's coins covered: the astronaut lands for both, coins and moon are missed (the moon is
    rarely found, its miss weighs nothing): the vote crowns NE, which nothing found singles
    out."""
    places = twins()
    both = frozenset({"SW", "NE"})
    reports = [Report("astronaut", True, 0.86, counts_for=both),
               Report("coins", False, 1.0, counts_for=frozenset({"SW"}), weights={"SW": 1.0}),
               Report("moon", False, 0.99, counts_for=frozenset({"NE"}), weights={"NE": 0.0})]
    vote = vote_of(places, reports[:2])  # stops on NE; the confirmation tests the moon
    assert vote.winner == "NE"  # the vote and the support count alone are fooled
    assert Recognizer._best_supported(places, "NE", vote, reports[2:])
    assert not Recognizer._told_apart(places, "NE", vote, reports[2:])
    # the moon found where NE has it tells NE apart
    moon = Report("moon", True, 0.85, counts_for=frozenset({"NE"}))
    assert Recognizer._told_apart(places, "NE", vote, [moon])


def test_without_a_layout_it_adds_nothing():
    places = twins()
    reports = [Report("astronaut", True, 0.86), Report("coins", False, 1.0),
               Report("moon", False, 0.99)]
    vote = vote_of(places, reports)
    assert Recognizer._told_apart(places, vote.winner, vote, [])
