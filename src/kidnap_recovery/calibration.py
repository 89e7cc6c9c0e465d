"""Calibration of the thesis's distance model (§3.3.1, §4.2): r and the two-stage Taylor series.

    d = r · P_fid / (P_cam · cos θ)

d: horizontal distance camera → marker (m); P_fid: the measured stretch of the marker in metres
(the thesis counts pixels of the marker's image file; metres make r independent of the image file,
so one r serves every marker); P_cam: its vertical extent in the camera image (px); θ: bearing
of the marker, radians, positive to the left (REP 103). θ comes from a polynomial in the
normalised horizontal offset s = (x_px - W/2) / (W/2), with no constant term, one polynomial for
each side of the image centre ("two-stage Taylor series"); r is then the least-squares fit.

Samples CSV (header row, one sample per row; empty cells allowed):
    x_px        column of the marker's centre in the image (px)
    p_cam_px    vertical extent of the measured stretch in the image (px)     } distance samples
    marker_m    true length of that stretch on the marker (m)                 }
    distance_m  measured horizontal distance camera → marker centre (m)       }
    angle_deg   measured bearing of the marker centre, positive left (deg)    } angle samples
A row with angle_deg feeds the Taylor fit; a row with p_cam_px, marker_m and distance_m feeds r
(its θ is the measured angle when given, else the fitted series).
"""
import csv
import math
from dataclasses import dataclass, field

import numpy as np
import yaml

from . import yamlfile
from .errors import InputError
from .yamlfile import is_number, shown

THESIS_SIGMA_DISTANCE = 0.043376  # m, thesis §4.2
COLUMNS = ("x_px", "p_cam_px", "marker_m", "distance_m", "angle_deg")


class CalibrationError(InputError):
    """Unusable samples or calibration file."""


def _poly(coeffs, s):
    """Σ c_k s^(k+1): a series through the origin so the two stages meet at the image centre."""
    return sum(c * s ** (k + 1) for k, c in enumerate(coeffs))


@dataclass
class ThesisCalibration:
    r: float  # px per (m / m): d·cos θ = r · P_fid / P_cam
    right: tuple  # series coefficients for s >= 0 (marker right of the centre)
    left: tuple  # for s < 0
    image_width: int
    sigma_distance: float = THESIS_SIGMA_DISTANCE
    sigma_bearing: float = math.radians(0.5)
    outlier_ratio: float = 2.0  # drop matches farther than this × mean distance to the centroid
    residuals: dict = field(default_factory=dict)  # fit report: counts and σ

    def bearing(self, x_px):
        half = self.image_width / 2.0
        s = (float(x_px) - half) / half
        return _poly(self.right if s >= 0 else self.left, s)

    def distance(self, p_fid, p_cam, theta):
        return self.r * p_fid / (p_cam * math.cos(theta))

    @classmethod
    def from_camera(cls, camera, degree=3, **kw):
        """The series and r an exact pinhole camera implies (no samples, no quantisation)."""
        x = np.linspace(0.0, camera.width, 201)
        theta = -np.arctan((x - camera.cx) / camera.fx)
        half = camera.width / 2.0
        s = (x - half) / half
        right, _ = fit_series(s[s >= 0], theta[s >= 0], degree)
        left, _ = fit_series(s[s < 0], theta[s < 0], degree)
        kw.setdefault("sigma_bearing", 0.5 / camera.fx)
        return cls(camera.fy, tuple(right), tuple(left), camera.width, **kw)

    def to_dict(self):
        return {"model": "thesis", "r": float(self.r), "image_width": int(self.image_width),
                "taylor": {"right": [float(c) for c in self.right],
                           "left": [float(c) for c in self.left]},
                "sigma_distance": float(self.sigma_distance),
                "sigma_bearing": float(self.sigma_bearing),
                "outlier_ratio": float(self.outlier_ratio),
                "residuals": {k: float(v) for k, v in self.residuals.items()}}

    @classmethod
    def from_dict(cls, data, source="<calibration>"):
        if not isinstance(data, dict) or not isinstance(data.get("taylor"), dict):
            raise CalibrationError(f"{source}: expected a mapping with r, image_width, "
                                   "taylor: {right, left}")
        for key in data:  # a misspelt sigma would silently be the default
            if key not in _FIELDS:
                raise CalibrationError(f"{source}: {shown(key)}: unknown key (expected one of: "
                                       f"{', '.join(_FIELDS)})")

        def number(key, value, positive=True):
            if not is_number(value) or (positive and value <= 0):
                raise CalibrationError(f"{source}: {key}: expected a "
                                       f"{'positive ' if positive else ''}number, "
                                       f"got {shown(value)}")
            return float(value)

        def series(side):
            coeffs = data["taylor"].get(side)
            if not isinstance(coeffs, list) or not coeffs:
                raise CalibrationError(f"{source}: taylor.{side}: expected a list of "
                                       f"coefficients, got {shown(coeffs)}")
            return tuple(number(f"taylor.{side}[{i}]", c, False) for i, c in enumerate(coeffs))

        width = data.get("image_width")
        if isinstance(width, bool) or not isinstance(width, int) or width <= 0:
            raise CalibrationError(f"{source}: image_width: expected a positive integer, "
                                   f"got {shown(width)}")
        residuals = data.get("residuals", {})
        if not isinstance(residuals, dict):
            raise CalibrationError(f"{source}: residuals: expected a mapping, "
                                   f"got {shown(residuals)}")
        return cls(number("r", data.get("r")), series("right"), series("left"), width,
                   number("sigma_distance", data.get("sigma_distance", THESIS_SIGMA_DISTANCE)),
                   number("sigma_bearing", data.get("sigma_bearing", math.radians(0.5))),
                   number("outlier_ratio", data.get("outlier_ratio", 2.0)), residuals)

    @classmethod
    def load(cls, path):
        data = yamlfile.read(path, lambda message: CalibrationError(f"{path}: {message}"))
        return cls.from_dict(data, source=path)

    def save(self, path, comment=None):
        with open(path, "w") as f:
            if comment:
                f.write("".join(f"# {line}\n" for line in comment.splitlines()))
            yaml.safe_dump(self.to_dict(), f, sort_keys=False)


_FIELDS = ("model", "r", "image_width", "taylor", "sigma_distance", "sigma_bearing",
           "outlier_ratio", "residuals")


def fit_series(s, theta, degree):
    """Least-squares coefficients of θ = Σ c_k s^(k+1); returns (coeffs, residual σ)."""
    s, theta = np.asarray(s, float), np.asarray(theta, float)
    if len(s) < degree + 1:
        raise CalibrationError(f"{len(s)} angle samples on one side of the image centre; the "
                               f"degree-{degree} series needs at least {degree + 1}")
    a = np.stack([s ** (k + 1) for k in range(degree)], axis=1)
    coeffs, *_ = np.linalg.lstsq(a, theta, rcond=None)
    return coeffs, float(np.std(theta - a @ coeffs, ddof=degree))


def fit(samples, image_width, degree=3, outlier_ratio=2.0):
    """Fit r and the two-stage series from sample dicts (COLUMNS, NaN where absent)."""
    for s in samples:  # far outside, the series' powers overflow and the fit fails obscurely
        if not (s["x_px"] >= 0 and s["x_px"] <= image_width) and not math.isnan(s["x_px"]):
            raise CalibrationError(f"x_px {s['x_px']:g} is outside the image (0..{image_width})")
        if abs(s["angle_deg"]) >= 90:
            raise CalibrationError(f"angle_deg {s['angle_deg']:g}: expected a bearing within "
                                   "(-90, 90) degrees")
    half = image_width / 2.0
    ang = [(((x - half) / half), math.radians(a)) for x, a in
           ((s["x_px"], s["angle_deg"]) for s in samples) if not (math.isnan(x) or math.isnan(a))]
    if not ang:
        raise CalibrationError("no angle samples (rows with x_px and angle_deg)")
    s_arr, th_arr = np.array(ang).T
    right, sig_r = fit_series(s_arr[s_arr >= 0], th_arr[s_arr >= 0], degree)
    left, sig_l = fit_series(s_arr[s_arr < 0], th_arr[s_arr < 0], degree)
    cal = ThesisCalibration(1.0, tuple(right), tuple(left), image_width,
                            outlier_ratio=outlier_ratio)
    rows = [s for s in samples if not any(math.isnan(s[k]) for k in
                                          ("x_px", "p_cam_px", "marker_m", "distance_m"))]
    if len(rows) < 2:
        raise CalibrationError(f"{len(rows)} distance samples (rows with x_px, p_cam_px, "
                               "marker_m, distance_m); r needs at least 2")
    for s in rows:
        if s["p_cam_px"] <= 0 or s["marker_m"] <= 0 or s["distance_m"] <= 0:
            raise CalibrationError("p_cam_px, marker_m and distance_m must be positive")
    theta = np.array([math.radians(s["angle_deg"]) if not math.isnan(s["angle_deg"])
                      else cal.bearing(s["x_px"]) for s in rows])
    d = np.array([s["distance_m"] for s in rows])
    q = np.array([s["marker_m"] / s["p_cam_px"] for s in rows]) / np.cos(theta)
    with np.errstate(all="ignore"):  # samples beyond floating point are refused just below
        cal.r = float(d @ q / (q @ q))  # least squares on the distance itself
        err = d - cal.r * q
        cal.sigma_distance = float(np.std(err, ddof=1))
    if not (math.isfinite(cal.r) and cal.r > 0 and math.isfinite(cal.sigma_distance)):
        raise CalibrationError(f"the distance samples give no usable r ({cal.r:g}): values "
                               "beyond floating point?")
    cal.sigma_bearing = float(math.hypot(sig_r, sig_l) / math.sqrt(2))
    cal.residuals = {"angle_samples": len(ang), "distance_samples": len(rows),
                     "sigma_bearing_right": sig_r, "sigma_bearing_left": sig_l,
                     "sigma_distance": cal.sigma_distance,
                     "max_relative_distance_error": float(np.max(np.abs(err) / d))}
    return cal


def read_samples(path):
    """Sample dicts from a CSV with the COLUMNS header (missing cells → NaN)."""
    try:
        with open(path, newline="") as f:
            reader = csv.DictReader(f)
            missing = [c for c in COLUMNS if c not in (reader.fieldnames or ())]
            if missing:
                raise CalibrationError(f"{path}: missing column(s) {', '.join(missing)} "
                                       f"(expected {','.join(COLUMNS)})")
            out = []
            for n, row in enumerate(reader, start=2):
                try:
                    sample = {c: float(row[c]) if (row[c] or "").strip() else math.nan
                              for c in COLUMNS}
                except ValueError:
                    raise CalibrationError(f"{path}: line {n}: not a number") from None
                # 'inf' and 'nan' parse as floats; the fit would hang on them (LAPACK's SVD)
                if any(math.isinf(v) or (math.isnan(v) and (row[c] or "").strip())
                       for c, v in sample.items()):
                    raise CalibrationError(f"{path}: line {n}: not a finite number")
                out.append(sample)
            return out
    except OSError as e:
        raise CalibrationError(f"{path}: cannot read: {e.strerror}") from None
    except (UnicodeDecodeError, csv.Error) as e:
        raise CalibrationError(f"{path}: not a CSV text file ({e})") from None


def write_samples(path, samples):
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=COLUMNS)
        w.writeheader()
        for s in samples:
            w.writerow({c: "" if math.isnan(s[c]) else f"{s[c]:.6g}" for c in COLUMNS})


def synthetic_samples(camera, marker_height, distances, angles_deg, quantise=True):
    """Samples an ideal level camera would give of a vertical marker centred at camera height,
    at each distance × bearing; quantise rounds image measurements to whole pixels, as a
    person counting pixels does."""
    out = []
    for d in distances:
        for a in angles_deg:
            th = math.radians(a)
            depth = d * math.cos(th)
            x = camera.cx - camera.fx * math.tan(th)
            p_cam = camera.fy * marker_height / depth
            if quantise:
                x, p_cam = round(x), round(p_cam)
            out.append({"x_px": float(x), "p_cam_px": float(p_cam), "marker_m": marker_height,
                        "distance_m": float(d), "angle_deg": float(a)})
    return out
