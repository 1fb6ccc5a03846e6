"""The render backends: the same pictures from EGL and OSMesa, run-time selection, what each
reports, and clear errors for unknown names and backends that cannot start.

The geometry of each backend's images is checked by tests/test_render.py, which runs on every
backend of the build; here the GL backends are compared with each other (within 1 gray level,
mean absolute difference <= 0.05 on 20 random poses). The cpu backend against them:
tests/test_render_cpu.py.
"""
from __future__ import annotations

import glob
import math
import os
import subprocess
import sys

import numpy as np
import pytest

import snaphover as sh
from snaphover import _core

BUILT = list(_core.gl_backends_built())
CHOICES = ["auto", "cpu", "osmesa", "egl", "egl-gpu"]
both = pytest.mark.skipif(not {"osmesa", "egl"} <= set(BUILT), reason="needs both backends in the build")
egl = pytest.mark.skipif("egl" not in BUILT, reason="EGL not in this build")


def _python(code: str, **env) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-c", code], env=dict(os.environ, **env), capture_output=True, text=True,
                          timeout=120)


@both
def test_both_backends_give_the_same_pictures_on_20_random_poses():
    # Catches: a backend drawing with another orientation (the FBO's rows unreversed or its clip
    # y not un-negated gives a flipped image), a GL call resolved to a stub that does nothing
    # (black images), a different texture filtering. The bound is the issue's.
    camera = sh.Camera()
    ground = sh.Ground.default()
    renderers = {b: sh.Renderer(camera, ground, backend=b) for b in ("osmesa", "egl")}
    rng = np.random.default_rng(16)
    worst, means = 0, []
    for _ in range(20):
        h = rng.uniform(0.3, 3.0)
        position = (rng.uniform(-5, 5), rng.uniform(-5, 5), -h)
        euler = (rng.uniform(-0.4, 0.4), rng.uniform(-0.4, 0.4), rng.uniform(-math.pi, math.pi))
        a, b = (renderers[k].render(position, euler).astype(int) for k in ("osmesa", "egl"))
        assert a.std() > 5.0  # textured, not a blank image
        diff = np.abs(a - b)
        worst = max(worst, int(diff.max()))
        means.append(float(diff.mean()))
    assert worst <= 1
    assert np.mean(means) <= 0.05


@both
@pytest.mark.parametrize("tilt_deg", [45.0, 55.0, 63.0])
def test_both_backends_agree_at_steep_tilts(tilt_deg):
    # Catches: a difference in how the backends rasterise far, grazing views (the texture's
    # mipmap level changes fastest across the image there). Measured: identical pixels at
    # 23-63 deg. (The 2D paper-mode run without derotation whose hold differs between
    # the backends, 0.5720 vs 0.5735 m, first differs at t = 0.4 s at a 15 deg tilt, in 68 px
    # by 1 gray level: rounding, within the bound, amplified by that loop's limit cycle.)
    camera = sh.Camera()
    ground = sh.Ground.default()
    renderers = {b: sh.Renderer(camera, ground, backend=b) for b in ("osmesa", "egl")}
    rng = np.random.default_rng(int(tilt_deg))
    tilt = math.radians(tilt_deg)
    for _ in range(4):
        heading = rng.uniform(0, 2 * math.pi)
        position = (rng.uniform(-5, 5), rng.uniform(-5, 5), -rng.uniform(0.3, 3.0))
        euler = (tilt * math.cos(heading), tilt * math.sin(heading), rng.uniform(-math.pi, math.pi))
        a, b = (renderers[k].render(position, euler).astype(int) for k in ("osmesa", "egl"))
        assert a.std() > 5.0
        diff = np.abs(a - b)
        assert diff.max() <= 1 and diff.mean() <= 0.05


@pytest.mark.parametrize("backend", BUILT)
def test_renderer_and_gl_info_report_backend_vendor_renderer_version(backend):
    renderer = sh.Renderer(sh.Camera(32, 32), sh.Ground.default(), backend=backend)
    assert renderer.backend == backend
    assert f"backend='{backend}'" in repr(renderer)
    info = sh.gl_info(backend)
    assert set(info) == {"backend", "vendor", "renderer", "version"}
    assert info["backend"] == backend
    assert all(isinstance(v, str) and v for v in info.values())
    assert renderer.gl_info == info
    if backend == "cpu":
        assert info["vendor"] == "snaphover" and "1 thread" in info["renderer"]
        return
    # The fixed-function pipeline the renderer draws with needs GL >= 1.3 in a compatibility
    # context (the FBO of the EGL backend, 3.0).
    major, minor = (int(x) for x in info["version"].split()[0].split(".")[:2])
    assert (major, minor) >= (3, 0)


def test_auto_is_a_hardware_egl_device_where_there_is_one_else_cpu():
    # Catches: auto settling on llvmpipe (egl or osmesa) on a machine without a GPU, where the
    # cpu backend draws the same picture for a fraction of the CPU time.
    expected = "egl-gpu" if "egl-gpu" in sh.render.gl_backends() else "cpu"
    assert sh.gl_info("auto")["backend"] == expected
    assert sh.Renderer(sh.Camera(16, 16), sh.Ground.default(), backend="auto").backend == expected
    assert sh.Renderer(sh.Camera(16, 16), sh.Ground.default()).backend in (expected, os.environ.get("SNAPHOVER_GL"))


@pytest.mark.parametrize("backend", BUILT)
def test_snaphover_gl_chooses_the_default_backend(backend):
    code = ("import snaphover as sh\n"
            "print(sh.Renderer(sh.Camera(16, 16), sh.Ground.default()).backend, sh.gl_info()['backend'])")
    result = _python(code, SNAPHOVER_GL=backend)
    assert result.returncode == 0, result.stderr
    assert result.stdout.split() == [backend, backend]


def test_unknown_backend_names_are_refused_with_the_choices():
    ground = sh.Ground.default()
    for call in (lambda: sh.Renderer(sh.Camera(16, 16), ground, backend="vulkan"),
                 lambda: sh.gl_info("vulkan"),
                 lambda: sh.scenarios.get("snapshot-2d").set("render.backend", "vulkan")):
        with pytest.raises(ValueError) as error:
            call()
        assert "vulkan" in str(error.value)
        assert all(f"'{c}'" in str(error.value) for c in CHOICES)
    with pytest.raises(ValueError, match="backend must be a string"):
        sh.Renderer(sh.Camera(16, 16), ground, backend=3)
    config = _core.ClosedLoopConfig()
    config.render.backend = "OSMesa"  # names are exact: not accepted case-insensitively
    with pytest.raises(ValueError, match="render.backend must be one of"):
        config.validate()


def test_unknown_snaphover_gl_is_refused_by_name():
    # MUJOCO_GL accepts an unknown value silently; SNAPHOVER_GL must not.
    code = ("import snaphover as sh\n"
            "try:\n    sh.Renderer(sh.Camera(16, 16), sh.Ground.default())\n"
            "except ValueError as e:\n    print('ValueError:', e)\n"
            "try:\n    sh.scenarios.get('snapshot-2d', overrides={'duration': 0.1}).run()\n"
            "except ValueError as e:\n    print('ValueError:', e)\n")
    result = _python(code, SNAPHOVER_GL="opengl")
    assert result.returncode == 0, result.stderr
    lines = result.stdout.splitlines()
    assert len(lines) == 2
    for line in lines:
        assert line.startswith("ValueError: SNAPHOVER_GL must be one of") and "'opengl'" in line


@pytest.mark.parametrize("backend", BUILT)
def test_render_backend_setting_runs_the_closed_loop_on_that_backend_deterministically(backend):
    # Catches: the setting not reaching the camera stage (then the loop runs on the default),
    # and any nondeterminism of a backend (threads racing in the rasteriser, an uninitialised
    # framebuffer): the same seed twice gives the same telemetry, bit for bit, on each backend.
    runs = []
    for _ in range(2):
        scenario = sh.scenarios.get("snapshot-2d", seed=3, overrides={"duration": 4.0, "render.backend": backend})
        runs.append(scenario.run())
        assert scenario.loop.gl_info["backend"] == backend
        assert runs[-1].config["gl"]["backend"] == backend
        assert runs[-1].config["render"]["backend"] == backend
    a, b = runs
    assert a.status == b.status == "ok"
    assert sorted(a) == sorted(b)
    for name in a:
        np.testing.assert_array_equal(a[name], b[name], err_msg=name)


@egl
def test_egl_without_a_vendor_library_names_what_to_install():
    # glvnd finds no EGL vendor library (as on a machine without libegl-mesa0): egl says what to
    # install; auto falls back to the cpu backend.
    code = ("import snaphover as sh\n"
            "try:\n    sh.Renderer(sh.Camera(16, 16), sh.Ground.default(), backend='egl')\n"
            "except RuntimeError as e:\n    print('RuntimeError:', e)\n"
            "try:\n    print('auto:', sh.Renderer(sh.Camera(16, 16), sh.Ground.default()).backend)\n"
            "except RuntimeError as e:\n    print('auto RuntimeError:', e)\n")
    result = _python(code, __EGL_VENDOR_LIBRARY_FILENAMES="/nonexistent/egl_vendor.json", SNAPHOVER_GL="auto")
    assert result.returncode == 0, result.stderr
    first, second = result.stdout.splitlines()[:2]
    assert first.startswith("RuntimeError:") and "libegl-mesa0" in first and "osmesa" in first
    assert second == "auto: cpu"


@egl
@pytest.mark.skipif(bool(glob.glob("/dev/dri/renderD*")) or os.path.exists("/dev/nvidia0"),
                    reason="this machine may have a GPU")
def test_egl_gpu_without_a_gpu_says_so():
    with pytest.raises(RuntimeError, match="egl-gpu needs a GPU"):
        sh.Renderer(sh.Camera(16, 16), sh.Ground.default(), backend="egl-gpu")
    # ...and leaves the process able to render on the other backends.
    assert sh.Renderer(sh.Camera(16, 16), sh.Ground.default(), backend="egl").render((0, 0, -1), (0, 0, 0)).std() > 0

# A build without one backend (its refusal naming the package): tests/cpp/render_smoke.cpp, run by
# scripts/check_egl_only.sh in .ci/run.
