import importlib.resources

import numpy as np
import pytest

import snaphover as sh


def test_version_matches_metadata():
    from importlib.metadata import version

    assert sh.__version__ == version("snaphover")


def test_grass_texture_and_attribution_are_shipped():
    data = importlib.resources.files("snaphover") / "data"
    assert (data / "grass.png").is_file()
    assert "CC0" in (data / "ATTRIBUTION.md").read_text()


def test_the_public_api_is_exported_from_the_package():
    # What a user touches is importable from snaphover itself, never only from _core.
    for name in ("ClosedLoop", "ClosedLoopConfig", "FrameObservation", "Event", "EventKind", "HorizontalSource",
                 "HeightSource", "ScaleMode", "SnapshotLostAction", "VisionLostAction", "SnapshotTrigger",
                 "ExternalEstimate", "TelemetryTooLarge", "Scenario", "SimResult", "sweep", "RunSpec", "local_pool", "CONDITIONS"):
        assert name in sh.__all__ and getattr(sh, name) is not None, name
    for name in sh.__all__:
        assert hasattr(sh, name), name


def test_user_facing_text_does_not_reach_into_core():
    # README, docs and notebooks use the public names (tests may use _core for internals).
    import pathlib

    root = pathlib.Path(__file__).resolve().parent.parent
    files = [root / "README.md", *root.glob("docs/*.md"), *root.glob("notebooks/*.ipynb"),
             *root.glob("examples/*.py")]
    offenders = [str(f.relative_to(root)) for f in files if "sh._core" in f.read_text() or
                 "snaphover._core import" in f.read_text() or "from snaphover import _core" in f.read_text()]
    assert offenders == []


def _import_graph():
    """snaphover's modules and the snaphover modules each imports, at module level or inside
    functions (any import statement, read with ast)."""
    import ast
    import pathlib

    root = pathlib.Path(sh.__file__).resolve().parent
    modules = {}
    for path in root.rglob("*.py"):
        parts = path.relative_to(root.parent).with_suffix("").parts
        name = ".".join(parts[:-1] if parts[-1] == "__init__" else parts)
        modules[name] = path
    graph = {name: set() for name in modules}
    for name, path in modules.items():
        package = name if path.name == "__init__.py" else name.rsplit(".", 1)[0]
        for node in ast.walk(ast.parse(path.read_text())):
            targets = []
            if isinstance(node, ast.Import):
                targets = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom):
                base = node.module or ""
                if node.level:
                    up = package.split(".")[: len(package.split(".")) - node.level + 1]
                    base = ".".join(up + ([node.module] if node.module else []))
                subs = [f"{base}.{a.name}" for a in node.names]
                # "from . import x" imports the submodule x; "from .m import f" imports m.
                targets = subs if all(s in modules or s.endswith("._core") for s in subs) else [base]
            graph[name].update(t for t in targets if t in modules and t != name)
    return graph


def test_no_module_imports_one_that_imports_it_back():
    # Any cycle, however long (a depth-first search over the import statements): the library
    # never imports its command line, plotting never the sweeps that plot, and so on.
    graph = _import_graph()
    assert len(graph) > 20 and "snaphover.sweeps" in graph["snaphover.cli.sweep"]
    # The library never imports its command line.
    assert not [m for m, targets in graph.items() if not m.startswith("snaphover.cli")
                and any(t.startswith("snaphover.cli") for t in targets)]
    state: dict = {}

    def visit(node, path):
        state[node] = "open"
        for nxt in sorted(graph[node]):
            if state.get(nxt) == "open":
                raise AssertionError("import cycle: " + " -> ".join(path[path.index(nxt):] + [nxt]))
            if nxt not in state:
                visit(nxt, path + [nxt])
        state[node] = "done"

    for start in sorted(graph):
        if start not in state:
            visit(start, [start])


def test_test_imagery_lives_in_testing_and_the_old_names_warn():
    import pytest

    image = sh.testing.procedural_texture("pink", size=64, seed=3)
    with pytest.warns(DeprecationWarning, match="snaphover.testing.procedural_texture"):
        old = sh.vision.procedural_texture("pink", size=64, seed=3)
    assert (old == image).all()


def test_renamed_names_warn_and_still_work():
    import pytest

    with pytest.warns(DeprecationWarning, match="snaphover.vision.Translation"):
        old = sh.Shift
    assert old is sh.Translation
    with pytest.warns(DeprecationWarning, match="snaphover.vision.Translation"):
        assert sh.vision.Shift is sh.vision.Translation
    with pytest.raises(AttributeError):
        sh.NoSuchName  # noqa: B018 (the attribute access is the test)


def test_image_to_body_takes_focal_length_then_height_as_the_core_does():
    # (+columns, +rows) px at f = 100 px from h = 2 m: body (rows h / f, -cols h / f).
    assert sh.image_to_body(10.0, 5.0, 100.0, 2.0) == (0.1, -0.2)
    body = sh._core.image_to_body(np.array([[10.0, 5.0]]), focal_px=100.0, height=2.0)
    assert body.tolist() == [[0.1, -0.2]]


def test_event_kind_height_target_and_its_old_name():
    # The event sets the target; the reference (telemetry height_reference) moves to it.
    old = sh.EventKind.__members__["height_reference"]
    assert old == sh.EventKind.height_target and old.name == "height_target"


def test_no_method_is_patched_onto_a_bound_class():
    # Methods of the C++ types are defined in the bindings: a Python function found on a bound
    # class was patched onto it after import (it would be missing from the stubs).
    import inspect
    import types

    patched = []
    for name, cls in inspect.getmembers(sh._core, inspect.isclass):
        for attr, value in vars(cls).items():
            function = value.__func__ if isinstance(value, (staticmethod, classmethod)) else value
            if isinstance(function, types.FunctionType):
                patched.append(f"{name}.{attr}")
    assert patched == []


def test_ground_default_is_the_shipped_texture():
    ground = sh.Ground.default()
    assert ground.texture.shape == (512, 512) and ground.metres_per_texel == sh.Ground.DEFAULT_METRES_PER_TEXEL
    assert sh.Ground.default(0.004).metres_per_texel == 0.004


def test_i2a_mode_is_the_settings_word_and_iterate_warns():
    assert sh.I2A.accurate().params.mode == sh.I2AMode.accurate and sh.I2A().params.mode == sh.I2AMode.paper
    assert sh.I2A(mode="accurate").params.mode == sh.I2AMode.accurate
    with pytest.warns(DeprecationWarning, match="mode="):
        assert sh.I2A(iterate=True).params.mode == sh.I2AMode.accurate
    params = sh.I2AParams()
    with pytest.warns(DeprecationWarning, match="I2AParams.mode"):
        params.iterate = True
    assert params.mode == sh.I2AMode.accurate
    # Every field is the C++ struct's, and the keyword constructor takes each by name.
    assert set(sh.I2A_FIELDS) == {n for n in dir(params) if not n.startswith("_")} - {
        "iterate", "accurate", "paper", "validate", "min_image_size", "fields"}
    with pytest.raises(TypeError, match="unexpected setting"):
        sh.I2A(no_such_setting=1)
    with pytest.raises(ValueError, match="mode"):
        sh.I2A(mode="fast")


def test_state_fields_say_their_frame_and_the_old_names_warn():
    state = sh.Helicopter().trim_hover(height=1.5).state
    assert state.position_ned[2] == -1.5
    for old, new in (("position", "position_ned"), ("velocity", "velocity_body"), ("rates", "rates_body")):
        with pytest.warns(DeprecationWarning, match=f"HelicopterState.{new}"):
            assert (getattr(state, old) == getattr(state, new)).all()
    with pytest.warns(DeprecationWarning):
        state.position = np.array([1.0, 2.0, -3.0])
    assert state.position_ned.tolist() == [1.0, 2.0, -3.0]
