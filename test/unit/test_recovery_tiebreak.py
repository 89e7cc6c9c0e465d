"""Places the camera cannot tell apart, told apart by the scan (Recoverer._scan_tiebreak): named
only when one place's pose fits the map, the others' clearly do not, and the scan fits in front
of no other wall spot; refused when two fit (a symmetric building) or none does (a stray
trigger), and when a stray trigger on a twin of the place's wall sees what the place sees."""
import math
from types import SimpleNamespace

import numpy as np
import pytest

from kidnap_recovery import recovery
from kidnap_recovery.geometry import PoseEstimate, covariance_6x6
from kidnap_recovery.gridmap import FREE, OCCUPIED, UNKNOWN, GridMap
from kidnap_recovery.recognition import Recognition
from kidnap_recovery.pose2d import wrap
from kidnap_recovery.recovery import NOT_RECOGNISED, RECOVERED, SCAN_REJECTED, Recoverer, Scan
from kidnap_recovery.sim.world import World
from kidnap_recovery.voting import Report, VoteResult

from sim_helpers import write_world

# the robot 3 m in front of the trigger it sees, facing it (what PnP says, in the marker's frame)
IN_FRONT = (3.0, 0.0, -math.pi)
MARKER_COV = np.diag([0.05, 0.05, math.radians(1.0)]) ** 2
# a room wide at its west end, a 3 m wide hallway at its east end: nothing alike at either end
WIDE_AND_NARROW = [[-6, -3], [0, -3], [0, -1.5], [6, -1.5], [6, 1.5], [0, 1.5], [0, 3], [-6, 3],
                   [-6, -3]]
# a 12 x 6 m hall, the same under a half turn
HALL = [[-6, -3], [6, -3], [6, 3], [-6, 3], [-6, -3]]
# two 3 m wide hallways on a wide middle, the same under a half turn
DUMBBELL = [[-9, -1.5], [-3, -1.5], [-3, -3], [3, -3], [3, -1.5], [9, -1.5], [9, 1.5], [3, 1.5],
            [3, 3], [-3, 3], [-3, 1.5], [-9, 1.5], [-9, -1.5]]


def marker(x, y, yaw):
    return SimpleNamespace(x=x, y=y, yaw=yaw, z=None)


def seen_from(m):
    """The robot pose IN_FRONT of marker `m` (x, y, yaw)."""
    c, s = math.cos(m[2]), math.sin(m[2])
    return (m[0] + c * IN_FRONT[0] - s * IN_FRONT[1], m[1] + s * IN_FRONT[0] + c * IN_FRONT[1],
            recovery.wrap(m[2] + IN_FRONT[2]))


class TiedRecognizer:
    """The camera's answer: a trigger, no place, and `tied` places it cannot tell apart."""

    def __init__(self, tied):
        self.tied = tied

    def recognize(self, image, scan=None):
        vote = VoteResult(self.tied[0], 1.0, 1.0, False, 2, [], [])
        return Recognition(SimpleNamespace(id="t"), vote, None)

    def tied_places(self, rec):
        return list(self.tied)


class NamingRecognizer(TiedRecognizer):
    """The camera's answer: the first of `tied` named, confirmed."""

    def recognize(self, image, scan=None):
        rec = super().recognize(image)
        return Recognition(rec.trigger, rec.vote, self.places[self.tied[0]])

    def tied_places(self, rec):
        return [] if rec.place is not None else [p for p in self.tied if p not in rec.refuted]


@pytest.fixture
def building(tmp_path, monkeypatch):
    """(walls, {place: marker pose}) -> (Recoverer, the scan taken at a pose)."""
    def make(walls, markers, recognizer=TiedRecognizer, objects=()):
        world = World.load(write_world(tmp_path, [walls]))
        places = {pid: SimpleNamespace(id=pid, kind="corridor", marker=marker(*m),
                                       objects=objects, trigger="t")
                  for pid, m in markers.items()}
        library = SimpleNamespace(places=places, triggers={"t": None}, room_marker=None)

        def estimate_pose(place, detection, pattern, camera, mount, **kw):
            x, y, yaw = seen_from((place.marker.x, place.marker.y, place.marker.yaw))
            return PoseEstimate(x, y, yaw, covariance_6x6(MARKER_COV), 3.0, 0.0, "pnp", {})
        monkeypatch.setattr(recovery, "estimate_pose", estimate_pose)
        camera = recognizer(list(markers))
        camera.places = places
        rec = Recoverer(library, world.camera, world.camera_mount, world.to_gridmap(),
                        recognizer=camera)
        laser = world.laser

        def scan_at(pose):
            return Scan(laser.scan(world.segments, pose, np.random.default_rng(1)), laser.angles,
                        laser.range_min, laser.range_max, (laser.x, laser.y, laser.yaw))
        return rec, scan_at
    return make


def test_a_tie_whose_one_pose_fits_the_map_is_named(building):
    markers = {"Q": (-6.0, 0.0, 0.0), "P": (6.0, 0.0, math.pi)}
    rec, scan_at = building(WIDE_AND_NARROW, markers)
    result = rec.recover(None, scan_at(seen_from(markers["P"])))
    assert result.status == RECOVERED and result.place == "P", result.reason
    assert result.reason == "place P: told apart by the scan from Q"
    assert result.recognition.place.id == "P" and result.pose.model == "pnp+scan"
    checks = result.tiebreak["checks"]
    assert checks["P"]["rejected"] is None and checks["Q"]["rejected"] is not None
    assert checks["Q"]["agreement"] < checks["P"]["agreement"] - recovery.TIEBREAK_MARGIN
    assert result.to_dict()["scan_tiebreak"]["place"] == "P"
    # from Q's end the laser sees the middle of a square room, alike turned a quarter: refused
    from_q = rec.recover(None, scan_at(seen_from(markers["Q"])))
    assert from_q.place is None and "in front of a wall with no marker" in from_q.reason


def test_one_place_left_by_the_camera_is_named_only_where_the_scan_confirms_it(building):
    """A place whose object was found and whose other object is covered: the camera cannot tell
    it from a stray trigger hung with that object; the scan at the place confirms it, the scan
    in front of a wall with no marker refutes it."""
    markers = {"P": (6.0, 0.0, math.pi)}
    rec, scan_at = building(WIDE_AND_NARROW, markers)
    result = rec.recover(None, scan_at(seen_from(markers["P"])))
    assert result.status == RECOVERED and result.place == "P", result.reason
    assert result.reason == "place P: told by the scan from a stray trigger with its object"
    stray = rec.recover(None, scan_at(seen_from((-2.0, 3.0, -math.pi / 2))))
    assert stray.status == NOT_RECOGNISED and stray.place is None
    assert "the scan fits none of P" in stray.reason


def test_a_named_place_the_scan_refutes_is_not_named(building):
    """The camera named P (a stray trigger with P's object beside it, on a wall with no
    marker): the scan check refutes P's pose, and P is ruled out as another copy of the
    trigger in view would rule it out, not named and then refused."""
    markers = {"P": (6.0, 0.0, math.pi)}
    rec, scan_at = building(WIDE_AND_NARROW, markers, NamingRecognizer)
    assert rec.recover(None, scan_at(seen_from(markers["P"]))).place == "P"
    stray = rec.recover(None, scan_at(seen_from((-2.0, 3.0, -math.pi / 2))))
    assert stray.status == recovery.SCAN_REJECTED and stray.place is None
    assert stray.candidate == "P" and stray.pose is not None  # kept for the log
    assert stray.reason == "place P: " + stray.recognition.refuted["P"]
    assert stray.to_dict()["refuted"] == {"P": stray.recognition.refuted["P"]}


def test_a_tie_whose_poses_both_fit_is_refused(building):
    markers = {"P": (6.0, 0.0, math.pi), "Q": (-6.0, 0.0, 0.0)}
    rec, scan_at = building(HALL, markers)
    result = rec.recover(None, scan_at(seen_from(markers["P"])))
    assert result.status == NOT_RECOGNISED and result.place is None
    assert "the scan fits P, Q alike" in result.reason
    assert result.tiebreak["place"] is None and result.pose is None


def test_a_stray_trigger_whose_candidates_all_fail_is_refused(building):
    markers = {"P": (6.0, 0.0, math.pi), "Q": (-6.0, 0.0, 0.0)}
    rec, scan_at = building(WIDE_AND_NARROW, markers)
    # a trigger on the west room's north wall, which no place has
    result = rec.recover(None, scan_at(seen_from((-2.0, 3.0, -math.pi / 2))))
    assert result.status == NOT_RECOGNISED and result.place is None
    assert "the scan fits none of P, Q" in result.reason


def test_a_stray_trigger_on_a_twin_of_the_place_wall_is_refused(building):
    """The west hallway's end wall is the east one's twin: the scan there fits P's pose as well
    as it would at P, and Q's not at all. Only the other wall spots tell it might be a trigger
    nobody hung at P."""
    markers = {"P": (9.0, 0.0, math.pi), "Q": (0.0, 3.0, -math.pi / 2)}
    rec, scan_at = building(DUMBBELL, markers)
    stray = rec.recover(None, scan_at(seen_from((-9.0, 0.0, 0.0))))
    assert stray.status == NOT_RECOGNISED and stray.place is None
    assert stray.tiebreak["checks"]["P"]["rejected"] is None  # P's pose alone would pass
    assert "in front of a wall with no marker" in stray.reason
    assert stray.stray_alike["place"] == "P"  # no later frame from here names P on as little
    assert math.hypot(stray.tiebreak["elsewhere"]["x"] + 6.0, stray.tiebreak["elsewhere"]["y"]) < 0.3
    # at P itself the laser cannot tell either: the same scan, refused alike
    assert rec.recover(None, scan_at(seen_from(markers["P"]))).place is None


def turned_scans(scan_at, pose, odometry_error):
    """The scans of a full turn in place at `pose` by 40° steps, each with the rotation odometry
    measured, `odometry_error` off a radian (Recoverer.recover's around)."""
    steps = np.radians(40.0) * np.arange(1, 9)
    return [(wrap(t * (1 + odometry_error)), scan_at((pose[0], pose[1], pose[2] + t)))
            for t in steps]


def test_a_full_turn_of_scans_tells_a_place_from_its_twin_wall_that_the_front_cannot(building):
    """The west hallway's end is the east one's twin to a laser facing it (on its front half
    only), but the hallway is 3.3 m long, not 6: turned around, the laser sees the hallway go on
    at P and the middle open just behind the robot at the stray. With a turn's scans (odometry
    2 % off) P is named at P; the stray is still refused."""
    walls = [[-6.3, -1.5], [-3, -1.5], [-3, -3], [3, -3], [3, -1.5], [9, -1.5], [9, 1.5],
             [3, 1.5], [3, 3], [-3, 3], [-3, 1.5], [-6.3, 1.5], [-6.3, -1.5]]
    markers = {"P": (9.0, 0.0, math.pi), "Q": (0.0, 3.0, -math.pi / 2)}
    rec, scan_at = building(walls, markers)
    at_p, at_stray = seen_from(markers["P"]), seen_from((-6.3, 0.0, 0.0))
    front = rec.recover(None, scan_at(at_p))
    assert front.place is None and "in front of a wall with no marker" in front.reason
    named = rec.recover(None, scan_at(at_p), turned_scans(scan_at, at_p, 0.02))
    assert named.status == RECOVERED and named.place == "P", named.reason
    assert math.hypot(named.pose.x - at_p[0], named.pose.y - at_p[1]) < 0.1
    stray = rec.recover(None, scan_at(at_stray), turned_scans(scan_at, at_stray, 0.02))
    assert stray.place is None and stray.stray_alike["place"] == "P", stray.reason
    assert "a full turn's scans fit P, and as well" in stray.reason


def test_a_place_the_camera_left_out_of_the_tie_is_tried_where_its_marker_hangs(building):
    """The camera tied P and Q; the robot faces R, P's twin, whose objects it missed. The wall
    spots alone can miss R's (their facing is a mapping run's, a few degrees off: none at all
    here); R's marker, where the library hangs the same trigger, is tried whatever they say."""
    markers = {"P": (9.0, 0.0, math.pi), "Q": (0.0, 3.0, -math.pi / 2), "R": (-9.0, 0.0, 0.0)}
    rec, scan_at = building(DUMBBELL, markers, lambda places: TiedRecognizer(["P", "Q"]))
    rec.scan_matcher.wall_spots = rec.scan_matcher.wall_spots[:0]
    result = rec.recover(None, scan_at(seen_from(markers["R"])))
    assert result.status == NOT_RECOGNISED and result.place is None
    assert result.tiebreak["checks"]["P"]["rejected"] is None  # P's pose alone would pass
    assert result.tiebreak["elsewhere"]["place"] == "R"
    assert result.reason.endswith("in front of R's marker")


def test_the_wall_spots_are_found_with_the_map_not_on_a_failure(building, monkeypatch):
    """The spots where a marker could hang are found once, when the ScanMatcher is built: the
    twin-wall refusal above then looks none up again."""
    markers = {"P": (9.0, 0.0, math.pi), "Q": (0.0, 3.0, -math.pi / 2)}
    rec, scan_at = building(DUMBBELL, markers)
    spots = rec.scan_matcher.wall_spots
    grid = rec.scan_matcher.field.map
    rows, cols = grid.world_to_cell(spots[:, 0], spots[:, 1])
    assert len(spots) > 100 and grid.occupied[rows, cols].all()
    ahead = grid.world_to_cell(spots[:, 0] + 0.2 * np.cos(spots[:, 2]),
                               spots[:, 1] + 0.2 * np.sin(spots[:, 2]))
    assert grid.free[ahead].mean() > 0.9  # facing the floor
    monkeypatch.setattr(recovery.ScanMatcher, "_wall_spots", None)  # no second look-up
    stray = rec.recover(None, scan_at(seen_from((-9.0, 0.0, 0.0))))
    assert "in front of a wall with no marker" in stray.reason


def test_a_place_of_one_picture_is_not_named_where_a_bare_wall_fits_the_scan_far_better(
        building):
    """The camera named P, a place of one picture: at P it is published; in front of the
    hallway's bare west end (a stray trigger with a copy of P's picture) P's pose still has
    most beams on the map, but the end's own pose has every one: the scan tells them apart."""
    hallway = [[-9, -1.5], [9, -1.5], [9, 1.5], [8, 1.5], [8, 4], [5.5, 4], [5.5, 1.5],
               [-9, 1.5], [-9, -1.5]]  # a room opens off it near its east end, where P is
    markers = {"P": (9.0, 0.0, math.pi)}
    rec, scan_at = building(hallway, markers, NamingRecognizer, objects=("poster",))
    result = rec.recover(None, scan_at(seen_from(markers["P"])))
    assert result.status == RECOVERED and result.reason == "place P", result.reason
    stray = rec.recover(None, scan_at(seen_from((-9.0, 0.0, 0.0))))
    assert stray.status == SCAN_REJECTED and stray.place is None, stray.reason
    assert "its one picture" in stray.reason and "in front of a wall with no marker" in stray.reason
    assert 0.6 <= stray.scan_agreement < 0.8  # the scan check alone passes P's pose


def test_a_place_named_on_one_of_its_pictures_is_held_to_the_one_picture_rule(building):
    """P holds two pictures, and the camera found one: the other hangs above the trigger and
    went untested, or was missed. To the camera that is a stray trigger beside a copy of the
    one found, as for a place of one picture (AWS RoboMaker's house, P24 with a second picture
    above its trigger: a stray beside a copy of the first was named P24)."""
    hallway = [[-9, -1.5], [9, -1.5], [9, 1.5], [8, 1.5], [8, 4], [5.5, 4], [5.5, 1.5],
               [-9, 1.5], [-9, -1.5]]
    markers = {"P": (9.0, 0.0, math.pi)}

    def found(*objects):
        class Camera(NamingRecognizer):
            def recognize(self, image, scan=None):
                rec = super().recognize(image)
                reports = [Report(o, o in objects, 0.9) for o in ("poster", "clock")]
                vote = VoteResult("P", 1.0, 1.0, False, 2, [], reports)
                return Recognition(rec.trigger, vote, rec.place)
        return Camera

    rec, scan_at = building(hallway, markers, found("poster"), objects=("poster", "clock"))
    camera = rec.recognizer.recognize(None)
    assert camera.pictures_found(camera.place) == 1
    stray = rec.recover(None, scan_at(seen_from((-9.0, 0.0, 0.0))))
    assert stray.status == SCAN_REJECTED and stray.place is None, stray.reason
    assert "in front of a wall with no marker" in stray.reason
    assert stray.stray_alike == {"place": "P", "pictures_found": 1}
    assert stray.to_dict()["stray_alike"] == stray.stray_alike
    assert rec.recover(None, scan_at(seen_from(markers["P"]))).status == RECOVERED
    # both found: the camera tells it from a stray beside one copy, and the scan is not asked
    rec, scan_at = building(hallway, markers, found("poster", "clock"),
                            objects=("poster", "clock"))
    both = rec.recover(None, scan_at(seen_from((-9.0, 0.0, 0.0))))
    assert both.status == RECOVERED and both.stray_alike is None, both.reason


def test_a_place_of_one_picture_is_named_where_a_bare_wall_fits_only_as_well(building):
    """Better, not as well: in a hall the same under a half turn, the bare west end fits the
    scan taken at P as well as P's pose does, and P is still named (a rule asking that no bare
    wall fit as well refused a tenth of the right places in a house's rooms)."""
    markers = {"P": (6.0, 0.0, math.pi)}
    rec, scan_at = building(HALL, markers, NamingRecognizer, objects=("poster",))
    scan = scan_at(seen_from(markers["P"]))
    twin = rec.scan_matcher.agreement(seen_from((-6.0, 0.0, 0.0)), scan)
    assert twin >= rec.scan_matcher.agreement(seen_from(markers["P"]), scan) - 0.05
    result = rec.recover(None, scan)
    assert result.status == RECOVERED and result.reason == "place P", result.reason


def test_a_wall_one_cell_thick_with_unknown_behind_has_spots_facing_the_floor():
    """A SLAM map's wall is often one cell thick with the unknown behind it: the spots along it
    face the floor (its blurred obstacle has no gradient there: no spots at all, before)."""
    data = np.full((60, 80), UNKNOWN, np.int8)
    data[10:50, 10:40] = FREE  # a room whose east wall is x = 40 cells, one cell thick
    data[10:50, 40] = OCCUPIED
    spots = recovery.ScanMatcher._wall_spots(GridMap(data, 0.05, (0.0, 0.0, 0.0), "thin"))
    east = spots[(np.abs(spots[:, 0] - 40.5 * 0.05) < 1e-9) & (np.abs(spots[:, 1] - 1.5) < 0.75)]
    assert len(east) >= 14  # along the wall but for its ends, one every WALL_STEP
    assert np.all(np.abs(np.cos(east[:, 2]) + 1) < 0.05)  # facing west, into the room


def test_no_tie_without_a_scan_or_a_map(building):
    rec, scan_at = building(WIDE_AND_NARROW, {"Q": (-6.0, 0.0, 0.0), "P": (6.0, 0.0, math.pi)})
    result = rec.recover(None, None)
    assert result.status == NOT_RECOGNISED and result.tiebreak is None


# -- the tie (Recognizer.tied_places) -------------------------------------------------------------
def recognition_of(lib, found, skip=()):
    """Every object of Broun Hall's branch tested: `found` matched, the rest surely missed."""
    from kidnap_recovery.voting import Report
    order = lib.voting_order(lib.branch("trigger"))
    reports = [Report(o, o in found, 0.95) for o in order if o not in skip]
    return Recognition(SimpleNamespace(id="trigger"),
                       VoteResult("A", 0.0, 0.0, False, len(reports), [], reports), None)


def tied(lib, rec):
    from kidnap_recovery.recognition import Recognizer
    recognizer = Recognizer.__new__(Recognizer)  # the tie needs only the library
    recognizer.library = lib
    return recognizer.tied_places(rec)


def test_one_found_object_and_one_sure_miss_each_is_a_tie(lib):
    # A (fiducial_1, fire_alarm) and C (fiducial_1, door): the fiducial found, the rest missed
    assert tied(lib, recognition_of(lib, {"fiducial_1"})) == ["A", "C"]


def test_a_place_holding_more_found_objects_is_left_alone_to_the_scan(lib):
    # A holds both objects found: no tie with C, but the camera named nobody (a stray trigger
    # hung with A's objects would look the same), so A alone is the scan's to check
    assert tied(lib, recognition_of(lib, {"fiducial_1", "fire_alarm"})) == ["A"]
    # E alone holds poster_2: its fire alarm missed (covered) does not make it B's or A's
    assert tied(lib, recognition_of(lib, {"poster_2"})) == ["E"]


def test_nothing_found_or_an_object_untested_is_no_tie(lib):
    assert tied(lib, recognition_of(lib, set())) == []
    assert tied(lib, recognition_of(lib, {"fiducial_1"}, skip={"door"})) == []


def test_a_tied_place_without_a_pose_is_not_ruled_out(building, monkeypatch):
    from kidnap_recovery.geometry import PoseError
    markers = {"P": (6.0, 0.0, math.pi), "Q": (-6.0, 0.0, 0.0)}
    rec, scan_at = building(WIDE_AND_NARROW, markers)
    posed = recovery.estimate_pose

    def no_pose_for_q(place, *args, **kw):
        if place.id == "Q":
            raise PoseError("the marker is seen from behind")
        return posed(place, *args, **kw)
    monkeypatch.setattr(recovery, "estimate_pose", no_pose_for_q)
    result = rec.recover(None, scan_at(seen_from(markers["P"])))
    assert result.place is None and "Q has no pose from the trigger" in result.reason


def test_a_known_spot_is_searched_as_widely_as_the_marker_estimate_is_uncertain(building,
                                                                                 monkeypatch):
    """The marker estimate is 1 m aside (far away the side-to-side position is that
    uncertain: σ 0.6 m), and the robot faces R, P's twin. P's own check finds P's twin pose
    inside its gate and passes; R's marker must be searched over the estimate's uncertainty
    too, or the scan fits R worse than P and P is named."""
    markers = {"P": (9.0, 0.0, math.pi), "Q": (0.0, 3.0, -math.pi / 2), "R": (-9.0, 0.0, 0.0)}
    rec, scan_at = building(DUMBBELL, markers, lambda places: TiedRecognizer(["P", "Q"]))
    rec.scan_matcher.wall_spots = rec.scan_matcher.wall_spots[:0]
    vague = np.diag([0.05, 0.6, math.radians(1.0)]) ** 2

    def estimate_pose(place, *args, **kw):
        m = place.marker
        x, y, yaw = seen_from((m.x, m.y, m.yaw))
        return PoseEstimate(x - math.sin(m.yaw), y + math.cos(m.yaw), yaw,
                            covariance_6x6(vague), 3.0, 0.0, "pnp", {})
    monkeypatch.setattr(recovery, "estimate_pose", estimate_pose)
    result = rec.recover(None, scan_at(seen_from(markers["R"])))
    assert result.tiebreak["checks"]["P"]["rejected"] is None  # P's twin pose alone would pass
    assert result.place is None and result.reason.endswith("in front of R's marker")
    found = result.tiebreak["elsewhere"]
    truth = seen_from(markers["R"])
    assert math.hypot(found["x"] - truth[0], found["y"] - truth[1]) < 0.1


def test_a_tied_place_the_scan_cannot_decide_counts_its_best_fit(building, monkeypatch):
    """Q's check found a rival and kept Q's marker pose, which leaves the beams off the map;
    the rival is the truth. Q is not ruled out by the marker pose: P is not named."""
    markers = {"P": (6.0, 0.0, math.pi), "Q": (-6.0, 0.0, 0.0)}
    rec, scan_at = building(HALL, markers)
    truth = seen_from(markers["Q"])
    checked = rec.scan_check

    def undecided_q(place, pose, scan):
        out = checked(place, pose, scan)
        if place.id != "Q":
            return out
        kept = recovery.replace(pose, x=pose.x + 1.5, y=pose.y + 1.0)
        fit = recovery.ScanFit(np.array([kept.x, kept.y, kept.yaw]), np.eye(3), np.zeros((3, 3)),
                               out[2].beams, alias={"x": truth[0], "y": truth[1],
                                                    "yaw": truth[2]})
        return kept, rec.scan_matcher.agreement((kept.x, kept.y, kept.yaw), scan), fit, "a rival"
    monkeypatch.setattr(rec, "scan_check", undecided_q)
    result = rec.recover(None, scan_at(truth))
    q = result.tiebreak["checks"]["Q"]
    assert q["agreement"] < 0.5 and q["best_agreement"] > 0.9
    assert result.place is None and "Q nearly as well" in result.reason
