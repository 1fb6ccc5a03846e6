import importlib.resources

import snaphover as sh


def test_version_matches_metadata():
    from importlib.metadata import version

    assert sh.__version__ == version("snaphover")


def test_grass_texture_and_attribution_are_shipped():
    data = importlib.resources.files("snaphover") / "data"
    assert (data / "grass.png").is_file()
    assert "CC0" in (data / "ATTRIBUTION.md").read_text()
