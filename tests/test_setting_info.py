"""The docs' table of settings (snaphover._setting_info) against the code: every field of the
config has its unit, range and meaning in one home, and every range the table states is the one
the validation keeps (a value beyond either end is refused; an end at inf, where the range admits
it, is accepted)."""
from __future__ import annotations

import math
import warnings

import numpy as np
import pytest

from snaphover import _core, _setting_info, scenarios, settings

ROWS = _setting_info.setting_rows()
BY_KEY = {r.key: r for r in ROWS}
#: Settings a range applies under: the probe sets these first.
PROBE_WITH = {"wind.airspeed_floor": {"wind.convection": "airspeed"}}


def test_every_field_has_one_entry_and_every_entry_a_field():
    config = scenarios.get("snapshot-2d").config
    seen = {(owner, name) for _, owner, name, _ in _setting_info.fields(config)}
    ranges = set(_core.HelicopterParams.ranges())
    for owner, name in seen:
        assert name in _setting_info.FIELDS.get(owner, {}) or (owner == "HelicopterParams" and name in ranges), \
            f"{owner}.{name} has no entry in _setting_info.FIELDS"
    structs = {type(v).__name__ for v in _structs(config)}
    for owner, entries in _setting_info.FIELDS.items():
        for name in entries:
            assert (owner, name) in seen or owner in structs and f"{name}" in _struct_names(config, owner), \
                f"FIELDS[{owner!r}][{name!r}] is no setting"
    assert set(_setting_info.STRUCTS) == structs - {"ClosedLoopConfig"}


def _structs(config):
    yield config
    for name in dir(config):
        if name.startswith("_"):
            continue
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", DeprecationWarning)
            value = getattr(config, name, None)
        if value is None or callable(value) or _setting_info._is_leaf(value):
            continue
        yield from _structs(value)


def _struct_names(config, owner):
    return {n for s in _structs(config) if type(s).__name__ == owner for n in dir(s)}


def test_a_meaning_comes_from_the_docstring_unless_it_says_only_the_unit():
    config = scenarios.get("snapshot-2d").config
    for key, owner, name, _ in _setting_info.fields(config):
        doc = _setting_info._docstring(type(_setting_info._parent(config, key)), name)
        declared = _setting_info.FIELDS.get(owner, {}).get(name, _setting_info.Info())
        unit = _setting_info.info(owner, name, doc).unit
        if _setting_info.only_unit(doc, unit):
            assert declared.meaning, f"{key}: its docstring {doc!r} says only the unit: FIELDS must give a meaning"
        else:
            assert not declared.meaning, f"{key}: both its docstring ({doc!r}) and FIELDS give a meaning"
        assert BY_KEY[key].meaning


def test_numbers_have_a_range():
    for row in ROWS:
        if row.kind in ("real", "integer") or row.kind.startswith("vector"):
            assert row.range, f"{row.key} has no range"


def _base():
    """snapshot-2d with a texture (the shipped one is loaded at build): its config validates."""
    s = scenarios.get("snapshot-2d")
    s.set("texture", np.random.default_rng(0).integers(0, 256, (64, 64), dtype=np.uint8))
    return s


def test_the_probes_start_from_a_valid_config():
    _base().config.validate()


def _refused(key, value):
    s = _base()
    for k, v in PROBE_WITH.get(key, {}).items():
        s.set(k, v)
    try:
        s.set(key, value)
        s.config.validate()
    except ValueError:
        return True
    return False


def _end(row, end):
    if isinstance(end, float):
        return end
    # another field's name: a sibling of the setting, or a key from the root
    s = scenarios.get("snapshot-2d")
    parent = _setting_info._parent(s.config, row.key)
    target = parent if hasattr(parent, end.split(".")[0]) else s.config
    for part in end.split("."):
        target = getattr(target, part)
    return float(target)


CASES = [r for r in ROWS if r.kind in ("real", "integer") and _setting_info.interval(r.range)]


@pytest.mark.parametrize("row", CASES, ids=[r.key for r in CASES])
def test_the_range_is_what_the_validation_keeps(row):
    span = _setting_info.interval(row.range)
    integer = row.kind == "integer"
    for end, closed, sign in ((span.low, span.low_closed, -1), (span.high, span.high_closed, +1)):
        value = _end(row, end)
        if math.isinf(value):
            if integer:
                continue
            if closed:
                assert not _refused(row.key, value), f"{row.key} = {value} refused, but the range admits it"
            else:
                assert _refused(row.key, value), f"{row.key} = {value} accepted, beyond {row.range}"
            continue
        if integer:
            beyond = int(value) + sign * (1 if closed else 0)
        else:
            beyond = value + sign * max(abs(value) * 1e-9, 1e-9) if closed else value
        assert _refused(row.key, beyond), f"{row.key} = {beyond!r} accepted, beyond {row.range}"


VECTORS = [r for r in ROWS if r.kind.startswith("vector") and r.range == "finite"]


@pytest.mark.parametrize("row", VECTORS, ids=[r.key for r in VECTORS])
def test_a_vector_must_be_finite(row):
    size = int(row.kind.split("(")[1].rstrip(")"))
    value = np.zeros(size)
    value[0] = math.inf
    assert _refused(row.key, value)


SAMPLES = {"seed": 3, "w20": 2.0, "mean_wind": [1.0, 0.0, 0.0], "alpha": 0.2, "beta": 0.2,
           "texture": np.zeros((64, 64), np.uint8), "resolution": 200, "fov_deg": 50.0, "i2a_mode": "paper",
           "flow.mode": "paper", "snapshot.mode": "accurate", "gains": {}, "conditions": "spec"}


def test_every_shortcut_is_listed_and_taken():
    assert set(settings._ALIASES) <= set(_setting_info.SHORTCUTS)
    assert set(SAMPLES) == set(_setting_info.SHORTCUTS)
    for key, value in SAMPLES.items():
        scenarios.get("snapshot-2d").set(key, value)
