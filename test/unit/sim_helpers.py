"""Small worlds for the simulator tests, written to a temporary directory."""
import cv2
import numpy as np
import yaml


def write_world(tmp_path, walls, objects=(), rooms=None, camera=None, laser=None, name="test"):
    data = {"name": name, "walls": [{"points": w} for w in walls],
            "rooms": rooms or {"room": {"seed": [0.0, 0.0]}},
            "robot": {"start": {"x": 0.0, "y": 0.0, "yaw": 0.0}},
            "objects": list(objects)}
    if camera is not None:
        data["camera"] = camera
    if laser is not None:
        data["laser"] = laser
    path = tmp_path / f"{name}.yaml"
    path.write_text(yaml.safe_dump(data))
    return str(path)


def square(half):
    return [[-half, -half], [half, -half], [half, half], [-half, half], [-half, -half]]


def dot_texture(path, size=(200, 200), dot=(150, 50), radius=3, color=(0, 255, 0)):
    """A black picture with one bright square dot centred on texture edge coordinates `dot`."""
    img = np.zeros((size[1], size[0], 3), dtype=np.uint8)
    x, y = dot
    img[y - radius:y + radius, x - radius:x + radius] = color
    cv2.imwrite(str(path), img)
    return str(path)


NO_EFFECTS = {"exposure_sigma": 0, "blur_sigma": 0, "vignetting": 0, "noise_sigma": 0,
              "exposure_time": 0}


def atrium_world(tmp_path, pillars=((5.0, 5.0), (10.0, 5.0), (5.0, 12.0), (10.0, 12.0)),
                 half=0.2):
    """Broun Hall's places and objects (config/broun_hall) in an open 30 x 20 m atrium: its
    outer walls without the hallways, room 368 and four square pillars. A 5.6 m laser in the
    middle sees little but pillars: the scan cannot decide what the marker leaves open."""
    import os
    from conftest import REPO
    config = os.path.join(REPO, "config", "broun_hall")
    with open(os.path.join(config, "world.yaml")) as f:
        data = yaml.safe_load(f)
    data["name"] = "atrium"
    data["walls"] = [{"points": [[0, 0], [30, 0], [30, 20], [0, 20], [0, 0]]},
                     {"points": [[27, 9], [20.5, 9], [20.5, 15], [27, 15]]}]
    data["walls"] += [{"points": [[x - half, y - half], [x + half, y - half], [x + half, y + half],
                                  [x - half, y + half], [x - half, y - half]]}
                      for x, y in pillars]
    data["objects"] = [dict(o, texture=os.path.join(config, o["texture"]))
                       for o in data["objects"] if o.get("place")]
    path = tmp_path / "atrium.yaml"
    path.write_text(yaml.safe_dump(data))
    return str(path)
