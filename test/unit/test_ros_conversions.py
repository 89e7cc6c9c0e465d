"""Message <-> picture conversions of the nodes (ros/conversions.py): every encoding a camera
driver sends comes out as the same picture, and a broken message is refused in one line.
Builds messages from their classes; no master."""
import math

import cv2
import genpy
import numpy as np
import pytest
from sensor_msgs.msg import Image

from kidnap_recovery.ros.conversions import (ImageError, bgr_to_image, image_to_bgr,
                                             pose_with_covariance, xy_yaw_from_pose)

# Solid blocks of colour (BGR) on even pixels, so that demosaicing and 4:2:2 chroma sharing
# only blur their edges: each block's interior must come back as its colour.
COLOURS = [(0, 0, 255), (0, 255, 0), (255, 0, 0), (40, 200, 220), (230, 230, 230), (20, 20, 20)]
BLOCK = 16


def picture():
    img = np.zeros((2 * BLOCK, 3 * BLOCK, 3), np.uint8)
    for i, c in enumerate(COLOURS):
        r, col = divmod(i, 3)
        img[r * BLOCK:(r + 1) * BLOCK, col * BLOCK:(col + 1) * BLOCK] = c
    return img


def interiors(img):
    """Each block's interior, 4 px in from its edges."""
    for i in range(len(COLOURS)):
        r, col = divmod(i, 3)
        yield i, img[r * BLOCK + 4:(r + 1) * BLOCK - 4, col * BLOCK + 4:(col + 1) * BLOCK - 4]


def message(data, width, height, encoding, step, bigendian=0):
    msg = Image(width=width, height=height, encoding=encoding, step=step, is_bigendian=bigendian)
    msg.data = bytes(data)
    return msg


def from_array(arr, encoding, pad=0):
    """An Image of `arr` (h, w[, c]) with `pad` spare bytes at the end of each row, as some
    drivers align rows."""
    h, w = arr.shape[:2]
    rows = arr.reshape(h, -1).view(np.uint8)
    rows = np.hstack([rows, np.full((h, pad), 7, np.uint8)])
    return message(rows.tobytes(), w, h, encoding, rows.shape[1])


def mosaic(bgr, pattern):
    """A Bayer mosaic of `bgr`; `pattern` is the 2x2 tile's colours, e.g. 'rggb'."""
    index = {"b": 0, "g": 1, "r": 2}
    out = np.zeros(bgr.shape[:2], np.uint8)
    for k, ch in enumerate(pattern):
        dy, dx = divmod(k, 2)
        out[dy::2, dx::2] = bgr[dy::2, dx::2, index[ch]]
    return out


def yuv422(bgr, order):
    """Packed 4:2:2 of `bgr` in byte order 'uyvy' or 'yuyv' (OpenCV's BT.601 coefficients)."""
    h, w = bgr.shape[:2]
    i420 = cv2.cvtColor(bgr, cv2.COLOR_BGR2YUV_I420)
    y = i420[:h]
    u = i420[h:h + h // 4].reshape(h // 2, w // 2)
    v = i420[h + h // 4:].reshape(h // 2, w // 2)
    u, v = np.repeat(u, 2, axis=0), np.repeat(v, 2, axis=0)  # one chroma pair per 2 px
    planes = {"y0": y[:, 0::2], "y1": y[:, 1::2], "u": u, "v": v}
    names = ["u", "y0", "v", "y1"] if order == "uyvy" else ["y0", "u", "y1", "v"]
    return np.stack([planes[n] for n in names], axis=-1).reshape(h, w, 2)


def assert_blocks(out, tolerance):
    assert out.shape == (2 * BLOCK, 3 * BLOCK, 3) and out.dtype == np.uint8
    for i, block in interiors(out):
        err = np.abs(block.astype(int) - COLOURS[i]).max()
        assert err <= tolerance, f"block {i} {COLOURS[i]}: off by {err}"


@pytest.mark.parametrize("pad", [0, 5])
def test_bgr8_exact_and_rgb8_swapped(pad):
    img = picture()
    assert np.array_equal(image_to_bgr(from_array(img, "bgr8", pad)), img)
    assert np.array_equal(image_to_bgr(from_array(img, "8UC3", pad)), img)
    assert np.array_equal(image_to_bgr(from_array(img[:, :, ::-1].copy(), "rgb8", pad)), img)


def test_alpha_encodings_drop_alpha():
    img = picture()
    alpha = np.full(img.shape[:2] + (1,), 99, np.uint8)
    bgra = np.concatenate([img, alpha], axis=2)
    rgba = np.concatenate([img[:, :, ::-1], alpha], axis=2)
    assert np.array_equal(image_to_bgr(from_array(bgra, "bgra8")), img)
    assert np.array_equal(image_to_bgr(from_array(rgba, "rgba8")), img)


def test_mono8_is_gray():
    gray = cv2.cvtColor(picture(), cv2.COLOR_BGR2GRAY)
    for enc in ("mono8", "8UC1"):
        out = image_to_bgr(from_array(gray, enc, pad=3))
        assert out.shape == gray.shape and np.array_equal(out, gray)


@pytest.mark.parametrize("bigendian", [0, 1])
def test_mono16_keeps_the_high_byte_in_either_byte_order(bigendian):
    gray = cv2.cvtColor(picture(), cv2.COLOR_BGR2GRAY)
    wide = (gray.astype(np.uint16) << 8) | 0x5A  # low byte: noise below 8 bits
    data = wide.astype(">u2" if bigendian else "<u2").tobytes()
    for enc in ("mono16", "16UC1"):
        msg = message(data, gray.shape[1], gray.shape[0], enc, 2 * gray.shape[1], bigendian)
        assert np.array_equal(image_to_bgr(msg), gray)


@pytest.mark.parametrize("pattern", ["rggb", "bggr", "gbrg", "grbg"])
def test_bayer_patterns_keep_their_colours(pattern):
    # a red/blue mix-up (OpenCV names patterns by the second row) would swap blocks 0 and 2
    out = image_to_bgr(from_array(mosaic(picture(), pattern), f"bayer_{pattern}8"))
    assert_blocks(out, tolerance=12)


@pytest.mark.parametrize("encoding,order", [("yuv422", "uyvy"), ("uyvy", "uyvy"),
                                            ("yuyv", "yuyv"), ("yuv422_yuy2", "yuyv")])
def test_packed_yuv422(encoding, order):
    out = image_to_bgr(from_array(yuv422(picture(), order), encoding))
    assert_blocks(out, tolerance=12)


def test_bgr_to_image_round_trip():
    img = picture()
    msg = bgr_to_image(img, frame_id="cam")
    assert (msg.encoding, msg.width, msg.height, msg.step, msg.header.frame_id) == \
        ("bgr8", img.shape[1], img.shape[0], 3 * img.shape[1], "cam")
    assert np.array_equal(image_to_bgr(msg), img)
    gray = img[:, :, 1]
    assert image_to_bgr(bgr_to_image(gray)).tolist() == gray.tolist()


def _refusal(msg):
    with pytest.raises(ImageError) as e:
        image_to_bgr(msg)
    text = str(e.value)
    assert "\n" not in text and text
    return text


def test_empty_tiny_and_huge_images_are_refused():
    assert "empty" in _refusal(message(b"", 0, 0, "bgr8", 0))
    assert "empty" in _refusal(message(b"", 640, 0, "bgr8", 1920))
    assert "too small" in _refusal(from_array(np.zeros((4, 4, 3), np.uint8), "bgr8"))
    # a corrupt header claiming a gigapixel must not make us allocate it
    assert "too large" in _refusal(message(b"\0" * 100, 40000, 30000, "bgr8", 120000))


def test_truncated_images_are_refused():
    img = picture()
    full = from_array(img, "bgr8")
    short = message(full.data[:-1], full.width, full.height, "bgr8", full.step)
    assert "truncated" in _refusal(short)
    narrow = message(full.data, full.width, full.height, "bgr8", full.width * 3 - 1)
    assert "truncated" in _refusal(narrow)
    wide16 = message(b"\0" * (48 * 32), 48, 32, "mono16", 48)  # one byte a pixel, needs two
    assert "truncated" in _refusal(wide16)


@pytest.mark.parametrize("encoding", ["", "jpeg", "32FC1", "bgr16", "nv21", "BGR8"])
def test_unknown_encodings_are_refused_by_name(encoding):
    msg = message(b"\0" * (48 * 32 * 4), 48, 32, encoding, 48 * 4)
    assert f"unsupported image encoding '{encoding}'" in _refusal(msg)


def test_packed_yuv_of_odd_width_is_refused():
    assert "odd width" in _refusal(message(b"\0" * (33 * 2 * 20), 33, 20, "yuyv", 66))


def test_pose_with_covariance_message():
    cov = [0.0] * 36
    cov[0], cov[7], cov[35] = 0.04, 0.09, 0.01
    msg = pose_with_covariance("map", genpy.Time(12, 5), 1.5, -2.0, math.radians(170), cov)
    assert (msg.header.frame_id, msg.header.stamp) == ("map", genpy.Time(12, 5))
    x, y, yaw = xy_yaw_from_pose(msg.pose.pose)
    assert (x, y) == (1.5, -2.0) and yaw == pytest.approx(math.radians(170))
    assert list(msg.pose.covariance) == cov
