"""`kidnap_recovery calibrate`: fit the thesis's distance model (r, two-stage Taylor series).

    kidnap_recovery calibrate SAMPLES.csv -o calibration.yaml
    kidnap_recovery calibrate --images DIR --library LIB [--trigger ID] -o calibration.yaml

SAMPLES.csv columns: see kidnap_recovery.calibration. With --images, DIR holds the photos and a
samples.csv with columns image (file name in DIR), distance_m and angle_deg (the measured bearing
of the trigger, positive left; cells may be empty, but the series needs angles on both sides);
the trigger is found in each photo and measured as the recovery does.
"""
import csv
import json
import math
import os

from .. import calibration as calib
from ..errors import InputError


def add_parser(sub):
    p = sub.add_parser("calibrate", help="fit r and the bearing series of the thesis's distance "
                                         "model", description=__doc__.split("\n\n")[0])
    p.add_argument("samples", nargs="?", help="samples CSV (x_px, p_cam_px, marker_m, "
                                              "distance_m, angle_deg)")
    p.add_argument("-o", "--output", help="calibration YAML to write")
    p.add_argument("--width", type=int, default=1280, help="image width, px (default 1280; "
                                                           "with --images, the photos')")
    p.add_argument("--degree", type=int, default=3, help="terms per series stage (default 3)")
    p.add_argument("--outlier-ratio", type=float, default=2.0,
                   help="match outlier filter: distance to centroid / mean (default 2)")
    p.add_argument("--images", metavar="DIR", help="photos of the trigger and DIR/samples.csv")
    p.add_argument("--library", help="library YAML (with --images)")
    p.add_argument("--trigger", help="trigger id (default: the library's only trigger)")
    p.add_argument("--json", action="store_true", help="machine-readable output")
    p.set_defaults(func=run)


def samples_from_images(directory, library_path, trigger_id, outlier_ratio):
    """Sample dicts measured from photos listed in DIR/samples.csv; also the photos' width."""
    from ..geometry import PoseError, check_detection, thesis_measure
    from ..library import Library
    from ..matching import TriggerDetector, read_gray

    lib = Library.load(library_path)
    if trigger_id is None:
        if len(lib.triggers) != 1:
            raise InputError(f"{library_path}: several triggers; choose one with --trigger")
        trigger_id = next(iter(lib.triggers))
    if trigger_id not in lib.triggers:
        raise InputError(f"{library_path}: no trigger {trigger_id!r}")
    pattern = lib.triggers[trigger_id]
    detector = TriggerDetector([pattern])
    listing = os.path.join(directory, "samples.csv")
    try:
        with open(listing, newline="") as f:
            rows = list(csv.DictReader(f))
    except OSError as e:
        raise InputError(f"{listing}: cannot read: {e.strerror}") from None
    except (UnicodeDecodeError, csv.Error) as e:
        raise InputError(f"{listing}: not a CSV text file ({e})") from None
    samples, width = [], None
    for n, row in enumerate(rows, start=2):
        try:
            name = row["image"]
            dist = float(row["distance_m"]) if (row.get("distance_m") or "").strip() else math.nan
            ang = float(row["angle_deg"]) if (row.get("angle_deg") or "").strip() else math.nan
        except (KeyError, TypeError, ValueError):
            raise InputError(f"{listing}: line {n}: expected image, distance_m, angle_deg") \
                from None
        gray = read_gray(os.path.join(directory, name))
        width = gray.shape[1]
        found = detector.detect(gray)
        if not found:
            raise InputError(f"{listing}: line {n}: trigger not found in {name}")
        try:
            check_detection(found[0], pattern)
            m = thesis_measure(found[0], pattern, outlier_ratio)
        except PoseError as e:
            raise InputError(f"{listing}: line {n}: {name}: {e}") from None
        samples.append({"x_px": m["x_centre_px"], "p_cam_px": m["p_cam_px"],
                        "marker_m": m["p_fid_m"], "distance_m": dist, "angle_deg": ang})
    if not samples:
        raise InputError(f"{listing}: no samples")
    return samples, width


def run(args):
    if (args.samples is None) == (args.images is None):
        raise InputError("give either SAMPLES.csv or --images DIR")
    if args.degree < 1:
        raise InputError("--degree must be at least 1")
    if args.width < 2:
        raise InputError(f"--width: expected the image width in pixels, got {args.width}")
    if not args.outlier_ratio > 0 or not math.isfinite(args.outlier_ratio):
        raise InputError(f"--outlier-ratio: expected a positive number, got {args.outlier_ratio}")
    if args.images:
        if not args.library:
            raise InputError("--images needs --library (the trigger's picture and size)")
        samples, width = samples_from_images(args.images, args.library, args.trigger,
                                             args.outlier_ratio)
        source = args.images
    else:
        samples, width, source = calib.read_samples(args.samples), args.width, args.samples
    try:
        cal = calib.fit(samples, width, args.degree, args.outlier_ratio)
    except calib.CalibrationError as e:
        raise calib.CalibrationError(f"{source}: {e}") from None
    if args.json:
        print(json.dumps(cal.to_dict()))
    else:
        res = cal.residuals
        print(f"r = {cal.r:.3f}   (d = r * P_fid / (P_cam * cos theta), image width {width} px)")
        for side in ("right", "left"):
            coeffs = ", ".join(f"{c:+.6g}" for c in getattr(cal, side))
            print(f"theta {side:5s} of centre: [{coeffs}]  "
                  f"sigma {math.degrees(res[f'sigma_bearing_{side}']):.3f} deg")
        worst = 100 * res["max_relative_distance_error"]
        print(f"distance residual sigma {cal.sigma_distance * 1000:.1f} mm over "
              f"{res['distance_samples']} samples (max {worst:.2f} %); "
              f"{res['angle_samples']} angle samples")
    if args.output:
        try:
            cal.save(args.output, comment=f"thesis distance model fitted by `kidnap_recovery "
                                          f"calibrate` from {os.path.basename(source)}")
        except OSError as e:
            raise InputError(f"-o {args.output}: cannot write: {e.strerror}") from None
    return 0
