"""A top-down picture of a laser scan over the map (north up), for `render --scan`."""
import math

import cv2
import numpy as np

from ..gridmap import FREE, OCCUPIED


def draw_scan(gridmap, laser, pose, ranges, half_size=6.0, px_per_m=50):
    """BGR image of the map around base pose (x, y, yaw) with the beams' end points in red,
    no-return beams as faint lines to range_max, the robot in blue."""
    n = int(2 * half_size * px_per_m)
    x0, y1 = pose[0] - half_size, pose[1] + half_size  # the picture's top-left corner in the map

    def px(x, y):
        return (np.asarray(x) - x0) * px_per_m, (y1 - np.asarray(y)) * px_per_m

    # the map, sampled at every picture pixel's centre
    u = np.arange(n) + 0.5
    xs, ys = np.meshgrid(x0 + u / px_per_m, y1 - u / px_per_m)
    cells = gridmap.value_at(xs, ys)
    img = np.full((n, n, 3), 205, dtype=np.uint8)
    img[cells == FREE] = 254
    img[cells == OCCUPIED] = 0

    ox, oy, heading = laser.origin(pose)
    a = laser.angles + heading
    r = np.asarray(ranges, dtype=float)
    valid = (r >= laser.range_min) & (r <= laser.range_max)
    for ang in a[~valid][::4]:
        end = (ox + laser.range_max * math.cos(ang), oy + laser.range_max * math.sin(ang))
        ex, ey = px([ox, end[0]], [oy, end[1]])
        cv2.line(img, (int(ex[0]), int(ey[0])), (int(ex[1]), int(ey[1])), (230, 210, 210), 1)
    hx, hy = px(ox + r[valid] * np.cos(a[valid]), oy + r[valid] * np.sin(a[valid]))
    for x, y in zip(hx.astype(int), hy.astype(int)):
        cv2.circle(img, (int(x), int(y)), 2, (0, 0, 255), -1)
    bx, by = px(pose[0], pose[1])
    tip = px(pose[0] + 0.4 * math.cos(pose[2]), pose[1] + 0.4 * math.sin(pose[2]))
    centre = (int(bx), int(by))
    cv2.circle(img, centre, int(0.18 * px_per_m), (200, 80, 0), 2)
    cv2.line(img, centre, (int(tip[0]), int(tip[1])), (200, 80, 0), 2)
    return img
