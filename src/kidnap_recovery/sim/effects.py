"""What a webcam (a Logitech C920) does to a clean rendering: exposure that wanders, lens blur,
motion blur while turning, vignetting, sensor noise and, optionally, JPEG (MJPEG) artefacts."""
import math
from dataclasses import dataclass

import cv2
import numpy as np


@dataclass
class WebcamEffects:
    exposure_sigma: float = 0.12  # std of the log exposure gain (auto-exposure hunting)
    exposure_tau: float = 4.0  # s, correlation time of the gain's wander
    blur_sigma: float = 0.7  # px, Gaussian lens/focus blur (0: none)
    exposure_time: float = 0.02  # s, shutter time: the motion blur while the robot turns
    vignetting: float = 0.25  # brightness lost at the image corners (0: none)
    noise_sigma: float = 2.5  # grey levels, Gaussian sensor noise (0: none)
    jpeg_quality: float = 0  # 1-100 to pass frames through JPEG as an MJPEG stream does; 0: off


class Webcam:
    """Applies WebcamEffects frame after frame; the exposure is a random process in time."""

    NOISE_MARGIN = 64  # noise frames are this much larger, so random crops of them differ

    def __init__(self, effects, rng=None):
        self.effects = effects
        self.restart(rng if rng is not None else np.random.default_rng())
        self._noise = self._vignette = None

    def restart(self, rng):
        """Draw from `rng` on, the exposure settled back at its mean (the noise fields drawn
        for the first frame are kept)."""
        self.rng, self.log_gain = rng, 0.0

    def _cached(self, shape):
        h, w = shape[:2]
        if self._vignette is None or self._vignette.shape[:2] != (h, w):
            # drawing fresh Gaussian noise for every pixel costs more than the whole rendering,
            # so frames take random crops of a few pre-drawn noise fields
            m = self.NOISE_MARGIN
            self._noise = [np.clip(self.rng.normal(0, self.effects.noise_sigma, (h + m, w + m, 3)),
                                   -127, 127).astype(np.int16) for _ in range(2)]
            yy, xx = np.mgrid[0:h, 0:w].astype(np.float32)
            r2 = ((xx - w / 2) ** 2 + (yy - h / 2) ** 2) / ((w / 2) ** 2 + (h / 2) ** 2)
            v = (1.0 - self.effects.vignetting * r2).astype(np.float32)
            self._vignette = cv2.merge([v, v, v])
        return self._noise, self._vignette

    def apply(self, img, dt=0.1, blur_px=0.0):
        """img: clean BGR uint8; dt: seconds since the last frame; blur_px: horizontal motion
        during the exposure in pixels (the renderer knows it from the turn rate)."""
        e = self.effects
        if e.exposure_sigma > 0:
            a = math.exp(-dt / e.exposure_tau)  # Ornstein-Uhlenbeck step, stationary std sigma
            self.log_gain = a * self.log_gain + e.exposure_sigma * math.sqrt(1 - a * a) * \
                self.rng.normal()
        noise, vignette = self._cached(img.shape)
        out = cv2.multiply(img, vignette, scale=math.exp(self.log_gain), dtype=cv2.CV_8U) \
            if e.vignetting > 0 else cv2.convertScaleAbs(img, alpha=math.exp(self.log_gain))
        k = int(round(abs(blur_px)))
        if k >= 2:
            out = cv2.blur(out, (k, 1))
        if e.blur_sigma > 0:
            out = cv2.GaussianBlur(out, (0, 0), e.blur_sigma)
        if e.noise_sigma > 0:
            h, w = img.shape[:2]
            i, j = self.rng.integers(0, self.NOISE_MARGIN, 2)
            field = noise[int(self.rng.integers(len(noise)))][i:i + h, j:j + w]
            out = cv2.add(out, field, dtype=cv2.CV_8U)
        if e.jpeg_quality > 0:
            _, buf = cv2.imencode(".jpg", out, [cv2.IMWRITE_JPEG_QUALITY, int(e.jpeg_quality)])
            out = cv2.imdecode(buf, cv2.IMREAD_COLOR)
        return out
