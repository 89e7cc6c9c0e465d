"""Fuzzy match-then-vote over a trigger's branch of the library (thesis §3.2, §3.4.1).

Objects are tested one at a time in voting order; after each report every place's vote moves:

    matched with confidence R:  places holding the object +(2R - 1), the others -R
    failed  with confidence R:  places holding the object +(1 - 2R), the others R - 1

Votes never go below zero; weights are votes over their sum.

With the objects' layout (not in the thesis; docs/thesis_deviations.md) a report may say more:
a match counts only for the holders where it landed as predicted (`counts_for`; the other
holders take it as a non-holder would), a failure only for the holders where the object could
be tested (the others do not move), weighed by how findable it was there (`weights`: 1 is the
thesis's failure, 0 moves nothing; a place not holding it takes the largest of them). Without
them (None) every report is the thesis's. The vote stops as soon as one place
leads alone (and, with the optional threshold, has a weight at or above it). The place
confidence is min(1, V_P / V_binary(P)), V_binary(P) being the winning weight of the same
procedure run with every report at confidence 1 for place P.
"""
from dataclasses import dataclass, field
from typing import Callable, Dict, List, Optional, Sequence

# Votes within this of each other are a tie: float sums such as 0.8 + 0.8 - 0.1 must not make
# a leader out of rounding.
TIE_EPS = 1e-9


@dataclass
class Report:
    """One object's match result."""

    object: str
    matched: bool
    confidence: float  # R in [0, 1]
    details: dict = field(default_factory=dict)
    counts_for: Optional[frozenset] = None  # matched: where it landed; failed: where tested
    weights: Optional[Dict[str, float]] = None  # failed: place -> how findable it was there

    def __post_init__(self):
        if not 0.0 <= self.confidence <= 1.0:
            raise ValueError(f"report for {self.object}: confidence {self.confidence} not in [0, 1]")


@dataclass
class Step:
    object: str
    matched: bool
    confidence: float
    votes: Dict[str, float]
    weights: Dict[str, float]


@dataclass
class VoteResult:
    winner: Optional[str]
    weight: float  # the winner's weight (0 without a winner)
    confidence: float  # min(1, weight / V_binary(winner)); 0 without a winner
    stopped_early: bool  # the winner was found before every object was tested
    tested: int
    steps: List[Step]
    reports: List[Report]

    def to_dict(self):
        return {
            "winner": self.winner, "weight": self.weight, "confidence": self.confidence,
            "stopped_early": self.stopped_early, "tested": self.tested,
            "steps": [{"object": s.object, "matched": s.matched, "confidence": s.confidence,
                       "votes": s.votes, "weights": s.weights} for s in self.steps],
        }


def update(votes, holders, report, floor=0.0):
    """Apply one report to `votes` (dict place -> vote) in place; `holders` hold the object.
    Votes never go below `floor` (the thesis's 0; None: no floor, as the confirmation sums the
    evidence, recognition.py)."""
    r, counts = report.confidence, report.counts_for
    weights = report.weights or {}
    for place in votes:
        held = place in holders and (counts is None or place in counts)
        if report.matched:
            delta = (2 * r - 1) if held else -r
        elif place in holders and not held:
            delta = 0.0  # not testable from here for this place: no evidence either way
        elif held:
            delta = weights.get(place, 1.0) * (1 - 2 * r)
        else:  # a place without the object; an object tested nowhere moves nobody
            w = 0.0 if counts is not None and not counts else max(weights.values(), default=1.0)
            delta = w * (r - 1)
        votes[place] = votes[place] + delta if floor is None else max(floor, votes[place] + delta)


def weights_of(votes):
    total = sum(votes.values())
    return {p: (v / total if total > 0 else 0.0) for p, v in votes.items()}


def sole_leader(votes):
    """The place leading alone, or None on a tie or when every vote is zero."""
    best = max(votes.values(), default=0.0)
    if best <= 0:
        return None
    leaders = [p for p, v in votes.items() if v >= best - TIE_EPS]
    return leaders[0] if len(leaders) == 1 else None


def _vote(places, order, test, threshold):
    holders = {o: {p.id for p in places if o in p.objects} for o in order}
    votes = {p.id: 0.0 for p in places}
    steps, reports = [], []
    for i, obj in enumerate(order):
        report = test(obj)
        reports.append(report)
        update(votes, holders[obj], report)
        weights = weights_of(votes)
        steps.append(Step(obj, report.matched, report.confidence, dict(votes), weights))
        leader = sole_leader(votes)
        if leader is not None and (threshold is None or weights[leader] >= threshold - TIE_EPS):
            return leader, weights[leader], i + 1 < len(order), steps, reports
    return None, 0.0, False, steps, reports


def v_binary(places, order, place_id, threshold=None, ideal=None):
    """Winning weight when every report is certain and true for `place_id` (§3.4.1).
    ideal(place_id) -> test(object_id): the certain, true report as this view would give it
    (with a layout: where it counts, how findable it is); default the thesis's."""
    truth = next(p for p in places if p.id == place_id)
    test = (ideal(place_id) if ideal is not None
            else (lambda o: Report(o, o in truth.objects, 1.0)))
    winner, weight, *_ = _vote(places, order, test, threshold)
    # Where the library cannot single the place out even with perfect reports, the place can
    # never be recognised with confidence: report V_binary as 0 so its confidence is 0.
    return weight if winner == place_id else 0.0


def match_then_vote(places: Sequence, order: Sequence[str], test: Callable[[str], Report],
                    threshold: Optional[float] = None, ideal=None) -> VoteResult:
    """Run the vote. `test(object_id)` is called lazily, one object at a time, in `order`;
    ideal: as v_binary's."""
    if not places:
        return VoteResult(None, 0.0, 0.0, False, 0, [], [])
    winner, weight, early, steps, reports = _vote(places, order, test, threshold)
    confidence = 0.0
    if winner is not None:
        vb = v_binary(places, order, winner, threshold, ideal)
        confidence = min(1.0, weight / vb) if vb > 0 else 0.0
    return VoteResult(winner, weight, confidence, early, len(reports), steps, reports)
