"""`kidnap_recovery evaluate`: kidnap the simulated robot, recover, score against the truth."""
import argparse
import json
import math
import os
import sys

from ..errors import InputError
from .render import resolution_arg  # the same WxH video mode as `render --resolution`


class OutputError(InputError):
    pass


def add_parser(subparsers):
    from ..evaluation import CAMPAIGNS
    from ..evaluation.realistic import PARTS

    p = subparsers.add_parser(
        "evaluate", help="evaluation campaigns in the simulator (thesis §4.3)",
        description=__doc__ + " Writes DIR/summary.json, trials.csv, report.md and PNG plots; "
        "offline (no ROS master) and deterministic for a seed.")
    p.add_argument("--world", required=True, help="world file (config/<building>/world.yaml)")
    p.add_argument("--library", required=True, help="library file (config/<building>/library.yaml)")
    p.add_argument("--map", help="map_server YAML the robot localizes against (scan check, "
                                 "refinement, MCL) and kidnaps land in, e.g. the SLAM map "
                                 "`kidnap_recovery world` made the world from (default: the "
                                 "world's own map)")
    p.add_argument("--trials", required=True, type=_positive, help="kidnaps per campaign")
    p.add_argument("--seed", required=True, type=int, help="random seed")
    p.add_argument("--out", required=True, metavar="DIR", help="output directory")
    p.add_argument("--resolution", type=resolution_arg, metavar="WxH",
                   help="camera video mode (default: the world's camera, 1280x720)")
    p.add_argument("--pose-model", choices=("thesis", "pnp"), default="pnp",
                   help="pose from the trigger: PnP (default) or the thesis's distance/arc model")
    p.add_argument("--anywhere", action="store_true",
                   help="random/mcl: any free pose, the robot turning to search (default: facing "
                        "a trigger within the field of view)")
    p.add_argument("--campaign", nargs="+", choices=CAMPAIGNS, default=["random"],
                   help="campaigns to run, in order (default: random); the first scored one "
                        "gives the summary's top-level figures")
    p.add_argument("--profile", default="ideal",
                   help="ideal (the simulator as it is, default) or realistic (every part "
                        "below: config/evaluation_profiles.yaml, docs/evaluation.md)")
    p.add_argument("--perturb", type=_parts, metavar="PART[,PART]",
                   help=f"switch on exactly these parts ({', '.join(PARTS)}) instead of "
                        "--profile's")
    p.add_argument("--json", action="store_true", help="print the summary as JSON")
    p.set_defaults(func=run)


def _positive(text):
    try:
        n = int(text)
    except ValueError:
        n = 0
    if n < 1:
        raise argparse.ArgumentTypeError(f"expected a positive integer, got {text!r}")
    return n


def _positive_number(text):
    try:
        value = float(text)
    except ValueError:
        value = math.nan
    if not (math.isfinite(value) and value > 0):
        raise argparse.ArgumentTypeError(f"expected a positive number, got {text!r}")
    return value


def _parts(text):
    return [p.strip() for p in text.split(",") if p.strip()]


def run(args):
    from ..evaluation import evaluate
    from ..evaluation.realistic import Profile

    profile = Profile.named(args.profile, args.perturb)
    try:
        os.makedirs(args.out, exist_ok=True)
    except OSError as e:
        raise OutputError(f"{args.out}: cannot create the output directory ({e.strerror})") \
            from None
    summary = evaluate(args.world, args.library, args.trials, args.seed, args.out,
                       resolution=args.resolution, pose_model=args.pose_model,
                       anywhere=args.anywhere, campaigns=list(dict.fromkeys(args.campaign)),
                       map_path=args.map, profile=profile)
    for line in passed_over(summary):
        print(f"kidnap_recovery evaluate: {line}", file=sys.stderr)
    if args.json:
        print(json.dumps(summary, indent=2))
    else:
        print(one_line(summary, args.out))
    return 0


def passed_over(summary):
    """A line for each place no kidnap pose viewed (summary.json's
    settings.unviewable_places): its recognition is not in the figures."""
    return [f"passed over place {pid} ({why}): its recognition is not measured"
            for pid, why in summary["settings"].get("unviewable_places", {}).items()]


def one_line(summary, out):
    s = summary
    if s.get("recognition_rate") is None:
        m = s["mcl"]
        return (f"mcl: {m['counts']['true']}/{m['trials']} converged to the true pose, "
                f"{m['counts']['twin'] + m['counts']['wrong']} to a wrong one; {out}/report.md")
    pos = s["position_error_m"]["mean"]
    drives = "" if "drives" not in s else (
        f"recovered {s['recovery_rate']:.1%} (after driving on in "
        f"{s['drives']['recovered_after_driving']} of {s['drives']['trials_driven']}), ")
    return (f"{s['campaign']} ({s['settings']['profile']['name']}): {s['trials']} trials, "
            f"{drives}recognised {s['recognition_rate']:.1%}, "
            f"wrong place {s['wrong_place_rate']:.1%}, position error "
            f"{'–' if pos is None else f'{pos:.3f} m'} mean, latency p50 "
            f"{s['latency_s']['p50']:.3f} s; {out}/report.md")
