"""PublicationGate: whether a recovery's result may go out as /initialpose.

A pose is published only when all hold:
- the Recoverer says `recovered` (it checks the place's confidence and the scan itself);
- its place confidence is at least min_confidence (whatever the Recoverer was built with);
- with a map expected (`require_map`), it was checked against a map: no unchecked pose goes
  out because the map had not come yet; the scan agreed at least min_scan_agreement;
- the map it was checked against is still the latest one received: a pose from a map replaced
  meanwhile is of a half-updated state, and the recovery is retried on the new map.

`refusal(...)` returns why not, or None to publish.
"""
from .params import PublishParams

MAP_CHANGED = "the map changed during the recovery"  # retry: the new map is taken first


class PublicationGate:
    def __init__(self, params: PublishParams, require_map=True):
        self.p, self.require_map = params, require_map

    def refusal(self, result, checked_map, latest_map):
        """checked_map: the id of the map the result's scan check used (None: no map);
        latest_map: the id of the latest map received (None: none yet)."""
        if not result.ok or result.pose is None:
            return result.reason
        vote = result.recognition.vote if result.recognition is not None else None
        confidence = vote.confidence if vote is not None else 0.0
        if confidence < self.p.min_confidence:
            return (f"place {result.place}: confidence {confidence:.2f} under min_confidence "
                    f"{self.p.min_confidence:.2f}")
        if checked_map != latest_map:
            return MAP_CHANGED
        if self.require_map and checked_map is None:
            return "no map to check the pose against yet (require_map)"
        if (result.scan_agreement is not None
                and result.scan_agreement < self.p.min_scan_agreement):
            return (f"place {result.place}: the scan agrees only "
                    f"{100 * result.scan_agreement:.0f} % with the map")
        return None
