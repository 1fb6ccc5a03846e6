"""Property tests over the public API, with hypothesis.

Whatever the input (constructors, settings, images, commands): no crash, no hang, and either a
result that passes its own validation or a ValueError / TypeError with a message. Each test has a
fixed seed (derandomize), a bounded number of examples and a deadline, so the run is the same
every time and takes well under a minute; a watchdog ends the process with a traceback if an
example hangs. Every bug these found is fixed where the value lives (C++), with the input kept
as an explicit example. The bad inputs of tests/test_input_ranges.py (physical ranges, counts, command shapes) are
in the properties too, there as named cases.

The same file runs under AddressSanitizer and UndefinedBehaviorSanitizer (scripts/sanitize.sh):
there every input also goes through the instrumented C++.
"""
from __future__ import annotations

import faulthandler
import math
from datetime import timedelta

import numpy as np
import pytest

hypothesis = pytest.importorskip("hypothesis")
from hypothesis import HealthCheck, example, given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402

import snaphover as sh  # noqa: E402
from snaphover import scenarios  # noqa: E402

WATCHDOG_S = 300  # a whole test past this is a hang: the process dies with every thread's traceback

PROPERTY = settings(derandomize=True, deadline=timedelta(seconds=20), database=None,
                    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])


@pytest.fixture(autouse=True)
def watchdog():
    faulthandler.dump_traceback_later(WATCHDOG_S, exit=True)
    yield
    faulthandler.cancel_dump_traceback_later()


def refused(exc: BaseException) -> None:
    """A refusal must say what is wrong."""
    assert isinstance(exc, (ValueError, TypeError)), repr(exc)
    assert str(exc).strip(), f"{type(exc).__name__} without a message"


# ---- values ---------------------------------------------------------------------------------
special_floats = st.sampled_from([0.0, -0.0, 1.0, -1.0, 0.5, 1e-300, 5e-324, 1e300, -1e300, 2.0**31, 2.0**63,
                                  2.0**64, float("nan"), float("inf"), -float("inf"), 1e9, -1e9])
floats = st.one_of(special_floats, st.floats(allow_nan=True, allow_infinity=True))
ints = st.one_of(st.sampled_from([0, 1, -1, 2**31 - 1, 2**31, -2**31, 2**63, 2**64, -2**64, 10**30]),
                 st.integers(-10**6, 10**6))
scalars = st.one_of(floats, ints, st.booleans(), st.none(), st.text(max_size=6))
values = st.one_of(scalars, st.lists(st.one_of(floats, ints), max_size=5))


# ---- constructors ---------------------------------------------------------------------------
PARAM_FIELDS = sorted(n for n in dir(sh.HelicopterParams()) if not n.startswith("_")
                      and not callable(getattr(sh.HelicopterParams(), n)))


@settings(PROPERTY, max_examples=150)
@given(field=st.sampled_from(PARAM_FIELDS), value=values)
def test_helicopter_params_any_field_any_value(field, value):
    p = sh.HelicopterParams()
    try:
        setattr(p, field, value)
        p.validate()
        h = sh.Helicopter(p)
    except (ValueError, TypeError) as e:
        refused(e)
        return
    # accepted: the helicopter is usable and says when its state stops being finite
    assert isinstance(h.step(sh.Controls()), bool)
    assert np.isfinite(h.params.mass)


@settings(PROPERTY, max_examples=120)
@given(width=st.one_of(ints, floats), height=st.one_of(ints, floats), fov=st.one_of(floats, ints),
       offset=st.one_of(st.lists(floats, max_size=4), scalars), euler=st.one_of(st.lists(floats, max_size=4), scalars))
def test_camera_any_arguments(width, height, fov, offset, euler):
    try:
        cam = sh.Camera(width, height, fov, offset, euler)
    except (ValueError, TypeError) as e:
        refused(e)
        return
    assert cam.width >= 1 and cam.height >= 1
    assert math.isfinite(cam.focal_px) and cam.focal_px > 0


_RENDERERS = {}


def renderer_for(size, fov):
    """A few renderers, made once (each costs a GL context and a texture upload)."""
    key = (size, fov)
    if key not in _RENDERERS:
        _RENDERERS[key] = sh.Renderer(sh.Camera(size, size, fov), sh.Ground.default())
    return _RENDERERS[key]


@settings(PROPERTY, max_examples=40)
@given(size=st.sampled_from([1, 48]), fov=st.sampled_from([0.05, 2.5]),
       position=st.lists(floats, min_size=3, max_size=3), euler=st.lists(floats, min_size=3, max_size=3))
def test_renderer_any_pose(size, fov, position, euler):
    renderer = renderer_for(size, fov)
    try:
        image = renderer.render(position, euler)
    except (ValueError, TypeError) as e:
        refused(e)
        return
    assert image.shape == (size, size) and image.dtype == np.uint8


I2A_INT_FIELDS = ["prefilter", "patch", "shift", "grid", "levels", "search_radius", "finest_level",
                  "max_iterations", "refine_shift", "row_stride", "fine_prefilter"]
I2A_FLOAT_FIELDS = ["tolerance", "min_gradient", "min_eigen_ratio"]
_PAIR = None


def image_pair():
    """A 96 x 96 textured pair shifted by (2, 1) px."""
    global _PAIR
    if _PAIR is None:
        t = sh.testing.procedural_texture("pink", size=128, seed=5).astype(np.uint8)
        _PAIR = (t[10:106, 10:106], t[11:107, 8:104])
    return _PAIR


def check_shift(shift):
    if shift.valid:
        assert math.isfinite(shift.dx) and math.isfinite(shift.dy)
    else:
        assert math.isnan(shift.dx) and math.isnan(shift.dy)


@settings(PROPERTY, max_examples=150)
@given(accurate=st.booleans(),
       changes=st.dictionaries(st.sampled_from(I2A_INT_FIELDS + I2A_FLOAT_FIELDS), st.one_of(ints, floats),
                               min_size=1, max_size=3))
@example(accurate=True, changes={"prefilter": 4, "fine_prefilter": 3, "levels": 1})
@example(accurate=False, changes={"prefilter": float("inf")})  # was OverflowError
@example(accurate=True, changes={"search_radius": 2**40})  # was a pybind11 TypeError
@example(accurate=True, changes={"tolerance": "0.1"})  # was "could not convert string to float"
def test_i2a_any_settings_then_a_measurement(accurate, changes):
    try:
        i2a = (sh.I2A.accurate if accurate else sh.I2A.paper)(**changes)
    except (ValueError, TypeError, OverflowError) as e:
        if isinstance(e, OverflowError):
            pytest.fail(f"OverflowError instead of ValueError for {changes}: {e}")
        refused(e)
        return
    ref, cur = image_pair()
    try:
        shift = i2a.translation(ref, cur)
    except ValueError as e:  # the images are smaller than these settings need
        refused(e)
        assert "image" in str(e) or "size" in str(e) or "small" in str(e), str(e)
        return
    check_shift(shift)
    field = i2a.flow_field(ref, cur)
    assert field.u.shape == field.valid.shape
    assert np.all(np.isfinite(field.u[field.valid])) and np.all(np.isnan(field.u[~field.valid]))


dtypes = st.sampled_from([np.uint8, np.int8, np.int16, np.int64, np.uint16, np.float16, np.float32, np.float64,
                          np.bool_, np.complex64, object])
shapes = st.one_of(st.lists(st.integers(0, 200), min_size=0, max_size=3).map(tuple),
                   st.sampled_from([(0, 0), (1, 1), (1, 5000), (5000, 1), (64, 64), (96, 96), (33, 47), (2, 96, 96)]))
fills = st.sampled_from(["texture", "zero", "nan", "inf", "huge", "negative", "noise"])


def make_image(shape, dtype, fill, seed=0):
    rng = np.random.default_rng(seed)
    n = int(np.prod(shape)) if len(shape) else 1
    if fill == "texture" and len(shape) == 2 and shape[0] <= 128 and shape[1] <= 128:
        base = sh.testing.procedural_texture("pink", size=128, seed=seed)[:shape[0], :shape[1]]
    else:
        base = rng.uniform(0, 255, size=n).reshape(shape) if n else np.zeros(shape)
    special = {"zero": 0.0, "nan": np.nan, "inf": np.inf, "huge": 1e300, "negative": -1e3}
    if fill in special and n:
        base = np.array(base, dtype=float)
        base.flat[:: max(1, n // 7)] = special[fill]
    with np.errstate(all="ignore"):
        try:
            return np.asarray(base).astype(dtype)
        except (ValueError, OverflowError):
            return np.asarray(base)


@settings(PROPERTY, max_examples=150)
@given(shape=shapes, dtype=dtypes, fill=fills, accurate=st.booleans(), second_shape=st.booleans())
@example(shape=(96, 96), dtype=np.float64, fill="nan", accurate=True, second_shape=False)
@example(shape=(96, 96), dtype=np.float32, fill="inf", accurate=False, second_shape=False)
@example(shape=(96, 96), dtype=np.float64, fill="huge", accurate=True, second_shape=False)
def test_i2a_and_snapshot_any_image(shape, dtype, fill, accurate, second_shape):
    i2a = sh.I2A.accurate() if accurate else sh.I2A(prefilter=8, patch=32, shift=8, grid=4)
    image = make_image(shape, dtype, fill)
    reference = make_image((96, 96), np.uint8, "texture", seed=1) if second_shape else image
    for measure in (i2a.translation, i2a.similarity, i2a.flow_field):
        try:
            out = measure(reference, image)
        except (ValueError, TypeError) as e:
            refused(e)
            continue
        if isinstance(out, sh.Translation):
            check_shift(out)
        elif isinstance(out, sh.Similarity):
            if out.valid:
                assert all(math.isfinite(v) for v in (out.dx, out.dy, out.scale, out.rotation))
        else:
            assert np.all(np.isfinite(out.u[out.valid]))
    snap = sh.Snapshot(i2a)
    try:
        snap.capture(reference)
        shift = snap.displacement(image)
    except (ValueError, TypeError) as e:
        refused(e)
        return
    check_shift(shift)
    assert snap.lost == (not shift.valid)


# ---- settings -------------------------------------------------------------------------------
def flat_keys(d, prefix=""):
    out = []
    for k, v in d.items():
        if isinstance(v, dict):
            out += flat_keys(v, prefix + k + ".")
        else:
            out.append(prefix + k)
    return out


_BASE = scenarios.get("snapshot-2d", seed=1)
SETTING_KEYS = sorted(set(k for k in flat_keys(_BASE.settings()) if k not in ("scenario",))
                      | {"seed", "w20", "alpha", "beta", "mean_wind", "texture", "resolution", "fov_deg",
                         "i2a_mode", "flow.mode", "snapshot.mode", "gains", "no.such.key"})


def check_built_config(c):
    assert 1 <= c.total_frames <= 86400 * 1000
    assert c.steps_per_frame >= 1


@settings(PROPERTY, max_examples=400)
@given(key=st.sampled_from(SETTING_KEYS), value=values)
@example(key="duration", value=float("nan"))
@example(key="frame_rate", value=2.0**64)
@example(key="flow.search_radius", value=2**31 - 1)
@example(key="steps_per_frame", value=0.0)  # was AttributeError (a read-only, derived setting)
@example(key="resolution", value=float("inf"))  # was OverflowError
@example(key="resolution", value="abc")
def test_scenario_set_any_key_any_value(key, value):
    s = _BASE.copy()
    try:
        s.set(key, value)
        s.config.validate()
    except (ValueError, TypeError) as e:
        refused(e)
        return
    except FileNotFoundError as e:  # gains given as a path that is not there: says which
        assert key == "gains" and str(value) in str(e)
        return
    check_built_config(s.config)
    s.settings()  # the settings of an accepted value can be written back


# The loop is built once per test (a few tenths of a second) and stepped between commands.
_LOOP = {}


def external_loop():
    loop = _LOOP.get("loop")
    if loop is None or loop.finished:
        s = scenarios.get("snapshot-2d", seed=1)
        s.update({"duration": 30.0, "camera_enabled": False, "horizontal_source": "external",
                  "height_source": "external", "vision_lost_action": "continue"})
        loop = _LOOP["loop"] = s.build()
    return loop


vectors2 = st.one_of(st.none(), st.lists(st.one_of(floats, ints), max_size=3), scalars)


@settings(PROPERTY, max_examples=120)
@given(command=st.sampled_from(["set_estimate", "set_controls", "set_attitude_command"]),
       a=st.one_of(vectors2, floats), b=st.one_of(vectors2, floats), c=st.one_of(floats, st.none(), ints),
       d=st.one_of(floats, st.none(), ints))
def test_closed_loop_commands_any_values(command, a, b, c, d):
    loop = external_loop()
    before = loop.external_estimate
    try:
        if command == "set_estimate":
            loop.set_estimate(position_ne=a, velocity_ne=b, height=c, climb_rate=d)
        elif command == "set_controls":
            loop.set_controls(a, b, c, d)
        else:
            loop.set_attitude_command(a, b, c, d)
    except (ValueError, TypeError) as e:
        refused(e)
        after = loop.external_estimate  # a refused command changes nothing
        assert np.array_equal(np.asarray(after.position_ne), np.asarray(before.position_ne), equal_nan=True)
        return
    obs = loop.step_frame()  # the next frame uses it: runs, or stops with a readable status
    assert obs.status == "running" or loop.diverged or loop.finished, obs.status
    if loop.diverged:
        assert loop.status and loop.status != "running"
    loop.clear_controls()
    loop.clear_attitude_command()


control_rows = st.one_of(
    st.lists(st.one_of(floats, ints), min_size=0, max_size=6),
    st.tuples(st.integers(0, 4), st.integers(0, 6)).map(lambda s: np.full(s, 0.01)),
    scalars)


@settings(PROPERTY, max_examples=150)
@given(controls=control_rows, wind=st.one_of(st.lists(floats, max_size=4), scalars),
       n=st.one_of(st.integers(-3, 40), st.sampled_from([2**31, -2**31, 10**20])), use_run=st.booleans())
def test_helicopter_step_and_run_any_inputs(controls, wind, n, use_run):
    h = sh.Helicopter()
    trim = h.trim_hover()
    h.reset(trim)
    try:
        if use_run:
            out = h.run(n, controls, wind)
        else:
            out = h.step(controls, wind)
    except (ValueError, TypeError) as e:
        refused(e)
        np.testing.assert_array_equal(h.record(), _trim_record(trim))  # a refused input changes nothing
        return
    if use_run:
        assert 0 <= len(out) - 1 <= n
    else:
        assert isinstance(out, bool)
        assert out == bool(np.isfinite(h.record()).all())


def _trim_record(trim):
    h = sh.Helicopter()
    h.reset(trim)
    return h.record()


@pytest.mark.parametrize("prefilter", [2901, 2902, 3000])
def test_regression_a_large_prefilter_box_sum_does_not_wrap(prefilter):
    # Found looking for what the properties' small images cannot reach: a uint8 box sum of
    # 255 n^2 wrapped int32 from n = 2902 (a white image's mean came out -255). The mean of a
    # constant image is that constant, whatever the box.
    i2a = sh.I2A(prefilter=prefilter, patch=8, shift=4, grid=1)
    level = i2a.prepare(np.full((prefilter + 20, prefilter + 20), 255, np.uint8)).level(0)
    np.testing.assert_allclose(level, 255.0, rtol=1e-6)
