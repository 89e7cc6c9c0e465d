# The recovery node's parameters (scripts/recovery_node; see README "The recovery node").
map_frame: map
odom_frame: odom
base_frame: base_footprint
pose_model: pnp            # pnp (default: see bench/pose_accuracy.py) | thesis (rooms: turns to
                           # the second marker for a second sighting, §3.4.2)
min_confidence: 0.9        # place confidence under which no pose is published
min_scan_agreement: 0.6    # fraction of beams on mapped obstacles under which a pose is rejected
# map_sigma: 0.05          # m, the σ of where the map's walls are, when known (unset: one
                           # map cell, as for a SLAM map; 0 for a map drawn from exact plans)
search_step_deg: 40.0      # active search: turn by this much when no trigger is in sight (§3.2)
search_speed: 0.8          # rad/s while turning
settle_time: 0.4           # s to wait after a turn before taking a frame
frame_timeout: 3.0         # s without a fresh camera frame before reporting the camera lost
attempts_per_view: 3       # frames tried per view when a trigger is seen but not recognised
retry_wait: 1.0            # s to stand still before each retry: a person in front of an object
                           # walks on (a frame taken at once shows them again)
approach_legs: 1           # a trigger seen but no pose published after attempts_per_view frames:
                           # drive to its head-on view that shows its places' objects (this
                           # many times a recovery; 0: never, as the thesis) ...
approach_tolerance: 1.0    # ... unless the robot stands within this many m of that view
drive_legs: 3              # after a full turn with no usable view: legs driven toward open space
                           # (by the laser alone), each followed by a full turn; 0: give up
drive_leg_length: 2.0      # m per leg at most (less where the laser shows something closer)
drive_min_leg: 0.5         # m: a heading open for less is no way to drive
drive_speed: 0.25          # m/s while driving a leg
kidnap_covariance: 1.0     # m², xx + yy of amcl_pose above which the robot looks kidnapped
kidnap_scan_agreement: 0.35  # scan/map agreement at the localizer's pose below which ...
kidnap_scans: 5            # ... for this many scans in a row, the robot looks kidnapped
quiet_after_recovery: 5.0  # s after publishing a pose during which kidnap signs are ignored
require_map: true         # wait for the map before recovering: no pose goes out unchecked
                           # (false: map-less use, poses unchecked by the scan)
recover_on_start: true     # recover at start-up: a robot that wakes up does not know its pose
recover_timeout: 180.0     # s the ~recover service waits for the outcome (a search that finds
                           # nothing, 4 full turns and 3 legs, takes about two minutes)
publish_tf: false          # map -> odom from the recovery itself; off: amcl owns it (REP 105)
verify_period: 2.0         # s between checks of the camera against the localizer (0: off)
verify_distance: 1.0       # m: a trigger's pose this far from the localizer's is a kidnap
verify_angle_deg: 15.0     # degrees, likewise
verify_view_change: 6.0    # mean gray change (of 255) of the view under which, the localizer's
                           # pose and the scan unchanged too, the last agreeing check stands
verify_idle_period: 10.0   # s: while the localizer's pose and the scan stay unchanged, the
                           # camera is looked at only this often (idle CPU: no frames taken)
health_period: 1.0         # s between checks of the inputs, reported on ~status (0: off)
input_timeout: 2.0         # s without an image_raw / scan (or TF this old) before it is reported
max_image_lag: 1.0         # s: a frame that arrives later than this after its stamp is not used
max_scan_offset: 1.0       # s: the scan checking a pose must be stamped this close to its frame
# After each /initialpose: request_nomotion_update once per scan until the localizer's amcl_pose
# stops moving (amcl refines nothing while the robot stands still), then report its pose next
# to the recovered one in ~result "refinement" (src/kidnap_recovery/policy/convergence.py).
converge_timeout: 5.0      # s after publishing to give up (0: no refinement)
converge_idle_timeout: 2.0  # s without a scan, or at first without an amcl_pose: give up
converge_window: 5         # settled: the last this many amcl_pose ...
converge_settle_distance: 0.02  # ... within this many m ...
converge_settle_angle_deg: 0.5  # ... and degrees of each other ...
converge_max_covariance: 0.05   # ... the last with xx + yy (m²) under this
converge_agree_distance: 0.3    # m: the localizer this close to the recovered pose agrees
converge_agree_angle_deg: 5.0   # degrees, likewise
