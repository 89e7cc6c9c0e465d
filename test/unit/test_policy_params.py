"""The recovery's parameters: config/recovery.yaml read once for node and evaluation."""
import math

import pytest
import yaml

from kidnap_recovery.errors import InputError
from kidnap_recovery.policy.params import RECOVERY_PARAMS, RecoveryParams


def test_the_shipped_file():
    with open(RECOVERY_PARAMS) as f:
        data = yaml.safe_load(f)
    p = RecoveryParams.load()
    assert p.search.search_step == pytest.approx(math.radians(data["search_step_deg"]))
    assert p.search.attempts_per_view == data["attempts_per_view"]
    assert p.kidnap.verify_angle == pytest.approx(math.radians(data["verify_angle_deg"]))
    assert p.publish.min_confidence == data["min_confidence"] == 0.9
    assert p.health.require_map is data["require_map"] is True
    # every key of the file is read, and the defaults are the file's
    assert RecoveryParams.from_mapping(data, "f") == p == RecoveryParams()


@pytest.mark.parametrize("key, value, expected", [
    ("search_step_deg", "forty", "search_step_deg: expected a number, got 'forty'"),
    ("attempts_per_view", 1.5, "attempts_per_view: expected an integer"),
    ("attempts_per_view", 0, "attempts_per_view: expected at least 1"),
    ("kidnap_covariance", -1.0, "kidnap_covariance: expected at least 0"),
    ("require_map", "yes", "require_map: expected true or false"),
    ("pose_model", "magic", "pose_model: expected pnp | thesis"),
    ("verify_period", True, "verify_period: expected a number"),
    ("serch_step_deg", 40, "serch_step_deg: unknown parameter"),
    ("map_sigma", -0.01, "map_sigma: expected at least 0"),
    ("map_sigma", "one cell", "map_sigma: expected a number"),
])
def test_bad_values_name_file_and_key(tmp_path, key, value, expected):
    path = tmp_path / "recovery.yaml"
    path.write_text(yaml.safe_dump({key: value}))
    with pytest.raises(InputError) as e:
        RecoveryParams.load(str(path))
    assert str(e.value).startswith(f"{path}: {expected}")


def test_the_node_namespace_holds_other_keys():
    p = RecoveryParams.from_mapping({"library": {}, "search_step_deg": 30}, "/node",
                                    strict=False)
    assert p.search.search_step == pytest.approx(math.radians(30))
    with pytest.raises(InputError, match="^/node: attempts_per_view: expected an integer"):
        RecoveryParams.from_mapping({"attempts_per_view": "2"}, "/node", strict=False)


def test_not_a_mapping(tmp_path):
    path = tmp_path / "recovery.yaml"
    path.write_text("- 1\n")
    with pytest.raises(InputError, match="expected a mapping of parameters, got list"):
        RecoveryParams.load(str(path))


def test_the_maps_error_defaults_to_the_scan_matchers():
    # unset: the Recoverer's default (ScanMatcher.MAP_SIGMA_CELLS cells); given: passed on as is
    assert RecoveryParams().node.map_sigma is None
    p = RecoveryParams.from_mapping({"map_sigma": 0.02}, "/node", strict=False)
    assert p.node.map_sigma == 0.02
