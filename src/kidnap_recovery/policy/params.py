"""The recovery's parameters: one dataclass per policy, read from config/recovery.yaml.

The recovery node reads them from its private parameters (which the launch file loads from
that file), the evaluation from the file itself: both through `RecoveryParams.from_mapping`,
so a campaign turns, retries and gives up as the node does. The defaults are the file's; a bad
value is an InputError naming the file (or parameter namespace) and the key.
"""
import math
import os
from dataclasses import dataclass, field, fields

from .. import yamlfile
from ..errors import InputError

# config/recovery.yaml in a checkout (or the catkin share, which keeps the same layout)
RECOVERY_PARAMS = os.path.normpath(os.path.join(os.path.dirname(__file__), "..", "..", "..",
                                                "config", "recovery.yaml"))


def _key(name, unit=None, kind=float, minimum=0.0, choices=None):
    """A parameter's file key, its conversion to the field's unit and what is valid."""
    return {"key": name, "unit": unit, "kind": kind, "minimum": minimum, "choices": choices}


@dataclass(frozen=True)
class KidnapParams:
    kidnap_covariance: float = field(default=1.0, metadata=_key("kidnap_covariance"))
    kidnap_scan_agreement: float = field(default=0.35, metadata=_key("kidnap_scan_agreement"))
    kidnap_scans: int = field(default=5, metadata=_key("kidnap_scans", kind=int, minimum=1))
    quiet_after_recovery: float = field(default=5.0, metadata=_key("quiet_after_recovery"))
    verify_period: float = field(default=2.0, metadata=_key("verify_period"))
    verify_idle_period: float = field(default=10.0, metadata=_key("verify_idle_period"))
    verify_distance: float = field(default=1.0, metadata=_key("verify_distance"))
    verify_angle: float = field(default=math.radians(15.0),
                                metadata=_key("verify_angle_deg", math.radians))
    verify_view_change: float = field(default=6.0, metadata=_key("verify_view_change"))


@dataclass(frozen=True)
class HealthParams:
    health_period: float = field(default=1.0, metadata=_key("health_period"))
    input_timeout: float = field(default=2.0, metadata=_key("input_timeout"))
    frame_timeout: float = field(default=3.0, metadata=_key("frame_timeout"))
    max_image_lag: float = field(default=1.0, metadata=_key("max_image_lag"))
    max_scan_offset: float = field(default=1.0, metadata=_key("max_scan_offset"))
    require_map: bool = field(default=True, metadata=_key("require_map", kind=bool))


@dataclass(frozen=True)
class SearchParams:
    search_step: float = field(default=math.radians(40.0),
                               metadata=_key("search_step_deg", math.radians, minimum=1e-3))
    search_speed: float = field(default=0.8, metadata=_key("search_speed", minimum=1e-3))
    settle_time: float = field(default=0.4, metadata=_key("settle_time"))
    attempts_per_view: int = field(default=3, metadata=_key("attempts_per_view", kind=int,
                                                            minimum=1))
    # s to stand still before another frame of a view whose trigger is seen but whose place is
    # not recognised: a person in front of an object walks on (a frame at once shows them again)
    retry_wait: float = field(default=1.0, metadata=_key("retry_wait"))
    # a trigger seen, no pose published after the view's frames: drive to its head-on view
    # (prediction.Standoff) this many times a recovery, unless already within the tolerance (m)
    approach_legs: int = field(default=1, metadata=_key("approach_legs", kind=int))
    approach_tolerance: float = field(default=1.0, metadata=_key("approach_tolerance"))
    # after a full turn with no usable view: drive a leg toward open space, by the laser alone
    # (policy/leg.py), and turn again; 0 legs: give up after the first turn, as the thesis
    drive_legs: int = field(default=3, metadata=_key("drive_legs", kind=int))
    drive_leg_length: float = field(default=2.0, metadata=_key("drive_leg_length", minimum=0.1))
    drive_min_leg: float = field(default=0.5, metadata=_key("drive_min_leg", minimum=0.05))
    drive_speed: float = field(default=0.25, metadata=_key("drive_speed", minimum=1e-3))


@dataclass(frozen=True)
class PublishParams:
    min_confidence: float = field(default=0.9, metadata=_key("min_confidence"))
    min_scan_agreement: float = field(default=0.6, metadata=_key("min_scan_agreement"))


@dataclass(frozen=True)
class NodeParams:
    """What is the node's alone: frames, the pose model, when it recovers on its own."""

    map_frame: str = field(default="map", metadata=_key("map_frame", kind=str))
    odom_frame: str = field(default="odom", metadata=_key("odom_frame", kind=str))
    base_frame: str = field(default="base_footprint", metadata=_key("base_frame", kind=str))
    pose_model: str = field(default="pnp", metadata=_key("pose_model", kind=str,
                                                         choices=("pnp", "thesis")))
    vote_threshold: object = field(default=None, metadata=_key("vote_threshold", kind="optional"))
    # m: the σ of where the map's walls are (ScanMatcher's map_sigma); None: a SLAM map's, a cell
    map_sigma: object = field(default=None, metadata=_key("map_sigma", kind="optional"))
    recover_on_start: bool = field(default=True, metadata=_key("recover_on_start", kind=bool))
    # a search that finds nothing: 4 full turns and 3 legs, about two minutes
    recover_timeout: float = field(default=180.0, metadata=_key("recover_timeout"))
    publish_tf: bool = field(default=False, metadata=_key("publish_tf", kind=bool))


@dataclass(frozen=True)
class ConvergeParams:
    """The localizer's refinement after a publication (policy/convergence.py)."""

    timeout: float = field(default=5.0, metadata=_key("converge_timeout"))  # 0: no refinement
    idle_timeout: float = field(default=2.0, metadata=_key("converge_idle_timeout"))
    window: int = field(default=5, metadata=_key("converge_window", kind=int, minimum=2))
    settle_distance: float = field(default=0.02, metadata=_key("converge_settle_distance"))
    settle_angle: float = field(default=math.radians(0.5),
                                metadata=_key("converge_settle_angle_deg", math.radians))
    max_covariance: float = field(default=0.05, metadata=_key("converge_max_covariance"))
    agree_distance: float = field(default=0.3, metadata=_key("converge_agree_distance"))
    agree_angle: float = field(default=math.radians(5.0),
                               metadata=_key("converge_agree_angle_deg", math.radians))


SECTIONS = {"node": NodeParams, "kidnap": KidnapParams, "health": HealthParams,
            "search": SearchParams, "publish": PublishParams, "converge": ConvergeParams}


@dataclass(frozen=True)
class RecoveryParams:
    node: NodeParams = NodeParams()
    kidnap: KidnapParams = KidnapParams()
    health: HealthParams = HealthParams()
    search: SearchParams = SearchParams()
    publish: PublishParams = PublishParams()
    converge: ConvergeParams = ConvergeParams()

    @classmethod
    def from_mapping(cls, data, source, strict=True):
        """The parameters in `data` (keys as in config/recovery.yaml), defaults for the rest.
        strict: an unknown key is an error (a file); the node's private namespace also holds
        its library and remappings, so it passes strict=False."""
        if not isinstance(data, dict):
            raise InputError(f"{source}: expected a mapping of parameters, got "
                             f"{yamlfile.kind(data)}")
        known = {f.metadata["key"] for c in SECTIONS.values() for f in fields(c)}
        unknown = sorted(str(k) for k in data if k not in known)
        if strict and unknown:
            raise InputError(f"{source}: {unknown[0]}: unknown parameter (expected one of: "
                             f"{', '.join(sorted(known))})")
        sections = {name: section(**{f.name: _value(data, f, source) for f in fields(section)
                                     if f.metadata["key"] in data})
                    for name, section in SECTIONS.items()}
        return cls(**sections)

    @classmethod
    def load(cls, path=RECOVERY_PARAMS):
        data = yamlfile.read(path, lambda message: InputError(f"{path}: {message}"))
        return cls.from_mapping(data, path)


def _value(data, f, source):
    meta = f.metadata
    key, kind, value = meta["key"], meta["kind"], data[meta["key"]]

    def bad(expected):
        return InputError(f"{source}: {key}: expected {expected}, got {yamlfile.shown(value)}")

    if kind is bool:
        if not isinstance(value, bool):
            raise bad("true or false")
        return value
    if kind is str:
        if not isinstance(value, str) or not value or (meta["choices"]
                                                        and value not in meta["choices"]):
            raise bad(" | ".join(meta["choices"]) if meta["choices"] else "a name")
        return value
    if kind == "optional" and value is None:
        return None
    if (not yamlfile.is_number(value) or not math.isfinite(value)
            or (kind is int and value != int(value))):
        raise bad("an integer" if kind is int else "a number")
    if value < meta["minimum"]:
        raise bad(f"at least {meta['minimum']:g}")
    value = int(value) if kind is int else float(value)
    return meta["unit"](value) if meta["unit"] else value
