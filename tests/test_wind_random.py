"""The core's random generator (common/random.hpp) against an independent pure-Python
implementation of splitmix64 seeding + xoshiro256** (Blackman and Vigna), so the stream is the
published algorithm's and hence the same on every platform."""
from __future__ import annotations

import math

import numpy as np
import pytest
from scipy import stats

import snaphover as sh
from snaphover import _core

MASK = (1 << 64) - 1


def _splitmix64(state):
    state = (state + 0x9E3779B97F4A7C15) & MASK
    z = state
    z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & MASK
    z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & MASK
    return state, z ^ (z >> 31)


def _rotl(x, k):
    return ((x << k) | (x >> (64 - k))) & MASK


class ReferenceXoshiro:
    def __init__(self, seed):
        self.s = []
        sm = seed
        for _ in range(4):
            sm, z = _splitmix64(sm)
            self.s.append(z)

    def next(self):
        s = self.s
        result = (_rotl((s[1] * 5) & MASK, 7) * 9) & MASK
        t = (s[1] << 17) & MASK
        s[2] ^= s[0]
        s[3] ^= s[1]
        s[1] ^= s[2]
        s[0] ^= s[3]
        s[2] ^= t
        s[3] = _rotl(s[3], 45)
        return result

    def jump(self):
        jump = [0x180EC6D33CFD0ABA, 0xD5A61266F0C9392C, 0xA9582618E03FC9AA, 0x39ABDC4529B1661C]
        acc = [0, 0, 0, 0]
        for word in jump:
            for b in range(64):
                if word & (1 << b):
                    acc = [a ^ x for a, x in zip(acc, self.s)]
                self.next()
        self.s = acc

    def uniform(self):
        return (self.next() >> 11) * 2.0**-53

    def normal_pair(self):
        while True:
            x = 2.0 * self.uniform() - 1.0
            y = 2.0 * self.uniform() - 1.0
            s = x * x + y * y
            if 0.0 < s < 1.0:
                f = math.sqrt(-2.0 * math.log(s) / s)
                return x * f, y * f


@pytest.mark.parametrize("seed", [0, 1, 12345, 2**64 - 1])
def test_raw_stream_matches_reference_xoshiro256starstar(seed):
    rng, ref = sh.Rng(seed), ReferenceXoshiro(seed)
    assert [rng.next_u64() for _ in range(1000)] == [ref.next() for _ in range(1000)]


def test_uniform_is_top_53_bits_in_unit_interval():
    rng, ref = sh.Rng(7), ReferenceXoshiro(7)
    u = rng.uniform(2000)
    assert np.array_equal(u, [ref.uniform() for _ in range(2000)])
    big = sh.Rng(8).uniform(200_000)
    assert big.min() >= 0.0 and big.max() < 1.0
    assert stats.kstest(big, "uniform").pvalue > 1e-3


def test_jump_substreams_match_reference():
    ref = ReferenceXoshiro(3)
    ref.jump()
    rng = sh.Rng(3, stream=1)
    assert [rng.next_u64() for _ in range(100)] == [ref.next() for _ in range(100)]
    r2 = sh.Rng(3)
    r2.jump()
    assert sh.Rng(3, 1).next_u64() == r2.next_u64()


def test_normal_is_marsaglia_polar_with_cached_second_value():
    rng, ref = sh.Rng(11), ReferenceXoshiro(11)
    got = rng.normal(2000)
    want = np.array([v for _ in range(1000) for v in ref.normal_pair()])
    # The core's logarithm is its own (portable) one; it may differ from libm by an ulp.
    np.testing.assert_allclose(got, want, rtol=1e-14, atol=1e-15)


def test_normal_distribution_moments_and_ks():
    x = sh.Rng(5).normal(1_000_000)
    assert abs(x.mean()) < 5 / 1000
    assert abs(x.std() - 1.0) < 5 * math.sqrt(0.5 / 1e6)
    assert abs(stats.skew(x)) < 5 * math.sqrt(6 / 1e6)
    assert abs(stats.kurtosis(x)) < 5 * math.sqrt(24 / 1e6)
    assert stats.kstest(x, "norm").pvalue > 1e-3


def test_portable_log_agrees_with_libm_to_an_ulp_or_two():
    x = np.concatenate([sh.Rng(2).uniform(100_000), np.logspace(-300, 300, 10_001), [1.0, 2.0, 0.5]])
    x = x[x > 0]
    got = _core._deterministic_log(x)
    want = np.log(x)
    ulp = np.spacing(np.abs(want))
    ulp[want == 0] = np.finfo(float).tiny
    assert np.max(np.abs(got - want) / ulp) <= 2.0
    assert _core._deterministic_log(1.0) == 0.0
    assert _core._deterministic_log(0.0) == -np.inf
    assert np.isnan(_core._deterministic_log(-1.0))


def test_reseed_restarts_and_clears_cached_normal():
    rng = sh.Rng(9)
    first = rng.normal(3)  # leaves the 4th value cached
    rng.reseed(9)
    assert np.array_equal(rng.normal(3), first)


def test_negative_count_is_value_error():
    with pytest.raises(ValueError, match="n must be non-negative"):
        sh.Rng(0).normal(-1)
