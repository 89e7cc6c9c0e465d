"""Recovery results as the policies see them (status, place, pose, confidence), without a
frame: the policies read nothing else."""
from types import SimpleNamespace

from kidnap_recovery.recovery import RECOVERED, RecoveryResult


def result(status, place="B", pose=None, confidence=1.0, agreement=1.0, turn=None,
           standoff=None, stray_alike=None, pictures=1):
    vote = SimpleNamespace(confidence=confidence, winner=place)
    recognition = SimpleNamespace(place=SimpleNamespace(id=place) if place else None, vote=vote,
                                  standoff=standoff, pictures_found=lambda p: pictures)
    if status == RECOVERED and pose is None:
        pose = (0.0, 0.0, 0.0)
    estimate = SimpleNamespace(x=pose[0], y=pose[1], yaw=pose[2]) if pose else None
    return RecoveryResult(status, f"{status} {place}", recognition, estimate, agreement,
                          turn=turn, stray_alike=stray_alike)
