"""Occupancy grid maps in map_server's format (a YAML file and a PGM/PNG image).

`GridMap.data` is laid out as nav_msgs/OccupancyGrid.data: row-major, row 0 at the map's
origin (the bottom of the image), values -1 unknown, 0 free, 100 occupied.
"""
import math
import os
from dataclasses import dataclass

import numpy as np
import yaml

from . import yamlfile
from .errors import InputError
from .yamlfile import is_number, shown

UNKNOWN, FREE, OCCUPIED = -1, 0, 100
# Bounds only a typo exceeds (millimetres for metres, a UTM easting): past them the map's
# coordinates lose their precision or overflow.
RESOLUTION_RANGE = (1e-4, 100.0)  # metres per cell
MAX_ORIGIN = 1e6  # metres


class MapError(InputError):
    """Invalid map input; str() names the file and field."""


@dataclass
class GridMap:
    data: np.ndarray  # int8, shape (height, width)
    resolution: float  # metres per cell
    origin: tuple = (0.0, 0.0, 0.0)  # pose of cell (0, 0)'s outer corner: x, y, yaw
    source: str = "<map>"

    @property
    def height(self):
        return self.data.shape[0]

    @property
    def width(self):
        return self.data.shape[1]

    @property
    def free(self):
        return self.data == FREE

    @property
    def occupied(self):
        return self.data == OCCUPIED

    # -- coordinates (yaw of the origin is 0 in every map we make; map_server ignores it too) --
    def world_to_cell(self, x, y):
        """(row, col) integer indices of the cells holding map points x, y (arrays allowed)."""
        col = np.floor((np.asarray(x) - self.origin[0]) / self.resolution).astype(int)
        row = np.floor((np.asarray(y) - self.origin[1]) / self.resolution).astype(int)
        return row, col

    def cell_to_world(self, row, col):
        """Map coordinates of the centres of cells (row, col)."""
        x = self.origin[0] + (np.asarray(col) + 0.5) * self.resolution
        y = self.origin[1] + (np.asarray(row) + 0.5) * self.resolution
        return x, y

    def inside(self, row, col):
        row, col = np.asarray(row), np.asarray(col)
        return (row >= 0) & (row < self.height) & (col >= 0) & (col < self.width)

    def value_at(self, x, y):
        """Cell values at map points; points off the map read as UNKNOWN."""
        row, col = self.world_to_cell(x, y)
        ok = self.inside(row, col)
        out = np.full(np.shape(row), UNKNOWN, dtype=np.int8)
        out[ok] = self.data[row[ok], col[ok]]
        return out

    def restricted_to(self, other):
        """A copy with every cell whose centre is not free in `other` (another map of the same
        place, any resolution) occupied: where both maps have floor, e.g. to kidnap a robot
        where its map and its simulated world agree there is room."""
        rows, cols = np.mgrid[0:self.height, 0:self.width]
        x, y = self.cell_to_world(rows, cols)
        data = self.data.copy()
        data[other.value_at(x, y) != FREE] = OCCUPIED
        return GridMap(data, self.resolution, self.origin, self.source)

    def distance_to_obstacle(self, max_distance=None):
        """Euclidean distance (metres) from every cell to the nearest occupied cell."""
        import cv2

        src = np.where(self.occupied, 0, 255).astype(np.uint8)
        if not self.occupied.any():
            big = float(max_distance if max_distance is not None else math.hypot(*self.data.shape)
                        * self.resolution)
            return np.full(self.data.shape, big, dtype=np.float32)
        d = cv2.distanceTransform(src, cv2.DIST_L2, cv2.DIST_MASK_PRECISE) * self.resolution
        return d if max_distance is None else np.minimum(d, max_distance)

    # -- map_server files ----------------------------------------------------------------------
    @classmethod
    def load(cls, yaml_path):
        """Read a map_server map (trinary mode, negate, occupied/free thresholds)."""
        import cv2

        meta = yamlfile.read(yaml_path, lambda message: MapError(f"{yaml_path}: {message}"))
        if not isinstance(meta, dict):
            raise MapError(f"{yaml_path}: expected a mapping with image, resolution, origin")
        for key in ("image", "resolution", "origin"):
            if key not in meta:
                raise MapError(f"{yaml_path}: {key}: missing")
        res = meta["resolution"]
        if not is_number(res) or not res > 0:
            raise MapError(f"{yaml_path}: resolution: expected a positive number, got {shown(res)}")
        if not RESOLUTION_RANGE[0] <= res <= RESOLUTION_RANGE[1]:
            raise MapError(f"{yaml_path}: resolution: expected {RESOLUTION_RANGE[0]:g} to "
                           f"{RESOLUTION_RANGE[1]:g} metres per cell, got {shown(res)}")
        origin = meta["origin"]
        if not isinstance(origin, list) or len(origin) != 3 or not all(map(is_number, origin)):
            raise MapError(f"{yaml_path}: origin: expected [x, y, yaw], got {shown(origin)}")
        if not all(abs(v) <= MAX_ORIGIN for v in origin):
            raise MapError(f"{yaml_path}: origin: expected coordinates within {MAX_ORIGIN:g} m "
                           f"(and a finite yaw), got {shown(origin)}")
        occ_th, free_th = meta.get("occupied_thresh", 0.65), meta.get("free_thresh", 0.196)
        if not (is_number(occ_th) and is_number(free_th) and 0 <= free_th <= occ_th <= 1):
            raise MapError(f"{yaml_path}: free_thresh, occupied_thresh: expected "
                           f"0 <= free_thresh <= occupied_thresh <= 1, "
                           f"got {shown(free_th)}, {shown(occ_th)}")
        negate = meta.get("negate", 0)
        if negate not in (0, 1):  # True and False are 1 and 0 too
            raise MapError(f"{yaml_path}: negate: expected 0 or 1, got {shown(negate)}")
        if not isinstance(meta["image"], str) or not meta["image"].strip():
            raise MapError(f"{yaml_path}: image: expected a file name, got {shown(meta['image'])}")
        image = os.path.join(os.path.dirname(os.path.abspath(yaml_path)), meta["image"])
        img = cv2.imread(image, cv2.IMREAD_GRAYSCALE) if os.path.isfile(image) else None
        if img is None or img.size == 0:
            raise MapError(f"{yaml_path}: image: cannot read {image}")
        p = img.astype(np.float32) / 255.0
        occ = p if negate else 1.0 - p
        data = np.full(img.shape, UNKNOWN, dtype=np.int8)
        data[occ > occ_th] = OCCUPIED
        data[occ < free_th] = FREE
        return cls(np.flipud(data).copy(), float(res), tuple(float(v) for v in origin), yaml_path)

    def save(self, yaml_path, image_name=None):
        """Write map_server files: <name>.pgm (254 free, 0 occupied, 205 unknown) and the YAML."""
        import cv2

        image_name = image_name or os.path.splitext(os.path.basename(yaml_path))[0] + ".pgm"
        img = np.full(self.data.shape, 205, dtype=np.uint8)
        img[self.data == FREE] = 254
        img[self.data == OCCUPIED] = 0
        cv2.imwrite(os.path.join(os.path.dirname(os.path.abspath(yaml_path)), image_name),
                    np.flipud(img))
        meta = {"image": image_name, "resolution": self.resolution,
                "origin": [float(v) for v in self.origin], "negate": 0,
                "occupied_thresh": 0.65, "free_thresh": 0.196}
        with open(yaml_path, "w") as f:
            yaml.safe_dump(meta, f, sort_keys=False, default_flow_style=None)
