"""SimResult.load on damaged files raises ValueError naming the file.

Before: BadZipFile, EOFError, KeyError or JSONDecodeError, depending on the damage.
"""
from __future__ import annotations

import numpy as np
import pytest

from snaphover import scenarios
from snaphover.results import SimResult


@pytest.fixture(scope="module")
def saved(tmp_path_factory):
    path = tmp_path_factory.mktemp("result") / "run.npz"
    scenarios.get("snapshot-2d", seed=0, overrides={"duration": 0.2}).run().save(path)
    return path


def test_a_good_file_loads(saved):
    assert SimResult.load(saved).status == "ok"


@pytest.mark.parametrize("damage", ["truncate", "garbage", "missing_field", "bad_json"])
def test_a_damaged_file_raises_value_error_naming_it(saved, tmp_path, damage):
    bad = tmp_path / f"{damage}.npz"
    data = saved.read_bytes()
    if damage == "truncate":
        bad.write_bytes(data[: len(data) // 2])
    elif damage == "garbage":
        bad.write_bytes(b"not a zip file at all")
    elif damage == "missing_field":
        with np.load(saved) as npz:
            np.savez(bad, **{k: npz[k] for k in npz.files if k != "seed"})
    else:
        with np.load(saved) as npz:
            fields = {k: npz[k] for k in npz.files}
        fields["config_json"] = np.array("{not json")
        np.savez(bad, **fields)
    with pytest.raises(ValueError, match=str(bad.name)):
        SimResult.load(bad)


def test_a_missing_file_raises_file_not_found(tmp_path):
    with pytest.raises(FileNotFoundError, match="no result file"):
        SimResult.load(tmp_path / "nothing.npz")
