"""Inputs a model must refuse, each at once with a ValueError naming the field, the value and
the range: 3 values for a 4-channel command (``Helicopter.step([0, 0, 300])`` would zero the
tail thrust), a fractional step count (``h.run(2.5)``), a bool for a duration, 1e300 for mass,
rotor radius, gravity or air density (which would fail only later, in ``trim_hover``),
``lift_slope=1e300`` (a misleading "no hover thrust"), a camera fov of 1e-12 deg or 179.99 deg
(a black image).
"""
from __future__ import annotations

import math

import numpy as np
import pytest

import snaphover as sh
from snaphover import scenarios


# ---- physical parameters: plausible ranges, refused by name ---------------------------------
@pytest.mark.parametrize("field", ["mass", "rotor_radius", "gravity", "air_density", "lift_slope"])
def test_1e300_parameters_are_refused_by_name(field):
    with pytest.raises(ValueError, match=rf"{field} must be in \[.*\].*got 1e\+300"):
        sh.HelicopterParams(**{field: 1e300})
    p = sh.HelicopterParams()
    before = getattr(p, field)
    with pytest.raises(ValueError, match=field):
        setattr(p, field, 1e300)
    assert getattr(p, field) == before  # unchanged after the failed set


def test_every_stated_range_is_enforced_at_both_ends():
    # The published table (HelicopterParams.ranges(), stated in README) is what validation does.
    ranges = sh.HelicopterParams.ranges()
    assert {"mass", "rotor_radius", "gravity", "air_density", "lift_slope", "blades"} <= set(ranges)
    for name, (lo, hi, _unit) in ranges.items():
        above = hi + 1 if name == "blades" else hi * 10
        below = lo - 1 if lo <= 0 or name == "blades" else lo / 10
        for bad in (above, below):
            with pytest.raises(ValueError, match=name):
                sh.HelicopterParams(**{name: bad})


def test_the_shipped_vehicle_is_well_inside_every_range():
    p = sh.HelicopterParams()
    for name, (lo, hi, _unit) in sh.HelicopterParams.ranges().items():
        assert lo <= getattr(p, name) <= hi, name


def test_a_refused_set_names_the_field_and_leaves_the_parameters_unchanged():
    # The property setters are the core's HelicopterParams::set: the whole parameter set is
    # validated with the new value before it is committed.
    p = sh.HelicopterParams(mass=0.12)
    before = p.to_dict()
    refusals = [
        ("mass", -1.0, r"^mass must be positive"),
        ("blades", 0, r"^blades must be in \[1, 8\], got 0"),
        ("drivetrain", "bogus", r"^drivetrain must be 'dc_motor' or 'ideal'"),
        # Refused by another field's rule: the set field first, then that rule.
        ("rotor_speed_min", 700.0, r"^rotor_speed_min = 700 refused: rotor_speed_max must exceed"),
        ("motor_constant", 1.0, r"^motor_constant = 1 refused: battery_voltage .* must exceed the hover voltage"),
    ]
    for field, value, message in refusals:
        with pytest.raises(ValueError, match=message):
            setattr(p, field, value)
        assert p.to_dict() == before, field


def test_the_blades_range_is_the_core_s_table():
    lo, hi, unit = sh.HelicopterParams.ranges()["blades"]
    assert (lo, hi, unit) == (1, 8, "") and isinstance(lo, int) and isinstance(hi, int)
    for good in (lo, hi):
        assert sh.HelicopterParams(blades=good).blades == good
    for bad in (lo - 1, hi + 1):
        with pytest.raises(ValueError, match=rf"^blades must be in \[{lo}, {hi}\], got {bad}$"):
            sh.HelicopterParams(blades=bad)
        p = sh.HelicopterParams()
        with pytest.raises(ValueError, match="blades"):
            p.blades = bad
        assert p.blades == 2


# ---- camera field of view --------------------------------------------------------------------
@pytest.mark.parametrize("fov_deg", [1e-12, 0.5, 150.5, 179.99])
def test_a_fov_outside_1_to_150_deg_is_refused(fov_deg):
    with pytest.raises(ValueError, match=r"fov must be in .*1 to 150 deg.*got"):
        sh.Camera(fov=math.radians(fov_deg))
    with pytest.raises(ValueError, match="camera_fov"):
        scenarios.snapshot_2d(duration=0.1, fov_deg=fov_deg).build()


def test_the_ends_of_the_fov_range_render():
    for fov in (sh.Camera.MIN_FOV, sh.Camera.MAX_FOV):
        assert sh.Camera(fov=fov).fov == fov
    assert sh.Camera.MIN_FOV == pytest.approx(math.radians(1.0)) and sh.Camera.MAX_FOV == pytest.approx(math.radians(150.0))
    # 150 deg renders the ground, not black: a wide (mipmapped) view averages the texture, so its
    # mean gray is the texture's.
    ground = sh.Ground.default()
    texture = np.asarray(ground.texture, dtype=float)
    gray = texture.mean(axis=2) if texture.ndim == 3 else texture
    image = sh.Renderer(sh.Camera(64, 64, fov=sh.Camera.MAX_FOV), ground).render((0, 0, -1.0), (0, 0, 0))
    assert abs(image.mean() - gray.mean()) < 5


# ---- commands and counts ---------------------------------------------------------------------
@pytest.fixture
def hovering():
    h = sh.Helicopter()
    h.reset(h.trim_hover())
    return h


@pytest.mark.parametrize("command", [[0, 0, 300], [0, 0, 300, 0, 0], [[0, 0, 300, 0]], "fast"])
def test_step_takes_exactly_four_values(hovering, command):
    before = hovering.record()
    with pytest.raises(ValueError, match="controls"):
        hovering.step(command)
    np.testing.assert_array_equal(hovering.record(), before)  # nothing stepped


@pytest.mark.parametrize("n", [2.5, 2.0, True, "3", None])
def test_step_counts_are_integers(hovering, n):
    with pytest.raises(ValueError, match="n must be"):
        hovering.run(n)
    with pytest.raises(ValueError, match="n must be"):
        hovering.advance(n)
    assert hovering.steps == 0


def test_numpy_integer_counts_are_counts(hovering):
    assert len(hovering.run(np.int64(3))) == 4 and hovering.advance(np.int32(2)) == 2


@pytest.mark.parametrize("n", [2.5, True, -1, 2**63])
def test_gust_sample_counts_are_counts_too(n):
    # one home for counts (_checks.count): the Dryden samples take what Helicopter.run takes
    with pytest.raises(ValueError, match="n must be"):
        sh.Dryden(w20=5.0, seed=0).sample(n, dt=0.01)


@pytest.mark.parametrize("seed", [True, 1.0, -1, 2**64, "x"])
def test_gust_seeds_are_checked_like_scenario_seeds(seed):
    with pytest.raises(ValueError, match="seed must be"):
        sh.Dryden(w20=5.0, seed=seed)
    with pytest.raises(ValueError, match="seed must be"):
        sh.settings.check_seed(seed)


# ---- Scenario.set: a bool is not a number, a float is not a count ------------------------------
@pytest.mark.parametrize("key, value, words", [
    ("duration", True, "duration must be a number, got True"),
    ("wind.w20", False, "wind.w20 must be a number"),
    ("fov_deg", True, "fov_deg must be a number"),
    ("duration", 10**400, "duration must be a finite number"),
    ("flow.patch", 64.5, "flow.patch must be an integer, got 64.5"),
    ("flow.patch", 64.0, "flow.patch must be an integer"),
    ("camera_width", True, "camera_width must be an integer"),
    ("resolution", 200.5, "resolution must be an integer"),
    ("wind_enabled", 2, "wind_enabled must be true or false"),
    ("wind_enabled", "yes", "wind_enabled must be true or false"),
])
def test_settings_refuse_values_of_the_wrong_kind(key, value, words):
    s = scenarios.snapshot_2d()
    before = s.settings()
    with pytest.raises(ValueError, match=words):
        s.set(key, value)
    assert s.settings() == before


def test_settings_take_values_of_the_right_kind():
    s = scenarios.snapshot_2d().set("duration", 5).set("flow.patch", np.int64(48)).set("wind_enabled", 0)
    assert s.config.duration == 5.0 and s.config.flow.patch == 48 and s.config.wind_enabled is False
    s.set("resolution", 200).set("fov_deg", 50)
    assert s.config.camera_width == 200 and s.config.camera_fov == pytest.approx(math.radians(50))
