import math

import numpy as np
import pytest

from kidnap_recovery.errors import InputError
from kidnap_recovery.gridmap import FREE, OCCUPIED, UNKNOWN, GridMap
from kidnap_recovery.library import Library
from kidnap_recovery.sim.world import World
from sim_helpers import square, write_world

WORLD = "config/broun_hall/world.yaml"


@pytest.fixture(scope="module")
def world():
    return World.load(WORLD)


def test_walls_are_segments(world):
    assert world.segments.ndim == 2 and world.segments.shape[1] == 4
    xmin, ymin, xmax, ymax = world.bounds
    assert 28 <= xmax - xmin <= 32 and 18 <= ymax - ymin <= 22  # ~30 x 20 m (thesis §4.1)


def test_every_library_place_has_its_trigger_and_objects_around_it(world):
    lib = Library.load("config/broun_hall/library.yaml")
    for place in lib.places.values():
        things = [o for o in world.objects if o.place == place.id]
        trig = next(o for o in things if o.label == place.trigger)
        m = place.marker
        assert (trig.x, trig.y, trig.z) == pytest.approx((m.x, m.y, m.z), abs=1e-6)
        assert math.cos(trig.yaw - m.yaw) == pytest.approx(1.0)
        t = lib.triggers[place.trigger]
        assert (trig.width, trig.height) == (t.width, t.height)
        labels = {o.label for o in things} - {place.trigger, "room_marker"}
        assert labels == set(place.objects)
        for o in things:
            assert o.texture.endswith(f"textures/{o.label}.png")
            assert math.hypot(o.x - trig.x, o.y - trig.y) <= 2.0 or o.label == "room_marker"
            if o.label in lib.objects:
                size = lib.objects[o.label]
                assert (o.width, o.height) == (size.width, size.height)
        if place.second_marker is not None:
            rm = next(o for o in things if o.label == "room_marker")
            assert (rm.x, rm.y, rm.z) == pytest.approx((place.second_marker.x,
                                                        place.second_marker.y,
                                                        place.second_marker.z))


def _sample_walls(world, step=0.02):
    pts = []
    for x1, y1, x2, y2 in world.segments:
        n = max(int(math.hypot(x2 - x1, y2 - y1) / step), 1)
        t = np.linspace(0, 1, n + 1)
        pts.append(np.column_stack([x1 + t * (x2 - x1), y1 + t * (y2 - y1)]))
    return np.vstack(pts)


def test_generated_map_matches_the_world(world):
    grid = world.to_gridmap(0.05)
    walls = _sample_walls(world)
    assert np.all(grid.value_at(walls[:, 0], walls[:, 1]) == OCCUPIED)
    # hallway and room points away from walls are free; the offices' insides and the outside
    # are unknown, as the walls hide them from a mapping robot
    assert np.all(grid.value_at(np.array([1.5, 15.0, 28.5, 10.0, 23.5]),
                                np.array([10.0, 10.0, 10.0, 1.5, 12.0])) == FREE)
    assert np.all(grid.value_at(np.array([8.0, 22.0, -0.8]),
                                np.array([10.0, 5.0, -0.8])) == UNKNOWN)
    # every free cell is at least half a wall away from every wall
    free_r, free_c = np.nonzero(grid.data == FREE)
    x, y = grid.cell_to_world(free_r, free_c)
    from kidnap_recovery.sim.geometry import point_segment_distance
    d = np.min([point_segment_distance(x, y, s) for s in world.segments], axis=0)
    assert d.min() > 0.05 - 1e-9


def test_map_roundtrips_through_map_server_files(world, tmp_path):
    grid = world.to_gridmap(0.1)
    grid.save(str(tmp_path / "m.yaml"))
    again = GridMap.load(str(tmp_path / "m.yaml"))
    assert np.array_equal(again.data, grid.data)


def test_hallways_look_alike_to_the_lidar(world):
    """The floor turned by 180° about (15, 10) is the same floor, away from room 368."""
    laser = world.laser
    for pose in [(10.0, 1.5, 0.0), (6.0, 1.2, 2.0), (1.5, 16.0, -1.0), (15.0, 10.0, 1.57)]:
        twin = (30.0 - pose[0], 20.0 - pose[1], pose[2] + math.pi)
        a, b = laser.scan(world.segments, pose), laser.scan(world.segments, twin)
        assert np.array_equal(np.isinf(a), np.isinf(b))
        assert np.allclose(a[np.isfinite(a)], b[np.isfinite(b)], atol=1e-4)


def test_bad_world_files_name_the_key(tmp_path):
    path = write_world(tmp_path, [square(2.0)], objects=[{"id": "x", "x": 0, "y": 0, "z": 1,
                                                          "yaw": 0, "width": -1, "height": 1,
                                                          "color": [1, 2, 3]}])
    with pytest.raises(InputError, match=r"objects\[0\]\.width"):
        World.load(path)
    bad = tmp_path / "bad.yaml"
    bad.write_text("walls: []\nrooms: {}\nrobot: {start: {x: 0, y: 0, yaw: 0}}\n")
    with pytest.raises(InputError, match=r"bad.yaml: walls"):
        World.load(str(bad))
    with pytest.raises(InputError, match="cannot read"):
        World.load(str(tmp_path / "missing.yaml"))


def test_room_seed_inside_a_wall_is_refused(tmp_path):
    path = write_world(tmp_path, [square(2.0)], rooms={"r": {"seed": [2.0, 0.0]}})
    with pytest.raises(InputError, match=r"rooms\.r\.seed"):
        World.load(path).to_gridmap()


def test_camera_modes(world):
    cam = world.camera_model(1920, 1080)
    assert (cam.width, cam.height) == (1920, 1080)
    assert 2 * math.degrees(math.atan(cam.width / 2 / cam.fx)) == pytest.approx(66.4, abs=0.5)
    assert world.camera_model() is world.camera
    with pytest.raises(InputError):
        world.camera_model(1000, 1000)  # taller than the 4:3 sensor allows
