"""InputHealth and PendingRequest on recorded sequences: inputs failing and returning."""
from kidnap_recovery.policy.health import (Frame, FrameWait, InputHealth, PendingRequest,
                                           Transforms, camera_feed, scan_fault)
from kidnap_recovery.policy.params import HealthParams

NAMES = {"image": "/camera/image_raw", "camera_info": "/camera/camera_info", "scan": "/scan",
         "amcl_pose": "/amcl_pose", "map": "/map", "base_frame": "base_footprint",
         "odom_frame": "odom", "map_frame": "map"}
TF = Transforms((), odometry=0.0, localizer=0.0)


def health(**params):
    return InputHealth(HealthParams(**params), NAMES)


def fine(h, now):
    """Every input arriving on time."""
    h.scan(now)
    h.camera_info(now)
    h.map_received()
    frame = Frame(stamp=now - 0.05, rx=now, width=1280, height=720)
    camera = h.camera(now, True, 0.0, frame, (1280, 720))
    return h.report(now, camera, Transforms((), now, now), localizer_running=True)


def test_all_fine():
    h = health()
    assert set(fine(h, 1.0).values()) == {None}


def test_camera_that_dies_and_comes_back():
    h = health()
    fine(h, 1.0)
    last = Frame(stamp=0.95, rx=1.0, width=1280, height=720)
    verdicts = [h.camera(t, True, 0.0, last, (1280, 720)) for t in (2.0, 3.0, 3.5)]
    assert verdicts[:2] == [None, None]
    assert verdicts[2] == "no /camera/image_raw for 2.5 s"
    assert h.camera(10.0, False, 0.0, None) == verdicts[2]  # closed feed: the verdict stands
    back = Frame(stamp=11.0, rx=11.05, width=1280, height=720)
    assert h.camera(11.1, True, 11.0, back, (1280, 720)) is None
    assert h.camera(11.2, True, 11.0, None) is None  # just opened, no frame yet: no verdict


def test_camera_problems():
    h = health()
    late = Frame(stamp=1.0, rx=3.5, width=1280, height=720)
    assert h.camera(3.6, True, 0.0, late) == "frames arrive 2.5 s late"
    small = Frame(stamp=4.0, rx=4.0, width=640, height=480)
    assert h.camera(4.0, True, 0.0, small, (1280, 720)) == "image 640x480 but camera_info 1280x720"
    jpeg = Frame(stamp=5.0, rx=5.0, width=1280, height=720,
                 problem="unsupported image encoding 'jpeg'")
    assert h.camera(5.0, True, 0.0, jpeg, (1280, 720)) == "unsupported image encoding 'jpeg'"


def test_what_blocks_a_recovery():
    h = health()
    report = h.report(1.0, "no /camera/image_raw yet", Transforms(("laser",), None, None), False)
    assert report["camera_info"] == "no /camera/camera_info yet"
    assert report["tf"] == "no base_footprint -> laser"
    assert report["odometry"] == "no TF odom -> base_footprint"
    assert report["localizer"].startswith("not running (no /amcl_pose publisher)")
    assert report["map"].startswith("waiting for /map")
    blocked = h.blocking(report)
    # the map first: without it a recovery waits whatever else is there; no localizer,
    # odometry or laser (without a map the scan checks nothing) is needed to recover
    assert [part.split(":")[0] for part in blocked.split("; ")] == ["map", "camera",
                                                                     "camera_info", "tf"]
    h.map_received()
    report = h.report(1.0, None, Transforms((), 1.0, 1.0), True)
    assert h.blocking(report) == "camera_info: no /camera/camera_info yet; laser: no /scan yet"


def test_map_less_use():
    h = health(require_map=False)
    h.camera_info(1.0)
    report = h.report(1.0, None, Transforms((), 1.0, 1.0), True)
    assert report["map"] is None and h.blocking(report) == ""


def test_stale_inputs_and_time_jumping_back():
    h = health()
    fine(h, 100.0)
    report = h.report(103.0, None, Transforms((), 100.0, 99.0), True)
    assert report["laser"] == "no /scan for 3.0 s"
    assert report["localizer"] == "TF map -> base_footprint 4.0 s old"
    h.forget()  # the clock went back 30 s
    report = h.report(70.0, None, Transforms((), 70.0, 70.0), True)
    assert report["laser"] == "no /scan yet" and report["camera_info"] == "no /camera/camera_info yet"


def test_refused_calibration():
    h = health()
    h.camera_info(1.0, "refused: K is all zeros")
    assert h.report(1.0, None, TF, True)["camera_info"] == "refused: K is all zeros"


def test_pending_request_reports_once_after_the_grace():
    r = PendingRequest(HealthParams())  # grace: input_timeout + frame_timeout = 5 s
    assert r.ask("start-up: no pose known yet")
    assert not r.ask("kidnapped?")  # one pending request; its reason is the latest
    assert r.reason == "kidnapped?"
    said = [r.blocked(t, callers=0) for t in (0.0, 2.0, 4.9, 5.1, 6.0)]
    assert said == [False, False, False, True, False]
    r.caller()  # a ~recover caller is told at once
    assert r.blocked(6.5, callers=1)
    r.start()
    assert not r.pending and r.blocked_since is None
    r.resume_later()  # a recovery stopped by a missing input keeps the request
    assert r.pending and not r.blocked(7.0, callers=1)


def test_camera_feed_taken_only_while_needed():
    # a check or a recovery waiting for frames, or a first frame not yet judged: leave it open
    assert camera_feed(True, needed=True, info_problem=None, verdict=None, fresh=True) is None
    assert camera_feed(True, needed=False, info_problem=None, verdict=None, fresh=False) is None
    # the camera in fault: its frames show when it is back
    assert camera_feed(True, False, None, "frames arrive 2.5 s late", True) is None
    assert camera_feed(True, False, None, None, True) == "close"
    # camera_info stale or refused: the driver may be gone, open the feed to find out
    assert camera_feed(False, False, "no /camera/camera_info for 3.0 s", None, False) == "open"
    assert camera_feed(False, False, None, None, False) is None


def test_frame_wait_takes_a_fresh_timely_frame():
    wait = FrameWait(HealthParams(), since=10.0)
    assert wait.offer(10.0) is None  # nothing yet
    assert wait.offer(10.05, stamp=9.9, rx=9.95) is None  # taken before the look began
    assert wait.offer(10.2, stamp=10.1, rx=10.15) == "use"


def test_frame_wait_on_a_camera_that_lags_or_dies():
    lagging = FrameWait(HealthParams(), since=10.0)
    said = [lagging.offer(t, stamp=t - 2.5 + 0.1, rx=t) for t in (12.7, 13.0, 13.2)]
    assert said[:2] == [None, None]
    assert said[2] == "camera: frames arrive 2.4 s late (over ~max_image_lag 1.0 s)"
    dead = FrameWait(HealthParams(), since=10.0)
    assert dead.offer(12.9) is None
    assert dead.offer(13.1) == "camera: no fresh image for 3.0 s"
    # a frame that arrived "after now" is of a timeline the clock jumped back from
    assert FrameWait(HealthParams(), since=10.0).offer(10.5, stamp=40.0, rx=40.1) is None


def test_scan_taken_with_the_frame():
    p = HealthParams()
    assert scan_fault(p, 10.0, 10.4) is None
    assert scan_fault(p, 10.0, 8.7) == "laser: no scan within 1.0 s of the frame"
    assert scan_fault(p, 10.0, None) == "laser: no scan within 1.0 s of the frame"
