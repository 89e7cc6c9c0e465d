"""The scan refinement and what the map lacks: a box in front of a wall, a person's legs touching
the robot. The laser sees them, the map does not; the refinement must not move the pose to lay
them on a mapped wall (issue 15, realistic profile: Broun Hall seed 1 trial 4 published 0.71 m
off with d² 199, Atrium Hall seed 2 trial 19 0.52 m off)."""
import math

import numpy as np
import pytest

from kidnap_recovery.recovery import Scan, ScanMatcher
from kidnap_recovery.sim.world import World

from sim_helpers import write_world

ROOM = [[-3.0, -2.0], [3.0, -2.0], [3.0, 2.0], [-3.0, 2.0], [-3.0, -2.0]]
CORRIDOR = [[-25.0, -1.0], [25.0, -1.0], [25.0, 1.0], [-25.0, 1.0], [-25.0, -1.0]]
MARKER_COV = np.diag([0.3, 0.3, math.radians(3)]) ** 2
ESTIMATES = [(0.1, 0.1, 0.02), (-0.1, -0.1, -0.02)]  # marker estimates around the truth


def outline(x0, y0, x1, y1):
    """A rectangle's four sides as laser segments (x0, y0, x1, y1 rows)."""
    pts = [(x0, y0), (x1, y0), (x1, y1), (x0, y1), (x0, y0)]
    return np.array([[*pts[i], *pts[i + 1]] for i in range(4)])


def scan_with(world, clutter, pose):
    """The world's laser at `pose`, seeing the walls and the clutter the map lacks."""
    laser = world.laser
    segments = np.vstack([world.segments] + clutter)
    return Scan(laser.scan(segments, pose, np.random.default_rng(1)), laser.angles,
                laser.range_min, laser.range_max, (laser.x, laser.y, laser.yaw))


@pytest.fixture(scope="module")
def room(tmp_path_factory):
    return World.load(write_world(tmp_path_factory.mktemp("room"), [ROOM]))


@pytest.fixture(scope="module")
def corridor(tmp_path_factory):
    return World.load(write_world(tmp_path_factory.mktemp("corridor"), [CORRIDOR]))


def test_a_box_in_front_of_a_wall_does_not_draw_the_pose_onto_it(room):
    """A box 0.5 m in front of the north wall covers a third of the scan: moving the pose 0.5 m
    north lays it on the wall (more beams on the map than at the truth), but sends the wall's
    beams beside the box through the wall, where the map never saw free space. The likelihood
    field alone scored both alike and moved 0.47 m. The two groups of beams (30 through the
    wall, 33 on the box) still leave the pose 0.5 m north a rival the scan does not tell apart
    (ScanMatcher.told_apart): reported, and never taken."""
    truth = (0.0, 0.0, math.pi / 2)
    scan = scan_with(room, [outline(-1.0, 1.5, 1.0, 1.8)], truth)
    # draws whose rival search finds it from both estimates: four in five find it from each
    # (48 of 60, the searches run one by one or side by side alike); a miss publishes the truth
    matcher = ScanMatcher(room.to_gridmap(), seed=1)
    for dx, dy, dyaw in ESTIMATES:
        fit = matcher.refine((dx, dy, truth[2] + dyaw), MARKER_COV, scan)
        assert math.hypot(fit.pose[0], fit.pose[1]) < 0.05, fit.pose
        rival = fit.alias
        assert rival is not None and rival["told_apart_z"] < matcher.TOLD_APART_Z
        assert 0.45 < rival["y"] < 0.7 and rival["inside_gate"]


def test_a_beam_through_a_mapped_wall_is_evidence_a_short_one_is_not(room):
    """One beam 1 m long, straight ahead (north): from (0, 0) it ends in the open, 1 m short of
    the wall (something the map lacks); from (0, 1.5) it ends 0.5 m beyond the wall, where the
    map never saw free space. The likelihood field scores both the same (far from any wall)."""
    matcher = ScanMatcher(room.to_gridmap())
    one = Scan(np.array([1.0]), np.array([0.0]), 0.02, 5.6)
    beams = (np.array([1.0]), np.array([0.0]))
    log_lik, perfect = matcher._log_likelihood(one, beams)
    on_wall, short, through = log_lik(np.array([[0.0, 1.0, math.pi / 2], [0.0, 0.0, math.pi / 2],
                                                [0.0, 1.5, math.pi / 2]]))
    assert on_wall == pytest.approx(perfect, abs=0.1)
    assert on_wall > short > through + 1.0  # a short beam: likelier than one through a wall


def test_legs_touching_the_robot_do_not_move_it_into_a_wall(corridor):
    """A person's legs 0.05-0.2 m from the laser fill three quarters of the scan; a pose with the
    robot's centre on the wall lays them on it (0.7 m off). A beam ending on the robot's own
    footprint is no map's: it is not fitted, and the robot never stands in a wall."""
    truth = (0.0, 0.3, 0.0)
    legs = [outline(0.04, y - 0.06, 0.16, y + 0.06) for y in (0.2, 0.4)]
    scan = scan_with(corridor, legs, truth)
    ranges = np.asarray(scan.ranges)
    assert np.mean(ranges[np.isfinite(ranges)] < 0.2) > 0.6
    matcher = ScanMatcher(corridor.to_gridmap())
    for dx, dy, dyaw in ESTIMATES:
        fit = matcher.refine((dx, truth[1] + dy, dyaw), MARKER_COV, scan)
        assert abs(fit.pose[1] - truth[1]) < 0.05, fit.pose
    assert not matcher.standable(np.array([0.0, 0.95, 0.0])).any()  # in the wall
    assert matcher.standable(np.array([0.0, 0.5, 0.0])).all()


def test_an_estimate_with_nowhere_to_stand_in_its_gate_is_not_refined(room):
    """A marker estimate 0.4 m outside the room's east wall, certain to 1 cm: no pose inside its
    gate is one the robot could stand at. The scan has nothing to refine (the search and the
    posterior's draws all fall outside; they had divided by zero and crashed the evaluation),
    and the fit says so."""
    truth = (2.5, 0.0, 0.0)
    scan = scan_with(room, [], truth)
    matcher = ScanMatcher(room.to_gridmap())
    tight = np.diag([0.01, 0.01, math.radians(0.5)]) ** 2
    fit = matcher.refine((3.4, 0.0, 0.0), tight, scan)
    assert not fit.standable
    assert not fit.information.any() and tuple(fit.pose) == (3.4, 0.0, 0.0)
    assert matcher.refine(truth, tight, scan).standable
