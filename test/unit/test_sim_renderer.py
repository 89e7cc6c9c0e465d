import math

import numpy as np
import pytest

from kidnap_recovery.sim.renderer import Renderer
from kidnap_recovery.sim.world import World
from sim_helpers import NO_EFFECTS, dot_texture, square, write_world


def _dot_world(tmp_path, pitch=0.0, extra_walls=(), width=1280, height=720):
    tex = dot_texture(tmp_path / "dot.png")
    poster = {"id": "poster", "texture": tex, "x": 4.0, "y": 0.5, "z": 0.8, "yaw": math.pi,
              "width": 1.0, "height": 1.0}
    cam = {"width": width, "height": height, "effects": NO_EFFECTS,
           "mount": {"x": 0.1, "y": 0.0, "z": 0.45, "pitch": pitch}}
    walls = [square(4.0)] + list(extra_walls)
    return World.load(write_world(tmp_path, walls, [poster], camera=cam))


def _dot_point(world):
    """The map point at the dot's centre: 3/4 across (left to right as seen) and 1/4 down."""
    o = world.object("poster")
    tl = o.corners()[0]
    return tl + np.r_[o.right * 0.75 * o.width, -0.25 * o.height]


def _dot_mask(img):
    """Pixels of the green dot (nothing else in these worlds is saturated green)."""
    b, g, r = (img[:, :, i].astype(int) for i in range(3))
    return (g > 150) & (g - r > 80) & (g - b > 80)


def _bright_centroid(img):
    ys, xs = np.nonzero(_dot_mask(img))
    assert len(xs) > 0, "the dot is not drawn"
    return np.array([xs.mean(), ys.mean()])


@pytest.mark.parametrize("pose", [(0.0, 0.0, 0.0), (1.0, -1.5, 0.35), (0.5, 1.2, -0.25)])
@pytest.mark.parametrize("pitch", [0.0, 0.12])
def test_point_on_object_projects_where_the_pinhole_model_says(tmp_path, pose, pitch):
    world = _dot_world(tmp_path, pitch=pitch)
    r = Renderer(world)
    img = r.render_clean(pose)
    expected = world.camera.project(r.world_to_camera(pose, [_dot_point(world)]))[0]
    assert 10 < expected[0] < 1270 and 10 < expected[1] < 710  # the test's pose sees the dot
    assert np.all(np.abs(_bright_centroid(img) - expected) <= 1.0)


def test_projection_holds_at_1920x1080(tmp_path):
    world = _dot_world(tmp_path)
    cam = world.camera_model(1920, 1080)
    r = Renderer(world, camera=cam)
    pose = (0.5, 0.2, 0.1)
    expected = cam.project(r.world_to_camera(pose, [_dot_point(world)]))[0]
    assert np.all(np.abs(_bright_centroid(r.render_clean(pose)) - expected) <= 1.0)


def test_world_to_camera_agrees_with_the_mount(tmp_path):
    # a point 2 m straight ahead of the lens at its height is on the optical axis
    r = Renderer(_dot_world(tmp_path))
    pose = (1.0, 2.0, math.pi / 2)
    assert np.allclose(r.world_to_camera(pose, [[1.0, 2.0 + 0.1 + 2.0, 0.45]])[0], [0, 0, 2.0])


def test_an_occluded_object_is_not_drawn(tmp_path):
    # a wall across the room between the camera and the poster hides it entirely...
    hidden = _dot_world(tmp_path, extra_walls=[[[2.0, -3.9], [2.0, 3.9]]])
    assert _dot_mask(Renderer(hidden).render_clean((0, 0, 0))).sum() == 0
    # ...and without it the same view shows it (so the check above can fail)
    shown = _dot_world(tmp_path)
    assert _dot_mask(Renderer(shown).render_clean((0, 0, 0))).sum() > 10


def test_a_partly_occluded_object_is_cut_at_the_occluder(tmp_path):
    # a short wall hides the right part of the poster (y < 0.4), where the dot is (y = 0.25)
    world = _dot_world(tmp_path, extra_walls=[[[2.0, 0.2], [2.0, -2.0]]])
    r = Renderer(world)
    img = r.render_clean((0, 0, 0))
    assert _dot_mask(img).sum() == 0
    # the visible left part of the (black) poster is drawn: dark pixels left of the wall edge
    edge_u = world.camera.project(r.world_to_camera((0, 0, 0), [[2.0, 0.2, 0.8]]))[0][0]
    row = int(world.camera.cy - 100)
    left = img[row, int(edge_u) - 40:int(edge_u) - 5].max()
    assert left < 40


def test_object_seen_from_behind_is_not_drawn(tmp_path):
    world = _dot_world(tmp_path)
    world.objects[0].yaw = 0.0  # now facing away from the camera, into the wall
    assert _dot_mask(Renderer(world).render_clean((0, 0, 0))).sum() == 0


def test_object_crossing_the_near_plane_is_clipped_not_mangled(tmp_path):
    world = _dot_world(tmp_path)
    r = Renderer(world)
    # next to the poster, looking along it: its end at y = 0 is behind the camera
    pose = (3.7, 0.3, 1.2)
    img = r.render_clean(pose)
    u, v = r.project(pose, [[4.0, 0.9, 0.5]])[0]  # a point on the black poster, in front
    assert 0 <= u < 1280 and 0 <= v < 720
    assert img[int(v), int(u)].max() < 40
    # the clipped part does not smear black over the frame (a broken homography would)
    assert (img.max(axis=2) < 40).mean() < 0.5


def test_webcam_effects_change_the_frame_but_keep_it_recognisable(tmp_path):
    world = _dot_world(tmp_path)
    fx = world.effects
    fx.noise_sigma, fx.blur_sigma, fx.exposure_sigma, fx.jpeg_quality = 3.0, 0.8, 0.1, 80
    r = Renderer(world, rng=np.random.default_rng(3))
    clean = r.render_clean((0, 0, 0)).astype(float)
    noisy = r.render((0, 0, 0), yaw_rate=1.0).astype(float)
    diff = np.abs(noisy - clean)
    assert diff.mean() > 1.0
    assert np.corrcoef(clean.ravel(), noisy.ravel())[0, 1] > 0.9


def test_broun_hall_trigger_is_visible_from_down_the_hallway():
    world = World.load("config/broun_hall/world.yaml")
    r = Renderer(world)
    trig = world.object("A_trigger")
    pose = (8.0, 1.5, math.pi)
    u, v = r.project(pose, [[trig.x, trig.y, trig.z]])[0]
    assert 0 <= u < 1280 and 0 <= v < 720
    img = r.render_clean(pose)
    patch = img[int(v) - 10:int(v) + 10, int(u) - 10:int(u) + 10]
    assert patch.min() < 60 and patch.max() > 180  # the black-and-white marker, not plain wall
