"""`kidnap_recovery vote LIB REPORTS`: replay a match-then-vote from a list of object reports."""
import json

from .. import yamlfile
from ..errors import InputError
from ..library import Library
from ..voting import Report, match_then_vote
from ..yamlfile import shown


def add_parser(sub):
    p = sub.add_parser("vote", help="replay a vote from object reports")
    p.add_argument("library", help="library YAML file")
    p.add_argument("reports", help="YAML list of {object: ID, matched: true|false, confidence: R}"
                                   " in test order")
    p.add_argument("--trigger", help="the trigger seen (default: the library's only trigger)")
    p.add_argument("--threshold", type=float, help="weight the winner must reach (§3.2)")
    p.add_argument("--json", action="store_true", help="machine-readable output")
    p.set_defaults(func=replay)


def load_reports(path, lib):
    data = yamlfile.read(path, lambda message: InputError(f"{path}: {message}"))
    if not isinstance(data, list):
        raise InputError(f"{path}: expected a list of reports")
    reports = {}
    for i, item in enumerate(data):
        key = f"{path}: [{i}]"
        if not isinstance(item, dict) or set(item) != {"object", "matched", "confidence"}:
            raise InputError(f"{key}: expected {{object, matched, confidence}}")
        obj, matched, r = item["object"], item["matched"], item["confidence"]
        if not isinstance(obj, str) or obj not in lib.objects:
            raise InputError(f"{key}.object: unknown object {shown(obj)}")
        if obj in reports:
            raise InputError(f"{key}.object: '{obj}' reported twice")
        if not isinstance(matched, bool):
            raise InputError(f"{key}.matched: expected true or false, got {shown(matched)}")
        if isinstance(r, bool) or not isinstance(r, (int, float)) or not 0 <= r <= 1:
            raise InputError(f"{key}.confidence: expected a number in [0, 1], got {shown(r)}")
        reports[obj] = Report(obj, matched, float(r))
    return list(reports.values())


def replay(args):
    lib = Library.load(args.library, check_images=False)
    trigger = args.trigger or next(iter(lib.triggers))
    if trigger not in lib.triggers:
        raise InputError(f"--trigger: unknown trigger {trigger!r}")
    if args.threshold is not None and not 0 <= args.threshold <= 1:
        raise InputError(f"--threshold: expected a weight in [0, 1], got {args.threshold}")
    reports = load_reports(args.reports, lib)
    places = lib.branch(trigger)
    by_object = {r.object: r for r in reports}
    # The replay follows the reports' order; objects the branch does not hold are skipped.
    order = [r.object for r in reports if any(r.object in p.objects for p in places)]
    result = match_then_vote(places, order, by_object.__getitem__, args.threshold)
    if args.json:
        print(json.dumps(result.to_dict(), indent=2))
    else:
        ids = [p.id for p in places]
        print("object".ljust(20) + "report".ljust(14) + "".join(p.rjust(9) for p in ids))
        for s in result.steps:
            rep = f"{'match' if s.matched else 'fail'} {s.confidence:.2f}"
            print(s.object.ljust(20) + rep.ljust(14) + "".join(f"{s.weights[p]:9.4f}" for p in ids))
        if result.winner is None:
            print(f"no winner after {result.tested} object(s)")
        else:
            print(f"winner {result.winner}: weight {result.weight:.4f}, confidence "
                  f"{100 * result.confidence:.2f} %, {result.tested} object(s) tested"
                  f"{', stopped early' if result.stopped_early else ''}")
    return 0 if result.winner is not None else 1
