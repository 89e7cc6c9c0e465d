"""PublicationGate: which results may go out as /initialpose."""
from kidnap_recovery.policy.params import PublishParams
from kidnap_recovery.policy.publish import PublicationGate
from kidnap_recovery.recovery import NOT_RECOGNISED, RECOVERED

from policy_helpers import result

GATE = PublicationGate(PublishParams())


def test_a_checked_recovery_is_published():
    assert GATE.refusal(result(RECOVERED), "map 1", "map 1") is None


def test_refusals():
    assert GATE.refusal(result(NOT_RECOGNISED), "m", "m") == "not_recognised B"
    assert "under min_confidence 0.90" in GATE.refusal(result(RECOVERED, confidence=0.85),
                                                       "m", "m")
    assert "agrees only 40 %" in GATE.refusal(result(RECOVERED, agreement=0.4), "m", "m")


def test_a_pose_from_a_map_replaced_meanwhile_is_refused():
    assert GATE.refusal(result(RECOVERED), "map 1", "map 2") == \
        "the map changed during the recovery"


def test_no_unchecked_pose_while_a_map_is_expected():
    unchecked = result(RECOVERED, agreement=None)
    assert "require_map" in GATE.refusal(unchecked, None, None)
    assert PublicationGate(PublishParams(), require_map=False).refusal(unchecked, None,
                                                                      None) is None
