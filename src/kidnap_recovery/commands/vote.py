"""`kidnap_recovery vote LIB REPORTS`: replay a match-then-vote from a list of object reports.

Two verdicts: the thesis's vote alone (§3.2: the objects in the reports' order, stopping as soon
as one place leads alone), then what the recognizer makes of it: a winner under the minimum place
confidence is no recognition, and the confirmation votes on the winner's objects the early stop
left untested, taking their reports from the file (recognition.py). Exit 0 when the recognizer
would recognise the place, 1 when not (whatever the thesis's vote alone says), 2 on bad input.
"""
import json

from .. import yamlfile
from ..errors import InputError
from ..library import Library
from ..recognition import MIN_CONFIDENCE, Recognizer
from ..voting import Report, match_then_vote
from ..yamlfile import shown


def add_parser(sub):
    p = sub.add_parser("vote", help="replay a vote from object reports")
    p.add_argument("library", help="library YAML file")
    p.add_argument("reports", help="YAML list of {object: ID, matched: true|false, confidence: R}"
                                   " in test order")
    p.add_argument("--trigger", help="the trigger seen (default: the library's only trigger)")
    p.add_argument("--threshold", type=float, help="weight the winner must reach (§3.2)")
    p.add_argument("--min-confidence", type=float, default=MIN_CONFIDENCE, metavar="C",
                   help="the recognizer's minimum place confidence (default "
                        f"{MIN_CONFIDENCE:g}, as the recovery)")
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


def recognizer_verdict(lib, places, vote, by_object, min_confidence):
    """What the recognizer makes of the thesis's vote: {place, why, confirmations, missing}."""
    out = {"min_confidence": min_confidence, "place": None, "confirmations": [], "missing": []}
    if vote.winner is None:
        return dict(out, why="no place leads the vote")
    if vote.confidence < min_confidence:
        return dict(out, why=f"{vote.winner}'s confidence {vote.confidence:.2%} is under "
                             f"{min_confidence:.0%}")
    tested = {r.object for r in vote.reports}
    untested = [o for o in lib.places[vote.winner].objects if o not in tested]
    out["missing"] = [o for o in untested if o not in by_object]
    confirmations = [by_object[o] for o in untested if o in by_object]
    out["confirmations"] = [{"object": r.object, "matched": r.matched,
                             "confidence": r.confidence} for r in confirmations]
    if out["missing"]:
        return dict(out, why=f"no report for {', '.join(out['missing'])}: "
                             f"{vote.winner} cannot be confirmed")
    if not Recognizer.confirmed(places, vote, confirmations):
        return dict(out, why=f"{vote.winner} lost its lead on confirmation")
    return dict(out, place=vote.winner, why=f"{vote.winner} confirmed")


def replay(args):
    lib = Library.load(args.library, check_images=False)
    trigger = args.trigger or next(iter(lib.triggers))
    if trigger not in lib.triggers:
        raise InputError(f"--trigger: unknown trigger {trigger!r}")
    if args.threshold is not None and not 0 <= args.threshold <= 1:
        raise InputError(f"--threshold: expected a weight in [0, 1], got {args.threshold}")
    if not 0 <= args.min_confidence <= 1:
        raise InputError(f"--min-confidence: expected a confidence in [0, 1], got "
                         f"{args.min_confidence}")
    reports = load_reports(args.reports, lib)
    places = lib.branch(trigger)
    by_object = {r.object: r for r in reports}
    # The replay follows the reports' order; objects the branch does not hold are skipped.
    order = [r.object for r in reports if any(r.object in p.objects for p in places)]
    result = match_then_vote(places, order, by_object.__getitem__, args.threshold)
    verdict = recognizer_verdict(lib, places, result, by_object, args.min_confidence)
    if args.json:
        print(json.dumps(dict(result.to_dict(), recognizer=verdict), indent=2))
    else:
        print("the thesis's vote (§3.2), replayed in the reports' order:")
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
        print(f"the recognizer (minimum confidence {args.min_confidence:.0%}, then the "
              "confirmation on the winner's untested objects):")
        for r in verdict["confirmations"]:
            print(f"  confirm {r['object'].ljust(20)}{'match' if r['matched'] else 'fail'} "
                  f"{r['confidence']:.2f}")
        print(("place " if verdict["place"] else "not recognised: ") + verdict["why"])
    return 0 if verdict["place"] is not None else 1
