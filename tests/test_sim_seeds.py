"""Seeds: unsigned 64-bit, checked, and the component seeds derived by a mix.

Before: seed -1 and seeds >= 2^64 gave a pybind11 traceback, and the IMU seed seed + 1_000_003
could never work near 2^64.
"""
from __future__ import annotations

import pytest

from snaphover import scenarios
from snaphover.settings import MAX_SEED, check_seed, derived_seed


@pytest.mark.parametrize("bad", [-1, 2**64, 1.5, True, "x", None])
def test_bad_seeds_are_refused_by_name(bad):
    with pytest.raises(ValueError, match="seed"):
        scenarios.get("snapshot-2d", seed=bad)


def test_the_largest_seeds_build_and_get_their_own_imu_streams():
    for seed in (0, 1, MAX_SEED - 1, MAX_SEED):
        loop = scenarios.get("snapshot-2d", seed=seed, overrides={"duration": 0.04}).build()
        assert loop.config.wind.seed == seed
        assert loop.config.imu.seed == derived_seed(seed, 1)
    # distinct for neighbouring seeds and different from the wind's seed
    imu = {derived_seed(s, 1) for s in range(1000)}
    assert len(imu) == 1000 and not imu & set(range(1000))
    assert check_seed("42") == 42
