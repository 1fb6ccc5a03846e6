import importlib.resources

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
                 "ExternalEstimate", "Scenario", "SimResult", "sweep", "RunSpec", "local_pool", "CONDITIONS"):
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
