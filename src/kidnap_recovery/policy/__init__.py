"""The recovery's decisions, as plain state machines (no rospy): the recovery node and the
evaluation feed them values (times in seconds, poses, covariances, scan summaries, recognition
results) and do what they answer.

params.py   one dataclass per policy, loaded from config/recovery.yaml (node and evaluation)
kidnap.py   KidnapWatch: when the robot looks kidnapped (covariance, scan, camera check, clock)
health.py   InputHealth, PendingRequest: which inputs are fine, what a recovery waits for
search.py   SearchPlan: look, retry, turn, drive on; the room's second sighting; when to give up
leg.py      Surroundings: where to drive after a full turn showed nothing, by the laser alone
publish.py  PublicationGate: whether a result may go out as /initialpose
convergence.py  ConvergencePolicy: amcl refined without moving after a publication (nomotion)
"""
